#include "kinecal/ros_output.h"

#include <gtest/gtest.h>

#include <random>
#include <regex>

#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"
#include "kinecal/robot_model.h"
#include "kinecal_testing.h"

namespace kinecal {
namespace {

using testing::PoseNear;
using testing::SourcePath;

/// How close the printed numbers read back (10 decimals are printed).
constexpr double kReadBack = 1e-9;

// The named edge cases and a few seeded generic poses (seed printed on failure).
std::vector<Pose> TestPoses() {
  std::vector<Pose> poses = {
      Pose::Identity(),
      Pose(ExpSO3(Eigen::Vector3d(1e-8, 0, 0)), Eigen::Vector3d(1e-11, -2e-11, 0)),
      Pose(ExpSO3(Eigen::Vector3d(0, 0, M_PI - 1e-7)), Eigen::Vector3d(1.2, -0.4, 0.05)),
      Pose(ExpSO3(Eigen::Vector3d(M_PI, 0, 0)), Eigen::Vector3d(-3, 2, 1)),
      Pose(RotationFromRpy(Eigen::Vector3d(0.3, M_PI / 2 - 1e-9, -0.2)), Eigen::Vector3d(0, 0, 2)),
  };
  std::mt19937_64 rng(20240517);
  for (int i = 0; i < 20; ++i) poses.push_back(testing::RandomPose(rng, 3.0));
  return poses;
}

// T_parent_child read back from a URDF joint's <origin xyz rpy/>.
Pose PoseFromJoint(const std::string& joint) {
  std::smatch m;
  const std::regex origin(R"re(<origin xyz="(\S+) (\S+) (\S+)" rpy="(\S+) (\S+) (\S+)"/>)re");
  EXPECT_TRUE(std::regex_search(joint, m, origin)) << joint;
  if (m.size() != 7) return Pose::Identity();
  const Eigen::Vector3d rpy(std::stod(m[4]), std::stod(m[5]), std::stod(m[6]));
  return Pose(RotationFromRpy(rpy),
              Eigen::Vector3d(std::stod(m[1]), std::stod(m[2]), std::stod(m[3])));
}

TEST(RosOutputTest, StaticTransformPublisherCommandReadsBackToTheTransform) {
  for (const Pose& T : TestPoses()) {
    const std::string command =
        StaticTransformPublisherCommand(T, "robot1/base_link", "robot2/base_link");
    EXPECT_EQ(command.rfind("ros2 run tf2_ros static_transform_publisher --x ", 0), 0u) << command;
    EXPECT_NE(command.find(" --frame-id robot1/base_link --child-frame-id robot2/base_link"),
              std::string::npos)
        << command;
    EXPECT_TRUE(PoseNear(testing::PoseFromStaticTransformCommand(command), T, kReadBack, kReadBack))
        << command;
  }
  // A value that prints as zero prints without a sign.
  const std::string tiny =
      StaticTransformPublisherCommand(Pose::Translation(Eigen::Vector3d(-1e-12, 0, 0)), "a", "b");
  EXPECT_NE(tiny.find("--x 0.0000000000 "), std::string::npos) << tiny;
}

TEST(RosOutputTest, UrdfFixedJointReadsBackToTheTransform) {
  for (const Pose& T : TestPoses()) {
    const std::string joint =
        UrdfFixedJoint(T, "robot1_to_robot2", "robot1/base_link", "robot2/base_link");
    EXPECT_EQ(joint.rfind("<joint name=\"robot1_to_robot2\" type=\"fixed\">\n"
                          "  <parent link=\"robot1/base_link\"/>\n"
                          "  <child link=\"robot2/base_link\"/>\n  <origin xyz=\"",
                          0),
              0u)
        << joint;
    EXPECT_TRUE(PoseNear(PoseFromJoint(joint), T, kReadBack, kReadBack)) << joint;
    // And as a URDF parser reads it, in a robot of the two links.
    const std::string robot =
        "<robot name=\"pair\"><link name=\"robot1/base_link\"/>"
        "<link name=\"robot2/base_link\"/>" +
        joint + "</robot>";
    EXPECT_TRUE(
        PoseNear(FixedLinkTransform(robot, "pair.urdf", "robot1/base_link", "robot2/base_link"), T,
                 kReadBack, kReadBack))
        << joint;
  }
}

// The UR layout: base_link is Rz(pi) from base (x and y flipped). kinecal's T_M1_M2 is base in
// base; the ROS transform must relate the same physical points through base_link.
TEST(RosOutputTest, BaseLinkFramesComposeThroughTheUrdfsHalfTurn) {
  const std::string urdf = testing::Ur10UrdfWithBaseLink();
  const RosRobotFrame f1 = RosFrameFromUrdf(urdf, "ur10_ros.urdf", "base", "", "robot1/",
                                            "--ros-frame", "--ros-prefix1");
  const RosRobotFrame f2 = RosFrameFromUrdf(urdf, "ur10_ros.urdf", "base", "", "robot2/",
                                            "--ros-frame", "--ros-prefix2");
  EXPECT_EQ(f1.frame_id, "robot1/base_link");
  EXPECT_EQ(f2.frame_id, "robot2/base_link");
  EXPECT_EQ(f2.tree_root, "base_link");
  // T_base_link_base: the half turn about z, written out.
  const Eigen::Matrix3d R_half_turn = Eigen::Vector3d(-1, -1, 1).asDiagonal();
  EXPECT_TRUE(f1.T_frame_root.rotation().isApprox(R_half_turn, 1e-12));
  EXPECT_LT(f1.T_frame_root.translation().norm(), 1e-15);

  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    const Pose T_M1_M2 = testing::RandomPose(rng, 2.0);
    const Pose T_F1_F2 = RosTransform(T_M1_M2, f1, f2);
    for (int k = 0; k < 5; ++k) {
      // A point given in robot 2's base_link: in robot 2's base (flip x, y), in robot 1's base
      // (T_M1_M2), in robot 1's base_link (flip x, y).
      const Eigen::Vector3d p_F2(coordinate(rng), coordinate(rng), coordinate(rng));
      const Eigen::Vector3d p_M2 = R_half_turn * p_F2;
      const Eigen::Vector3d p_M1 = T_M1_M2 * p_M2;
      const Eigen::Vector3d p_F1 = R_half_turn * p_M1;
      EXPECT_LT((T_F1_F2 * p_F2 - p_F1).norm(), 1e-12);
    }
    // The printed command carries that transform, not T_M1_M2.
    const std::string text = FormatRosOutput(T_M1_M2, f1, f2, "robot1_to_robot2");
    const Pose printed = testing::PoseFromStaticTransformCommand(text);
    EXPECT_TRUE(PoseNear(printed, T_F1_F2, kReadBack, kReadBack)) << text;
    EXPECT_TRUE(PoseNear(PoseFromJoint(text), T_F1_F2, kReadBack, kReadBack)) << text;
  }
}

TEST(RosOutputTest, WithoutBaseLinkTheRootIsTheFrameAndNothingIsComposed) {
  const std::string urdf = ReadFile(SourcePath("models/ur10/ur10.urdf"));
  const RosRobotFrame f =
      RosFrameFromUrdf(urdf, "ur10.urdf", "base", "", "left_", "--ros-frame", "--ros-prefix1");
  EXPECT_EQ(f.frame_id, "left_base");
  EXPECT_TRUE(PoseNear(f.T_frame_root, Pose::Identity(), 0, 0));
  const Pose T_M1_M2 = Pose(ExpSO3(Eigen::Vector3d(0.1, 0.2, 0.3)), Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(PoseNear(RosTransform(T_M1_M2, f, f), T_M1_M2, 1e-15, 1e-15));
  // An explicit frame: base_link's URDF asked for `base` composes nothing either.
  const RosRobotFrame b = RosFrameFromUrdf(testing::Ur10UrdfWithBaseLink(), "ur10_ros.urdf", "base",
                                           "base", "robot2/", "--ros-frame", "--ros-prefix2");
  EXPECT_EQ(b.frame_id, "robot2/base");
  EXPECT_TRUE(PoseNear(b.T_frame_root, Pose::Identity(), 0, 0));
  // ... but robot 2's base has a parent there, which the output says.
  const std::string text = FormatRosOutput(T_M1_M2, f, b, "j");
  EXPECT_NE(text.find("# note: base has a parent in robot 2's URDF (its root is base_link)"),
            std::string::npos)
      << text;
  // solve: no URDF, the frames are the pairs' own.
  const RosRobotFrame s = RosFrameWithoutUrdf("base", "robot1/", "--ros-link", "--ros-prefix1");
  EXPECT_EQ(s.frame_id, "robot1/base");
  EXPECT_TRUE(s.tree_root.empty());
  const std::string solve_text = FormatRosOutput(T_M1_M2, s, s, "j");
  EXPECT_NE(solve_text.find("no URDF"), std::string::npos) << solve_text;
  EXPECT_EQ(solve_text.find("# note"), std::string::npos) << solve_text;
}

TEST(RosOutputTest, NamesThatNeedQuotingOrEscapingAreRefused) {
  for (const char* good :
       {"base_link", "robot1/base_link", "robot1_", "robot1/", "r-1.b", "_x", "0"}) {
    EXPECT_TRUE(IsRosName(good)) << good;
  }
  for (const char* bad : {"", "/robot1", "-x", ".x", "base link", "base\tlink", "a\nb", "a\"b",
                          "a'b", "a<b", "a>b", "a&b", "a$b", "a;b", "a`b", "a*b", "a\\b"}) {
    EXPECT_FALSE(IsRosName(bad)) << bad;
    EXPECT_THROW(StaticTransformPublisherCommand(Pose(), bad, "b"), std::invalid_argument) << bad;
    EXPECT_THROW(StaticTransformPublisherCommand(Pose(), "a", bad), std::invalid_argument) << bad;
    EXPECT_THROW(UrdfFixedJoint(Pose(), bad, "a", "b"), std::invalid_argument) << bad;
    EXPECT_THROW(UrdfFixedJoint(Pose(), "j", "a", bad), std::invalid_argument) << bad;
  }
  EXPECT_FALSE(IsRosName(std::string(257, 'a')));
  try {
    CheckRosName("--ros-joint", "my joint");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "--ros-joint");
    EXPECT_NE(std::string(e.what()).find("'my joint'"), std::string::npos) << e.what();
  }
  // An empty prefix is no prefix; a bad one is named by its option, before any URDF is read.
  EXPECT_NO_THROW(CheckRosPrefix("--ros-prefix1", ""));
  const std::string urdf = ReadFile(SourcePath("models/ur10/ur10.urdf"));
  try {
    RosFrameFromUrdf(urdf, "ur10.urdf", "base", "", "robot 1/", "--ros-frame", "--ros-prefix1");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "--ros-prefix1");
  }
  try {
    RosFrameFromUrdf(urdf, "ur10.urdf", "base", "base<link>", "r/", "--ros-frame", "--ros-prefix1");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "--ros-frame");
  }
  try {  // a valid name the URDF does not have
    RosFrameFromUrdf(urdf, "ur10.urdf", "base", "base_link", "r/", "--ros-frame", "--ros-prefix1");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "ur10.urdf");
    EXPECT_NE(std::string(e.what()).find("'base_link' not found"), std::string::npos) << e.what();
  }
  EXPECT_THROW(RosFrameWithoutUrdf("base&", "r/", "--ros-link", "--ros-prefix1"), InputError);
}

}  // namespace
}  // namespace kinecal
