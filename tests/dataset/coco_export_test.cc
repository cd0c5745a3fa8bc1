// `kinecal dataset --export-coco` (kinecal/dataset/coco_export.h): a small labelled dataset of
// scenarios/dataset_ur10_vision.yaml exported and checked against COCO's keypoint format (the
// field list of cocodataset.org/#format-data), its masks decoded back, its PNGs' sizes; bad
// input (no labels, a name that would leave the folder, no file) writes nothing.
#include "kinecal/dataset/coco_export.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "h5.h"
#include "kinecal/atomic_file.h"
#include "kinecal/dataset/dataset.h"
#include "kinecal/input_error.h"
#include "kinecal_testing.h"

namespace kinecal::dataset {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kWidth = 48, kHeight = 36;

// One episode of the vision scenario at 48x36 (two cameras, every label), made once per process
// in a folder of the running test's own (ctest runs this file's tests as parallel processes).
const std::string& SmallDataset() {
  static const std::string path = [] {
    const std::string dir = testing::FreshTempDir(
        std::string("coco_export_data_") +
        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::string text = testing::ScenarioTextWithAbsoluteModels("dataset_ur10_vision.yaml");
    const std::string size = "size: [160, 120]";
    text.replace(text.find(size), size.size(), "size: [48, 36]");
    WriteFileAtomic(dir + "/vision.yaml", text);
    DatasetOptions o;
    o.scenario_path = dir + "/vision.yaml";
    o.episodes = 1;
    o.images = true;
    o.out = dir + "/vision.h5";
    const DatasetOutcome r = RunDataset(o);
    EXPECT_TRUE(r.complete);
    return o.out;
  }();
  return path;
}

std::vector<bool> Decode(const json& rle) {
  const std::size_t h = rle["size"][0], w = rle["size"][1];
  std::vector<bool> mask(h * w, false);  // row-major
  std::size_t at = 0;
  bool value = false;
  for (const json& run : rle["counts"]) {
    for (std::size_t i = 0; i < run.get<std::size_t>(); ++i, ++at) {
      if (at < h * w) mask[(at % h) * w + at / h] = value;  // runs are column-major
    }
    value = !value;
  }
  EXPECT_EQ(at, h * w) << "the runs cover the picture";
  return mask;
}

std::uint32_t BigEndian(const std::string& b, std::size_t at) {
  return (std::uint32_t(std::uint8_t(b[at])) << 24) | (std::uint32_t(std::uint8_t(b[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(b[at + 2])) << 8) | std::uint32_t(std::uint8_t(b[at + 3]));
}

TEST(ExportCoco, WritesCocoKeypointsAndMasksBesidePngs) {
  if (!CocoExportSupported()) GTEST_SKIP() << "built without rendering";
  const std::string dir = testing::FreshTempDir("coco_export_out") + "/coco";
  const CocoExport c = ExportCoco(SmallDataset(), dir);
  const json coco = json::parse(ReadFile(dir + "/annotations.json"));
  ASSERT_GT(c.images, 0u);
  EXPECT_EQ(c.images % 2, 0u) << "two cameras";
  EXPECT_EQ(c.annotations, 2 * c.images) << "one per robot";
  for (const char* key : {"info", "licenses", "images", "annotations", "categories"}) {
    EXPECT_TRUE(coco.contains(key)) << key;
  }
  ASSERT_EQ(coco["images"].size(), c.images);
  ASSERT_EQ(coco["annotations"].size(), c.annotations);
  // Both arms are UR10s: one category with the chain as skeleton.
  ASSERT_EQ(coco["categories"].size(), 1u);
  const json& category = coco["categories"][0];
  EXPECT_EQ(category["name"], "robot");
  EXPECT_EQ(category["id"], 1);
  const std::size_t n = category["keypoints"].size();
  ASSERT_EQ(n, 8u);
  EXPECT_EQ(category["keypoints"][0], "base");
  EXPECT_EQ(category["keypoints"][7], "flange");
  EXPECT_EQ(category["skeleton"].size(), n - 1);
  std::set<int> ids;
  std::set<std::string> files;
  for (const json& im : coco["images"]) {
    ids.insert(im["id"].get<int>());
    EXPECT_EQ(im["width"], kWidth);
    EXPECT_EQ(im["height"], kHeight);
    const std::string file = im["file_name"];
    files.insert(file);
    const std::string png = ReadFile(dir + "/" + file);
    ASSERT_GT(png.size(), 24u) << file;
    EXPECT_EQ(png.substr(1, 3), "PNG");
    EXPECT_EQ(BigEndian(png, 16), static_cast<std::uint32_t>(kWidth)) << file;
    EXPECT_EQ(BigEndian(png, 20), static_cast<std::uint32_t>(kHeight)) << file;
    EXPECT_EQ(im["K"].size(), 3u);
    EXPECT_EQ(im["T_W_C"].size(), 4u);
  }
  EXPECT_EQ(ids.size(), c.images);
  EXPECT_EQ(files.size(), c.images) << "every picture its own file";
  std::size_t visible = 0, inside = 0;
  for (const json& a : coco["annotations"]) {
    EXPECT_TRUE(ids.count(a["image_id"].get<int>()));
    EXPECT_EQ(a["category_id"], 1);
    EXPECT_EQ(a["iscrowd"], 0);
    const json& k = a["keypoints"];
    ASSERT_EQ(k.size(), 3 * n);
    int labelled = 0;
    const std::vector<bool> mask = Decode(a["segmentation"]);
    std::size_t area = 0, r0 = kHeight, r1 = 0, c0 = kWidth, c1 = 0;
    for (std::size_t i = 0; i < mask.size(); ++i) {
      if (!mask[i]) continue;
      ++area;
      r0 = std::min(r0, i / kWidth);
      r1 = std::max(r1, i / kWidth);
      c0 = std::min(c0, i % kWidth);
      c1 = std::max(c1, i % kWidth);
    }
    EXPECT_GT(area, 0u) << "both arms in every picture";
    EXPECT_EQ(a["area"], area);
    EXPECT_EQ(a["bbox"], json({c0, r0, c1 - c0 + 1, r1 - r0 + 1}));
    for (std::size_t q = 0; q < n; ++q) {
      const int v = k[3 * q + 2];
      ASSERT_TRUE(v == 0 || v == 1 || v == 2);
      labelled += v > 0;
      if (v == 0) {
        EXPECT_EQ(k[3 * q].get<double>(), 0.0);
        EXPECT_EQ(k[3 * q + 1].get<double>(), 0.0);
      }
      if (v != 2) continue;
      ++visible;
      const long col = std::lround(k[3 * q].get<double>());
      const long row = std::lround(k[3 * q + 1].get<double>());
      ASSERT_TRUE(col >= 0 && col < kWidth && row >= 0 && row < kHeight);
      inside += mask[static_cast<std::size_t>(row) * kWidth + col];
    }
    EXPECT_EQ(a["num_keypoints"], labelled);
    EXPECT_EQ(a["T_C_M"].size(), 4u);
  }
  // A visible keypoint shows its robot (or the coupler, which no robot's mask holds).
  EXPECT_GT(visible, c.annotations);
  EXPECT_GT(inside, visible * 3 / 4);
}

// Bad input is refused before anything is written.
TEST(ExportCoco, BadInputWritesNothing) {
  if (!CocoExportSupported()) GTEST_SKIP() << "built without rendering";
  const std::string tmp = testing::FreshTempDir("coco_export_bad");
  auto refused = [&](const std::string& file, const std::string& words) {
    const std::string dir = tmp + "/out";
    try {
      (void)ExportCoco(file, dir);
      ADD_FAILURE() << "no error for " << file;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), file);
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir)) << "nothing written";
  };
  refused(tmp + "/none.h5", "no such dataset file");
  // Without the labels.
  const std::string unlabelled = tmp + "/unlabelled.h5";
  fs::copy_file(SmallDataset(), unlabelled);
  {
    base::h5::Handle f(H5Fopen(unlabelled.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, "open");
    base::h5::Check(H5Adelete(f.get(), "labels"), "delete labels");
  }
  refused(unlabelled, "no segmentation or keypoints labels");
  // An episode whose name is not a plain name (it would become part of a file name).
  const std::string renamed = tmp + "/renamed.h5";
  fs::copy_file(SmallDataset(), renamed);
  {
    base::h5::Handle f(H5Fopen(renamed.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, "open");
    base::h5::Check(H5Lmove(f.get(), "episodes/000000", f.get(), "episodes/..", H5P_DEFAULT,
                            H5P_DEFAULT),
                    "rename");
  }
  refused(renamed, "episode '..' cannot be part of a file name");
}

}  // namespace
}  // namespace kinecal::dataset
