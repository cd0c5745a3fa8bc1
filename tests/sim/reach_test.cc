#include "kinecal/sim/reach.h"

#include <gtest/gtest.h>

#include "kinecal_testing.h"

namespace kinecal::sim {
namespace {

using kinecal::testing::SourcePath;

TEST(Reach, WithinLimitsUsesTheMargin) {
  const RobotModel model = RobotModel::FromUrdfFile(SourcePath("models/ur10/ur10.urdf"));
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  EXPECT_TRUE(WithinLimits(model, q, 0.1));
  q[2] = M_PI - 0.05;  // the elbow's limit is +-pi
  EXPECT_TRUE(WithinLimits(model, q, 0.0));
  EXPECT_FALSE(WithinLimits(model, q, 0.1));
}

// UR wrist singularity: q5 = 0 aligns the axes of joints 4 and 6.
TEST(Reach, MinSingularValueVanishesAtTheWristSingularity) {
  const RobotModel model = RobotModel::FromUrdfFile(SourcePath("models/ur10/ur10.urdf"));
  Eigen::VectorXd q(6);
  q << 0.3, -1.2, 1.4, -0.5, 1.2, 0.2;
  EXPECT_GT(MinSingularValue(model, q), 0.05);
  q[4] = 0.0;
  EXPECT_LT(MinSingularValue(model, q), 1e-9);
}

}  // namespace
}  // namespace kinecal::sim
