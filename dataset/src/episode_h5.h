// Writing episodes as HDF5 (the layout of docs/dataset.md): every dataset chunked, shuffled and
// deflated, object time stamps off, so that the same episode always gives the same bytes.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

#include "kinecal/dataset/episode.h"

namespace kinecal::dataset {

/// Version of the layout written (root attribute layout_version); bumped whenever the layout
/// changes (docs/dataset.md lists what each version added). 2: the cameras' models. 3: each
/// session's clock/ labels.
constexpr int kLayoutVersion = 3;

/// Writes `episode` as group `name` of `parent` (attributes, parameters/, truth/, calibration/,
/// evaluation/). Throws std::runtime_error when HDF5 fails.
void WriteEpisode(hid_t parent, const std::string& name, const Episode& episode);

/// A numeric scalar attribute (int64 / uint64 in the file).
void WriteIntAttribute(hid_t obj, const std::string& name, std::int64_t value);
void WriteUintAttribute(hid_t obj, const std::string& name, std::uint64_t value);

/// A chunked, compressed dataset of `dims` (row-major data of the given memory type). Chunks
/// hold up to ~64 K elements along the first dimension (one picture for images); empty datasets
/// are written unchunked.
void WriteArray(hid_t group, const std::string& name, hid_t file_type, hid_t mem_type,
                const std::vector<hsize_t>& dims, const void* data);

}  // namespace kinecal::dataset
