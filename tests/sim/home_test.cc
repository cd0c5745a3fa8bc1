#include "kinecal/sim/home.h"

#include <gtest/gtest.h>

#include "sim_testing.h"

namespace kinecal::sim {
namespace {

using kinecal::testing::PoseNear;
using kinecal::testing::SourcePath;

RobotModel Ur10() { return RobotModel::FromUrdfFile(SourcePath("models/ur10/ur10.urdf")); }

// A flange pose in front of the arm, pointing down: found, reached exactly, within the limits
// with the margin, away from singularities, joints wrapped into [-pi, pi].
TEST(Home, FindsAReachableRegularConfiguration) {
  const RobotModel ur10 = Ur10();
  const Pose T_M_E = Pose::Translation(Eigen::Vector3d(0.7, 0.1, 0.4)) * Pose::RotX(M_PI);
  HomeSearchOptions options;
  const HomeSearchResult home = FindHomeConfiguration(ur10, T_M_E, options);
  ASSERT_TRUE(home.ok) << home.message;
  EXPECT_TRUE(home.message.empty());
  EXPECT_TRUE(PoseNear(ur10.Fk(home.q), T_M_E, 1e-9, 1e-9));
  EXPECT_TRUE(WithinLimits(ur10, home.q, options.limit_margin_rad));
  EXPECT_GE(MinSingularValue(ur10, home.q), options.min_singular_value);
  EXPECT_DOUBLE_EQ(home.min_singular_value, MinSingularValue(ur10, home.q));
  EXPECT_GT(home.manipulability, 0.0);
  EXPECT_LE(home.q.cwiseAbs().maxCoeff(), M_PI);
  EXPECT_GE(home.converged, home.within_limits);
  EXPECT_GE(home.within_limits, home.regular);
  EXPECT_GT(home.regular, 1);
  // Deterministic: the same answer again; and with more seeds at least as manipulable.
  EXPECT_EQ(FindHomeConfiguration(ur10, T_M_E, options).q, home.q);
  options.seeds = 4 * options.seeds;
  EXPECT_GE(FindHomeConfiguration(ur10, T_M_E, options).manipulability, home.manipulability);
}

// Nothing found: each reason is told with its numbers.
TEST(Home, SaysWhyNothingWasFound) {
  const RobotModel ur10 = Ur10();
  const HomeSearchResult far =
      FindHomeConfiguration(ur10, Pose::Translation(Eigen::Vector3d(3.0, 0.0, 0.5)));
  EXPECT_FALSE(far.ok);
  EXPECT_EQ(far.converged, 0);
  EXPECT_NE(far.message.find("none reached the flange pose"), std::string::npos) << far.message;
  EXPECT_NE(far.message.find("out of reach"), std::string::npos) << far.message;

  // A margin wider than half of every joint's range leaves no configuration within the limits.
  HomeSearchOptions tight;
  tight.limit_margin_rad = 3.5;
  const Pose T_M_E = Pose::Translation(Eigen::Vector3d(0.7, 0.1, 0.4)) * Pose::RotX(M_PI);
  const HomeSearchResult limits = FindHomeConfiguration(ur10, T_M_E, tight);
  EXPECT_FALSE(limits.ok);
  EXPECT_GT(limits.converged, 0);
  EXPECT_NE(limits.message.find("none within the joint limits"), std::string::npos)
      << limits.message;

  // A demand no regular configuration meets.
  HomeSearchOptions regular;
  regular.min_singular_value = 100.0;
  const HomeSearchResult singular = FindHomeConfiguration(ur10, T_M_E, regular);
  EXPECT_FALSE(singular.ok);
  EXPECT_NE(singular.message.find("near a singular configuration"), std::string::npos)
      << singular.message;
}

}  // namespace
}  // namespace kinecal::sim
