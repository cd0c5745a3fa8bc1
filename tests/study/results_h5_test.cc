// Tests of results.h5: datasets per column, types, attributes, reproducible bytes.
#include "kinecal/study/results_h5.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <filesystem>

#include "kinecal/atomic_file.h"
#include "study_testing.h"

namespace kinecal::study {
namespace {

std::vector<TrialRow> Rows() {
  std::vector<TrialRow> rows(3);
  for (int i = 0; i < 3; ++i) {
    rows[i].point = i / 2;
    rows[i].trial = i % 2;
    rows[i].sweep = {i < 2 ? "0.001" : "0.002", i < 2 ? "refined" : "shah"};
    rows[i].seed = 1000 + i;
    rows[i].status = i == 2 ? "diverged" : "ok";
    rows[i].message = i == 2 ? "closure error 2 mm" : "";
    rows[i].numbers[0] = i == 2 ? std::nan("") : 0.5 * i;
  }
  return rows;
}

std::vector<double> ReadDoubles(hid_t group, const char* name) {
  const hid_t d = H5Dopen2(group, name, H5P_DEFAULT);
  EXPECT_GE(d, 0) << name;
  const hid_t s = H5Dget_space(d);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(s, &n, nullptr);
  std::vector<double> v(n);
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(s);
  H5Dclose(d);
  return v;
}

TEST(WriteResultsH5, OneDatasetPerColumnWithAttributes) {
  const std::string dir = testing::FreshDir("results_h5");
  const std::string path = dir + "/results.h5";
  WriteResultsH5(path, Rows(), {"pipeline.clustering.radius_rad", "method"},
                 {{"kinecal_version", "0.1.0"}, {"scenario_text", "name: x\n"}});
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t g = H5Gopen2(f, "trials", H5P_DEFAULT);
  ASSERT_GE(g, 0);
  const std::vector<double> radius = ReadDoubles(g, "pipeline.clustering.radius_rad");
  EXPECT_EQ(radius, (std::vector<double>{0.001, 0.001, 0.002}));
  const std::vector<double> err = ReadDoubles(g, "err_M_mm");
  ASSERT_EQ(err.size(), 3u);
  EXPECT_EQ(err[1], 0.5);
  EXPECT_TRUE(std::isnan(err[2]));
  EXPECT_EQ(ReadDoubles(g, "seed")[2], 1002.0);  // read back converted
  // Strings: status and the non-numeric sweep key.
  for (const char* name : {"status", "method", "message"}) {
    const hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    ASSERT_GE(d, 0) << name;
    const hid_t t = H5Dget_type(d);
    EXPECT_EQ(H5Tget_class(t), H5T_STRING);
    EXPECT_TRUE(H5Tis_variable_str(t) > 0);
    H5Tclose(t);
    H5Dclose(d);
  }
  const hid_t d = H5Dopen2(g, "status", H5P_DEFAULT);
  const hid_t t = H5Dget_type(d);
  char* status[3];
  H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, status);
  EXPECT_STREQ(status[2], "diverged");
  const hid_t space = H5Dget_space(d);
  H5Dvlen_reclaim(t, space, H5P_DEFAULT, status);
  H5Sclose(space);
  H5Tclose(t);
  H5Dclose(d);
  EXPECT_GT(H5Aexists(g, "scenario_text"), 0);
  EXPECT_GT(H5Aexists(g, "kinecal_version"), 0);
  H5Gclose(g);
  H5Fclose(f);
}

TEST(WriteResultsH5, SameRowsSameBytesAndNoTemporaryLeft) {
  const std::string dir = testing::FreshDir("results_h5_bytes");
  WriteResultsH5(dir + "/a.h5", Rows(), {"k1", "k2"}, {{"v", "1"}});
  WriteResultsH5(dir + "/b.h5", Rows(), {"k1", "k2"}, {{"v", "1"}});
  EXPECT_EQ(ReadFile(dir + "/a.h5"), ReadFile(dir + "/b.h5"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/a.h5.tmp"));
  WriteResultsH5(dir + "/empty.h5", {}, {}, {});
  EXPECT_TRUE(std::filesystem::exists(dir + "/empty.h5"));
}

}  // namespace
}  // namespace kinecal::study
