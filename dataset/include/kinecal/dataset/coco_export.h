// `kinecal dataset --export-coco DIR`: a dataset's pictures with their segmentation and keypoint
// labels in COCO's keypoint format, the one most pose-estimation training code reads
// (docs/dataset.md, "COCO export"): DIR/images/<episode>_<session>_<pose>_<camera>.png and
// DIR/annotations.json. The same files as python's kinecal.dataset.export_coco
// (tests/python/test_dataset.py compares them).
#pragma once

#include <cstddef>
#include <string>

namespace kinecal::dataset {

struct CocoExport {
  std::size_t images = 0;       ///< pictures written (one per picture and camera)
  std::size_t annotations = 0;  ///< one per picture, camera and robot
};

/// Whether this build can export (it writes the PNGs with kinecal::render's libpng writer).
bool CocoExportSupported();

/// Exports every ok episode's pictures of both sessions and every camera (the cameras of the
/// first pictures, in name order) of the dataset file `dataset_path`: one COCO image per picture
/// and camera (with the extra fields episode, session, camera, pose, time_s, K, T_W_C), one
/// annotation per robot (keypoints as [u, v, visibility] triples, u = v = 0 when outside; the
/// robot's mask, every link of it, as uncompressed RLE with area and bbox; iscrowd 0; the extra
/// fields robot and T_C_M), one category per distinct keypoint list ("robot" when both arms have
/// the same) with the chain as skeleton. Every input is checked before anything is written:
/// InputError(dataset_path, 0, "", what) when it is not a dataset with the segmentation and
/// keypoints labels, an array has the wrong shape, or an episode, session or camera name is not
/// a plain name (kinecal/text.h: it becomes part of a file name inside DIR). Each PNG and then
/// annotations.json are written through a temporary name and a rename, so annotations.json
/// exists only when every picture it names does. OutputError when a file cannot be written;
/// std::runtime_error for HDF5 failures and when !CocoExportSupported().
CocoExport ExportCoco(const std::string& dataset_path, const std::string& out_dir);

}  // namespace kinecal::dataset
