// Tests of the HDF5 layout of one episode (docs/dataset.md), on a small hand-made episode.
#include "episode_h5.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>

#include "h5.h"

namespace kinecal::dataset {
namespace {

using base::h5::Handle;

// An episode with n packets per robot and session, one stationary interval, two pictures.
Episode MakeEpisode(std::size_t n) {
  Episode ep;
  ep.index = 12;
  ep.seed = 0xfedcba9876543210ull;
  ep.parameters = {{"operator.calibration", "7"}, {"robots.1.base.translation_m", "[1.4, 0.01, 0]"},
                   {"method", "park_martin"}};
  ep.sim.status = sim::SimStatus::kOk;
  ep.sim.T_M1_M2 = Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.4, 0, 0));
  ep.sim.true_deltas[0].delta_theta = {0.1, 0.2};
  ep.sim.true_deltas[0].delta_a = {0.3, 0.4};
  ep.sim.true_deltas[0].delta_d = {0.5, 0.6};
  ep.sim.true_deltas[0].delta_alpha = {0.7, 0.8};
  ep.with_images = true;
  ep.image_spec.cameras = {"front"};
  ep.image_spec.width = 4;
  ep.image_spec.height = 3;
  for (sim::SessionResult* s : {&ep.sim.calibration, &ep.sim.evaluation}) {
    s->targets.resize(2);
    s->stationary = {{1, 0.5, 0.9}};
    for (int r = 0; r < 2; ++r) {
      for (std::size_t i = 0; i < n; ++i) {
        sim::Packet p;
        p.sample_time_s = 0.01 * i;
        p.arrival_s = p.sample_time_s + 0.005;
        p.controller_time_s = p.sample_time_s + 0.001;
        p.q_true = Eigen::VectorXd::Constant(6, 0.001 * i);
        p.q = p.q_true + Eigen::VectorXd::Constant(6, 1e-5);
        s->packets[r].push_back(p);
      }
    }
  }
  for (EpisodeSession& s : ep.sessions) {
    for (int r = 0; r < 2; ++r) {
      s.truth[r].stationary.assign(n, 0);
      s.truth[r].pose.assign(n, -1);
    }
    s.pipeline.t = {0.1, 0.2, 0.3};
    s.pipeline.source_index = {10, 20, 30};
    s.pipeline.stationary = {0, 1, 1};
    s.pipeline.pose = {-1, 0, 0};
    s.images.pose = {0, 1};
    s.images.time_s = {0.9, 1.9};
    s.images.rgb = {std::vector<std::uint8_t>(2 * 3 * 4 * 3, 7)};
    Eigen::Matrix3d K;
    K << 2.0, 0.0, 1.5, 0.0, 2.0, 1.0, 0.0, 0.0, 1.0;
    s.images.K = {K};
    s.images.T_W_C = {{Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.25, 0.25, 0.25)),
                       Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.5, 0.25, 0.25))}};
  }
  return ep;
}

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "episode_h5_test_" + std::to_string(::getpid()) + "_" + name;
}

struct Info {
  std::vector<hsize_t> dims;
  H5T_class_t type_class = H5T_NO_CLASS;
  std::size_t type_size = 0;
  bool is_signed = false;
  bool chunked = false;
  int filters = 0;
};

Info DatasetInfo(hid_t file, const std::string& path) {
  Info info;
  Handle d(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose, "opening " + path);
  Handle space(H5Dget_space(d.get()), H5Sclose, "space");
  info.dims.resize(H5Sget_simple_extent_ndims(space.get()));
  H5Sget_simple_extent_dims(space.get(), info.dims.data(), nullptr);
  Handle type(H5Dget_type(d.get()), H5Tclose, "type");
  info.type_class = H5Tget_class(type.get());
  info.type_size = H5Tget_size(type.get());
  info.is_signed = info.type_class == H5T_INTEGER && H5Tget_sign(type.get()) == H5T_SGN_2;
  Handle dcpl(H5Dget_create_plist(d.get()), H5Pclose, "dcpl");
  info.chunked = H5Pget_layout(dcpl.get()) == H5D_CHUNKED;
  info.filters = H5Pget_nfilters(dcpl.get());
  return info;
}

template <typename T>
std::vector<T> ReadAll(hid_t file, const std::string& path, hid_t mem_type) {
  Handle d(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose, "opening " + path);
  Handle space(H5Dget_space(d.get()), H5Sclose, "space");
  std::vector<T> v(H5Sget_simple_extent_npoints(space.get()));
  if (!v.empty()) H5Dread(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  return v;
}

class EpisodeH5Test : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = TempPath("ep.h5");
    Handle f(H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, "create");
    WriteEpisode(f.get(), "000012", MakeEpisode(50));
  }
  void TearDown() override { std::remove(path_.c_str()); }
  std::string path_;
};

TEST_F(EpisodeH5Test, PerRobotArraysHaveTheDocumentedShapesAndTypes) {
  Handle f(H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open");
  for (const std::string session : {"calibration", "evaluation"}) {
    for (const std::string robot : {"robot1", "robot2"}) {
      const std::string g = "000012/" + session + "/" + robot + "/";
      for (const std::string name : {"arrival_time_s", "controller_time_s", "sample_time_s"}) {
        const Info i = DatasetInfo(f.get(), g + name);
        EXPECT_EQ(i.dims, (std::vector<hsize_t>{50})) << g + name;
        EXPECT_EQ(i.type_class, H5T_FLOAT);
        EXPECT_EQ(i.type_size, 8u);
        EXPECT_TRUE(i.chunked) << g + name;
        EXPECT_EQ(i.filters, 2) << "shuffle + deflate";
      }
      for (const std::string name : {"q_rad", "q_true_rad"}) {
        const Info i = DatasetInfo(f.get(), g + name);
        EXPECT_EQ(i.dims, (std::vector<hsize_t>{50, 6})) << g + name;
      }
      const Info stationary = DatasetInfo(f.get(), g + "label_stationary");
      EXPECT_EQ(stationary.type_class, H5T_INTEGER);
      EXPECT_EQ(stationary.type_size, 1u);
      EXPECT_FALSE(stationary.is_signed);
      const Info pose = DatasetInfo(f.get(), g + "label_pose");
      EXPECT_EQ(pose.type_size, 4u);
      EXPECT_TRUE(pose.is_signed);
    }
  }
  const std::vector<double> q = ReadAll<double>(f.get(), "000012/calibration/robot2/q_true_rad",
                                                H5T_NATIVE_DOUBLE);
  ASSERT_EQ(q.size(), 300u);
  EXPECT_EQ(q[6 * 7 + 3], 0.007) << "row-major (N, 6)";
}

TEST_F(EpisodeH5Test, TruthParametersPipelineAndImages) {
  Handle f(H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open");
  const std::vector<double> T = ReadAll<double>(f.get(), "000012/truth/T_M1_M2", H5T_NATIVE_DOUBLE);
  ASSERT_EQ(T.size(), 16u);
  EXPECT_EQ(T[3], 1.4) << "row-major 4x4: translation in the last column";
  EXPECT_EQ(T[15], 1.0);
  EXPECT_EQ(DatasetInfo(f.get(), "000012/truth/dh_deltas_robot1").dims,
            (std::vector<hsize_t>{2, 4}));
  const std::vector<double> d =
      ReadAll<double>(f.get(), "000012/truth/dh_deltas_robot1", H5T_NATIVE_DOUBLE);
  EXPECT_EQ(d, (std::vector<double>{0.1, 0.3, 0.5, 0.7, 0.2, 0.4, 0.6, 0.8}));
  EXPECT_EQ(DatasetInfo(f.get(), "000012/truth/dh_deltas_robot2").dims,
            (std::vector<hsize_t>{0, 4}));
  EXPECT_EQ(ReadAll<double>(f.get(), "000012/parameters/robots.1.base.translation_m",
                            H5T_NATIVE_DOUBLE),
            (std::vector<double>{1.4, 0.01, 0}));
  Handle ep(H5Gopen2(f.get(), "000012", H5P_DEFAULT), H5Gclose, "episode");
  std::string value;
  ASSERT_TRUE(base::h5::ReadAttribute(ep.get(), "parameters", &value));
  EXPECT_EQ(value,
            R"({"method":"park_martin","operator.calibration":7.0,"robots.1.base.translation_m":[1.4,0.01,0.0]})");
  // A value that is no number (a choice of names) is a string attribute of parameters/.
  Handle parameters(H5Gopen2(ep.get(), "parameters", H5P_DEFAULT), H5Gclose, "parameters");
  ASSERT_TRUE(base::h5::ReadAttribute(parameters.get(), "method", &value));
  EXPECT_EQ(value, "park_martin");
  EXPECT_LE(H5Lexists(parameters.get(), "method", H5P_DEFAULT), 0) << "not also a dataset";
  ASSERT_TRUE(base::h5::ReadAttribute(ep.get(), "status", &value));
  EXPECT_EQ(value, "ok");
  std::uint64_t seed = 0;
  Handle attr(H5Aopen(ep.get(), "seed", H5P_DEFAULT), H5Aclose, "seed");
  H5Aread(attr.get(), H5T_NATIVE_UINT64, &seed);
  EXPECT_EQ(seed, 0xfedcba9876543210ull);
  EXPECT_EQ(ReadAll<int>(f.get(), "000012/evaluation/pipeline/sample_index", H5T_NATIVE_INT),
            (std::vector<int>{10, 20, 30}));
  EXPECT_EQ(ReadAll<int>(f.get(), "000012/calibration/stationary_pose", H5T_NATIVE_INT),
            (std::vector<int>{1}));
  const Info images = DatasetInfo(f.get(), "000012/calibration/images/front");
  EXPECT_EQ(images.dims, (std::vector<hsize_t>{2, 3, 4, 3}));
  EXPECT_EQ(images.type_size, 1u);
  EXPECT_EQ(DatasetInfo(f.get(), "000012/calibration/images/front_K").dims,
            (std::vector<hsize_t>{3, 3}));
  EXPECT_EQ(ReadAll<double>(f.get(), "000012/calibration/images/front_K", H5T_NATIVE_DOUBLE)[2],
            1.5) << "row-major: cx in row 0, column 2";
  EXPECT_EQ(DatasetInfo(f.get(), "000012/calibration/images/front_T_W_C").dims,
            (std::vector<hsize_t>{2, 4, 4}));
  EXPECT_EQ(
      ReadAll<double>(f.get(), "000012/calibration/images/front_T_W_C", H5T_NATIVE_DOUBLE)[19],
      1.5) << "picture-major, then row-major 4x4";
}

// Labels beside the pictures: only those asked for, with the documented shapes and types.
TEST(WriteEpisode, LabelsHaveTheDocumentedShapesAndTypes) {
  Episode ep = MakeEpisode(20);
  ep.image_spec.depth = ep.image_spec.segmentation = ep.image_spec.keypoints = true;
  for (EpisodeSession& s : ep.sessions) {
    SessionImages& im = s.images;
    im.depth_m = {std::vector<float>(2 * 3 * 4, 2.5f)};
    im.segmentation = {std::vector<std::uint16_t>(2 * 3 * 4, 300)};
    im.segment_names = {"background", "robot1/base"};
    im.keypoint_names = {"robot1/base", "robot1/flange", "robot2/flange"};
    im.keypoints_W_m.assign(2 * 3 * 3, 0.5);
    im.keypoints_uvz = {std::vector<double>(2 * 3 * 3, 1.25)};
    im.keypoint_visibility = {std::vector<std::uint8_t>{2, 1, 0, 2, 2, 0}};
    im.T_C_M1 = {{Pose(), Pose()}};
    im.T_C_M2 = {{Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.1, 0.2, 3.0)), Pose()}};
    for (int r = 0; r < 2; ++r) {
      im.q_true_rad[r].assign(2 * 6, 0.25);
      im.q_rad[r].assign(2 * 6, 0.5);
      im.sample_index[r] = {7, 19};
    }
  }
  const std::string path = TempPath("labels.h5");
  {
    Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, "create");
    WriteEpisode(f.get(), "000003", ep);
  }
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open");
  const std::string g = "000003/evaluation/images/";
  const Info depth = DatasetInfo(f.get(), g + "front_depth");
  EXPECT_EQ(depth.dims, (std::vector<hsize_t>{2, 3, 4}));
  EXPECT_EQ(depth.type_class, H5T_FLOAT);
  EXPECT_EQ(depth.type_size, 4u) << "float32";
  EXPECT_TRUE(depth.chunked);
  EXPECT_EQ(ReadAll<float>(f.get(), g + "front_depth", H5T_NATIVE_FLOAT)[5], 2.5f);
  const Info seg = DatasetInfo(f.get(), g + "front_segmentation");
  EXPECT_EQ(seg.dims, (std::vector<hsize_t>{2, 3, 4}));
  EXPECT_EQ(seg.type_size, 2u);
  EXPECT_FALSE(seg.is_signed) << "uint16";
  EXPECT_EQ(ReadAll<std::uint16_t>(f.get(), g + "front_segmentation", H5T_NATIVE_UINT16)[23], 300);
  EXPECT_EQ(DatasetInfo(f.get(), g + "segmentation_names").type_class, H5T_STRING);
  EXPECT_EQ(DatasetInfo(f.get(), g + "segmentation_names").dims, (std::vector<hsize_t>{2}));
  EXPECT_EQ(DatasetInfo(f.get(), g + "keypoint_names").dims, (std::vector<hsize_t>{3}));
  EXPECT_EQ(DatasetInfo(f.get(), g + "keypoints_W_m").dims, (std::vector<hsize_t>{2, 3, 3}));
  EXPECT_EQ(DatasetInfo(f.get(), g + "front_keypoints").dims, (std::vector<hsize_t>{2, 3, 3}));
  const Info vis = DatasetInfo(f.get(), g + "front_keypoint_visibility");
  EXPECT_EQ(vis.dims, (std::vector<hsize_t>{2, 3}));
  EXPECT_EQ(vis.type_size, 1u);
  EXPECT_EQ(ReadAll<std::uint8_t>(f.get(), g + "front_keypoint_visibility", H5T_NATIVE_UINT8),
            (std::vector<std::uint8_t>{2, 1, 0, 2, 2, 0}));
  EXPECT_EQ(DatasetInfo(f.get(), g + "front_T_C_M2").dims, (std::vector<hsize_t>{2, 4, 4}));
  EXPECT_EQ(ReadAll<double>(f.get(), g + "front_T_C_M2", H5T_NATIVE_DOUBLE)[11], 3.0);
  EXPECT_EQ(DatasetInfo(f.get(), g + "robot2_q_true_rad").dims, (std::vector<hsize_t>{2, 6}));
  EXPECT_EQ(DatasetInfo(f.get(), g + "robot1_q_rad").dims, (std::vector<hsize_t>{2, 6}));
  EXPECT_EQ(ReadAll<int>(f.get(), g + "robot1_sample_index", H5T_NATIVE_INT),
            (std::vector<int>{7, 19}));
  // The unlabelled episode of the fixture has none of them.
  const std::string plain = TempPath("plain.h5");
  {
    Handle p(H5Fcreate(plain.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, "create");
    WriteEpisode(p.get(), "000003", MakeEpisode(20));
  }
  Handle p(H5Fopen(plain.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open");
  Handle images(H5Gopen2(p.get(), "000003/evaluation/images", H5P_DEFAULT), H5Gclose, "images");
  H5G_info_t info;
  H5Gget_info(images.get(), &info);
  EXPECT_EQ(info.nlinks, 5u) << "pose, time_s, front, front_K, front_T_W_C";
  std::remove(path.c_str());
  std::remove(plain.c_str());
}

TEST(WriteEpisode, AFailedSimulationKeepsItsStatusAndTruthOnly) {
  Episode ep = MakeEpisode(10);
  ep.sim.status = sim::SimStatus::kDiverged;
  ep.sim.message = "calibration session, t = 3 s: closure error";
  const std::string path = TempPath("failed.h5");
  {
    Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, "create");
    WriteEpisode(f.get(), "e", ep);
  }
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open");
  Handle g(H5Gopen2(f.get(), "e", H5P_DEFAULT), H5Gclose, "e");
  std::string value;
  ASSERT_TRUE(base::h5::ReadAttribute(g.get(), "status", &value));
  EXPECT_EQ(value, "diverged");
  ASSERT_TRUE(base::h5::ReadAttribute(g.get(), "message", &value));
  EXPECT_EQ(value, ep.sim.message);
  EXPECT_GT(H5Lexists(g.get(), "truth", H5P_DEFAULT), 0);
  EXPECT_EQ(H5Lexists(g.get(), "calibration", H5P_DEFAULT), 0);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace kinecal::dataset
