#include "kinecal/sim/ik.h"

#include <gtest/gtest.h>

#include "kinecal/sim/random.h"
#include "testing/kinecal_testing.h"

namespace kinecal::sim {
namespace {

using kinecal::testing::PoseNear;
using kinecal::testing::SourcePath;

TEST(Ik, RecoversPosesFromPerturbedSeeds) {
  const RobotModel model = RobotModel::FromUrdfFile(SourcePath("models/ur10/ur10.urdf"));
  Rng rng(4, "ik_test");
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd q(6), seed(6);
    for (int i = 0; i < 6; ++i) {
      q[i] = rng.Uniform(-2.5, 2.5);
      seed[i] = q[i] + rng.Uniform(-0.2, 0.2);
    }
    const Pose target = model.Fk(q);
    const IkResult r = SolveIk(model, target, seed);
    ASSERT_TRUE(r.converged) << "trial " << trial << " error " << r.error_m;
    EXPECT_TRUE(PoseNear(model.Fk(r.q), target, 1e-11, 1e-11));
  }
}

TEST(Ik, UnreachableTargetIsReportedNotThrown) {
  const RobotModel model = RobotModel::FromUrdfFile(SourcePath("models/ur10/ur10.urdf"));
  const Pose far = Pose::Translation(Eigen::Vector3d(3.0, 0, 0));
  const IkResult r = SolveIk(model, far, Eigen::VectorXd::Zero(6));
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.error_m, 1.0);
}

TEST(Ik, WithinLimitsUsesTheMargin) {
  const RobotModel model = RobotModel::FromUrdfFile(SourcePath("models/ur10/ur10.urdf"));
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  EXPECT_TRUE(WithinLimits(model, q, 0.1));
  q[2] = M_PI - 0.05;  // elbow limit is +-pi
  EXPECT_TRUE(WithinLimits(model, q, 0.0));
  EXPECT_FALSE(WithinLimits(model, q, 0.1));
}

}  // namespace
}  // namespace kinecal::sim
