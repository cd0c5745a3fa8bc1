#include "kinecal/sim/operator.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>

#include "kinecal/sim/simulate.h"
#include "sim_testing.h"

namespace kinecal::sim {
namespace {

using kinecal::testing::PoseNear;

TEST(MinJerk, EndpointsAndRate) {
  EXPECT_DOUBLE_EQ(MinJerk(0.0), 0.0);
  EXPECT_DOUBLE_EQ(MinJerk(1.0), 1.0);
  EXPECT_DOUBLE_EQ(MinJerk(0.5), 0.5);
  EXPECT_DOUBLE_EQ(MinJerkRate(0.0), 0.0);
  EXPECT_DOUBLE_EQ(MinJerkRate(1.0), 0.0);
  constexpr double h = 1e-6;
  for (double tau : {0.1, 0.3, 0.5, 0.77}) {
    EXPECT_NEAR(MinJerkRate(tau), (MinJerk(tau + h) - MinJerk(tau - h)) / (2 * h), 1e-7);
  }
}

TEST(PosePath, EndpointsAndVelocityByFiniteDifference) {
  const Pose A(RotationFromRpy(Eigen::Vector3d(0.1, 0.2, 0.3)), Eigen::Vector3d(0.7, 0, 0.5));
  const Pose B(RotationFromRpy(Eigen::Vector3d(-0.3, 0.5, 0.1)), Eigen::Vector3d(0.6, 0.1, 0.4));
  const PosePath path(A, B, 1.5);
  const Eigen::Vector3d p_E(0, 0, 0.013);
  Eigen::Vector3d v, w;
  EXPECT_TRUE(PoseNear(path.At(0.0, p_E, &v, &w), A, 1e-15, 1e-15));
  EXPECT_TRUE(PoseNear(path.At(1.5, p_E, &v, &w), B, 1e-12, 1e-15));
  EXPECT_LT(v.norm() + w.norm(), 1e-15);
  constexpr double h = 1e-6;
  const double t = 0.6;
  Eigen::Vector3d v_unused, w_unused;
  const Pose T0 = path.At(t - h, p_E, &v_unused, &w_unused);
  const Pose T1 = path.At(t + h, p_E, &v_unused, &w_unused);
  path.At(t, p_E, &v, &w);
  EXPECT_LT((v - (T1 * p_E - T0 * p_E) / (2 * h)).norm(), 1e-7);
  EXPECT_LT((w - LogSO3(T1.rotation() * T0.rotation().transpose()) / (2 * h)).norm(), 1e-7);
}

TEST(HandWrench, SpringDamperIsLimited) {
  OperatorSpec op;
  const Frame T;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  Frame near;
  near.p = Eigen::Vector3d(0.001, 0, 0);
  HandWrench h = ComputeHandWrench(op, near, zero, zero, T, zero, zero, zero);
  EXPECT_NEAR(h.force_W.x(), op.stiffness_n_per_m * 0.001, 1e-12);
  EXPECT_FALSE(h.saturated);
  const Frame far{ExpSO3(Eigen::Vector3d(0, 0, 1.0)), Eigen::Vector3d(1.0, 0, 0)};
  h = ComputeHandWrench(op, far, zero, zero, T, zero, zero, zero);
  EXPECT_TRUE(h.saturated);
  EXPECT_NEAR(h.force_W.norm(), op.max_force_n, 1e-9);
  EXPECT_NEAR(h.torque_W.norm(), op.max_torque_nm, 1e-9);
}

// Rotation vectors of all relative rotations between targets.
Eigen::MatrixXd RelativeAxes(const std::vector<PlannedTarget>& targets) {
  Eigen::MatrixXd axes(3, 0);
  for (std::size_t i = 0; i < targets.size(); ++i) {
    for (std::size_t j = i + 1; j < targets.size(); ++j) {
      axes.conservativeResize(3, axes.cols() + 1);
      axes.col(axes.cols() - 1) =
          LogSO3(targets[j].T_W_E1.rotation() * targets[i].T_W_E1.rotation().transpose());
    }
  }
  return axes;
}

// Plans the calibration session of a built cell from the scenario's seed, as Simulate does.
PlanResult PlanCalibration(const Scenario& s, const Cell& cell) {
  Rng rng(s.seed, "targets/calibration");
  return PlanSession(MakePlanningCell(cell, s), s.op, s.op.calibration, cell.home, rng);
}

TEST(PlanSession, TargetsAreReachableWithinLimitsCollisionFreeAndSpread) {
  const Scenario s = testing::ShortScenario("paper_ur10_pair", 37, 21);
  const Cell cell = BuildCell(s);
  const PlanResult plan = PlanCalibration(s, cell);
  ASSERT_TRUE(plan.ok) << plan.message;
  ASSERT_EQ(plan.targets.size(), 37u);
  for (const PlannedTarget& t : plan.targets) {
    EXPECT_TRUE(WithinLimits(cell.truth[0], t.q1, s.op.joint_limit_margin_rad));
    EXPECT_TRUE(WithinLimits(cell.truth[1], t.q2, s.op.joint_limit_margin_rad));
    EXPECT_EQ(cell.sim->Collisions(t.q1, t.q2).contacts, 0);
    const Pose T_W_E2 = s.robots[1].T_W_M * cell.truth[1].Fk(t.q2);
    EXPECT_TRUE(kinecal::testing::PoseNear(s.robots[0].T_W_M * cell.truth[0].Fk(t.q1) * s.coupler.T_E1_E2,
                                           T_W_E2, 1e-10, 1e-10));
  }
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::MatrixXd>(RelativeAxes(plan.targets)).singularValues();
  EXPECT_GT(sv[2] / sv[0], 0.3) << "rotation axes not spread: " << sv.transpose();
}

// The survey counts the draws PlanSession would accept from home: the paper cell's ranges are
// mostly reachable, ranges far beyond the arms' reach are not, and the failures are named.
TEST(SurveyTargets, CountsTheDrawsThatPassThePlanningChecks) {
  const Scenario s = testing::ShortScenario("paper_ur10_pair", 37, 21);
  const Cell cell = BuildCell(s);
  Rng rng(s.seed, "survey");
  const TargetSurvey paper = SurveyTargets(MakePlanningCell(cell, s), s.op, cell.home, rng, 60);
  EXPECT_EQ(paper.draws, 60);
  EXPECT_GE(paper.fraction(), 0.5) << paper.commonest_failure;
  OperatorSpec wide = s.op;
  wide.max_translation_m = 2.0;
  Rng rng_wide(s.seed, "survey");
  const TargetSurvey far = SurveyTargets(MakePlanningCell(cell, s), wide, cell.home, rng_wide, 60);
  EXPECT_LT(far.fraction(), 0.2);
  EXPECT_FALSE(far.commonest_failure.empty());
  // The same stream gives the same count.
  Rng again(s.seed, "survey");
  EXPECT_EQ(SurveyTargets(MakePlanningCell(cell, s), s.op, cell.home, again, 60).valid, paper.valid);
}

TEST(PlanSession, SingleAxisScriptIsDegenerate) {
  const Scenario s = testing::ShortScenario("degenerate_planar", 8, 4);
  const Cell cell = BuildCell(s);
  const PlanResult plan = PlanCalibration(s, cell);
  ASSERT_TRUE(plan.ok) << plan.message;
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::MatrixXd>(RelativeAxes(plan.targets)).singularValues();
  EXPECT_LT(sv[1] / sv[0], 1e-9);
}

TEST(PlanSession, UnreachableExplicitTargetFailsWithReason) {
  Scenario s = testing::ShortScenario("ideal");
  Cell cell = BuildCell(s);
  SessionSpec session{1, {Pose::Translation(Eigen::Vector3d(5, 0, 0))}};
  Rng rng(1, "x");
  const PlanResult plan = PlanSession(MakePlanningCell(cell, s), s.op, session, cell.home, rng);
  EXPECT_FALSE(plan.ok);
  EXPECT_NE(plan.message.find("target 0"), std::string::npos) << plan.message;
}


TEST(PlanSession, AdvisedTargetsDetermineTheCalibrationFasterThanRandomOnes) {
  // The same cell and the same stream of draws: the advised operator picks, of 24 valid draws,
  // the one the advice prefers; after 8 targets its predicted T_M1_M2 std is clearly smaller.
  const Scenario s = testing::ShortScenario("paper_ur10_pair", 8, 1);
  const Cell cell = BuildCell(s);
  PoseAdvisor advisor;
  advisor.models = {&cell.nominal[0], &cell.nominal[1]};
  advisor.T_M1_M2 = s.robots[0].T_W_M.inverse() * s.robots[1].T_W_M;
  advisor.T_E1_E2 = s.coupler.T_E1_E2;
  Rng rng_random(s.seed, "targets/calibration"), rng_advised(s.seed, "targets/calibration");
  const PlanResult random = PlanSession(MakePlanningCell(cell, s), s.op, s.op.calibration, cell.home, rng_random);
  const PlanResult advised =
      PlanSession(MakePlanningCell(cell, s), s.op, s.op.calibration, cell.home, rng_advised, &advisor);
  ASSERT_TRUE(random.ok && advised.ok) << random.message << advised.message;
  ASSERT_EQ(advised.targets.size(), 8u);
  auto predicted_mm = [&](const PlanResult& plan) {
    std::vector<PoseSubset> poses;
    for (const PlannedTarget& t : plan.targets) {
      PoseSubset p;
      p.q1 = t.q1;
      p.q2 = t.q2;
      p.samples = 100;
      poses.push_back(p);
    }
    const KinematicCalibrationResult r = PredictCalibration(
        poses, cell.nominal[0], cell.nominal[1], advisor.T_M1_M2, advisor.T_E1_E2, CalibrationModel::kRigid);
    EXPECT_TRUE(r.ok()) << r.message;
    return SummarizeUncertainty(r, poses).T_M1_M2_mm;
  };
  EXPECT_LT(predicted_mm(advised), 0.8 * predicted_mm(random));
  // Every advised target passed the same checks as a random one.
  for (const PlannedTarget& t : advised.targets) {
    EXPECT_TRUE(WithinLimits(cell.truth[0], t.q1, s.op.joint_limit_margin_rad));
    EXPECT_EQ(cell.sim->Collisions(t.q1, t.q2).contacts, 0);
  }
}

}  // namespace
}  // namespace kinecal::sim
