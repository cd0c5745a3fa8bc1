#include "kinecal/next_pose.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "kinecal_testing.h"
#include "synthetic_cell.h"

namespace kinecal {
namespace {

Pose RotX(double deg) {
  return Pose(Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix(),
              Eigen::Vector3d::Zero());
}

TEST(DescribeMoveTest, NamesRotationAboutTheCouplerAndTranslationInCellDirections) {
  // Robot 2 stands 1.4 m along robot 1's +x.
  const Pose X(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.4, 0, 0));
  const Pose from(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                  Eigen::Vector3d(0.6, 0.1, 0.4));
  // 25 deg about the coupler's own x axis, 10 cm towards robot 2, 5 cm down.
  const Pose to(from.rotation() * RotX(25).rotation(), from.translation() + Eigen::Vector3d(0.10, 0, -0.05));
  const std::string words = DescribeMove(from, to, X);
  EXPECT_NE(words.find("rotate the coupler about its +x axis by about 25°"), std::string::npos) << words;
  EXPECT_NE(words.find("10 cm towards robot 2"), std::string::npos) << words;
  EXPECT_NE(words.find("5 cm down"), std::string::npos) << words;
  EXPECT_EQ(words.find("left"), std::string::npos) << words;
  // The other way round.
  const std::string back = DescribeMove(to, from, X);
  EXPECT_NE(back.find("-x axis by about 25°"), std::string::npos) << back;
  EXPECT_NE(back.find("10 cm away from robot 2"), std::string::npos) << back;
  EXPECT_NE(back.find("5 cm up"), std::string::npos) << back;
  // Sideways: robot 1's +y is to the left when facing robot 2 along +x.
  const Pose side(from.rotation(), from.translation() + Eigen::Vector3d(0, 0.07, 0));
  EXPECT_NE(DescribeMove(from, side, X).find("7 cm to the left"), std::string::npos);
  EXPECT_NE(DescribeMove(from, from, X).find("stay where you are"), std::string::npos);
}

using Cell = testing::Ur10Cell;

KinematicCalibrationResult Predict(const Cell& cell, const std::vector<PoseSubset>& poses) {
  return PredictCalibration(poses, cell.r, cell.r, cell.X, cell.Y, CalibrationModel::kRigid);
}

// An advised pose as the next visited one (averaged over 100 samples).
PoseSubset Visited(const NextPoseAdvice& a) {
  PoseSubset s;
  s.q1 = a.q1;
  s.q2 = a.q2;
  s.samples = 100;
  return s;
}

TEST(ChooseNextPoseTest, PrefersTheRotationAxisNotYetSeen) {
  const Cell cell;
  // Poses so far turn only the last wrist joint (one rotation axis): T_M1_M2 is not determined.
  std::vector<PoseSubset> poses;
  for (int k = 0; k < 4; ++k) {
    Vector6d q = cell.q1h;
    q[5] += 0.2 * k;
    poses.push_back(cell.Coupled(q));
  }
  Vector6d same = cell.q1h, other = cell.q1h;
  same[5] -= 0.3;   // the same axis again
  other[3] += 0.3;  // wrist 1: another axis
  const std::vector<PoseSubset> candidates = {cell.Coupled(same), cell.Coupled(other)};
  const CandidateChoice c =
      ChooseNextPose(Predict(cell, poses), poses, candidates, {}, UncertaintyTarget{});
  EXPECT_EQ(c.index, 1);
  ASSERT_EQ(c.ratios.size(), 2u);
  EXPECT_LT(c.ratios[1], 0.01 * c.ratios[0]);
}

TEST(AdviseNextPoseTest, AdvisedPoseClosesTheChainWithinLimitsAndHelps) {
  const Cell cell;
  std::mt19937_64 rng(2);
  const std::vector<PoseSubset> poses = cell.Poses(4, 0.3, 0, rng);
  NextPoseOptions o;
  o.candidates = 80;
  const KinematicCalibrationResult estimate = Predict(cell, poses);
  const NextPoseAdvice a = AdviseNextPose(estimate, poses, {}, o);
  ASSERT_TRUE(a.ok) << a.message;
  EXPECT_GT(a.candidates_feasible, 10);
  EXPECT_LE(a.candidates_feasible, a.candidates_drawn);
  // Both arms' targets close the chain through the estimate's coupler.
  const Pose closure = (cell.r.Fk(a.q1) * cell.Y).inverse() * cell.X * cell.r.Fk(a.q2);
  EXPECT_LT(closure.translation().norm(), 1e-8);
  EXPECT_LT(PoseDistance(cell.r.Fk(a.q1), a.T_M1_E1).translation_m, 1e-8);
  for (int i = 0; i < 6; ++i) {
    EXPECT_GT(a.q1[i], cell.r.joints()[i].lower + o.joint_limit_margin_rad);
    EXPECT_LT(a.q2[i], cell.r.joints()[i].upper - o.joint_limit_margin_rad);
  }
  EXPECT_LT(a.after.T_M1_M2_mm, a.before.T_M1_M2_mm);
  EXPECT_FALSE(a.instruction.empty());
  const nlohmann::json j = ToJson(a);
  EXPECT_EQ(j["q1_deg"].size(), 6u);
  EXPECT_EQ(j["instruction"], a.instruction);
}

TEST(AdviseNextPoseTest, FollowingTheAdviceBeatsRandomPoses) {
  // From the same three poses, ten advised poses against ten random feasible candidates drawn
  // the same way: the advised session's T_M1_M2 std is clearly smaller.
  const Cell cell;
  std::mt19937_64 rng(4);
  const std::vector<PoseSubset> start = cell.Poses(3, 0.15, 0, rng);
  std::vector<PoseSubset> advised = start, random = start;
  NextPoseOptions o;
  o.candidates = 40;
  for (int k = 0; k < 10; ++k) {
    o.seed = 100 + k;
    const NextPoseAdvice a = AdviseNextPose(Predict(cell, advised), advised, {}, o);
    ASSERT_TRUE(a.ok) << a.message;
    advised.push_back(Visited(a));
    // Random: the first feasible candidate of the same kind of draw (the advice with one draw).
    NextPoseOptions one = o;
    one.candidates = 1;
    NextPoseAdvice r;
    for (std::uint64_t s = 0; !r.ok; ++s) {
      one.seed = 1000 + 50 * k + s;
      r = AdviseNextPose(Predict(cell, random), random, {}, one);
    }
    random.push_back(Visited(r));
  }
  const PredictedUncertainty ua = SummarizeUncertainty(Predict(cell, advised), advised);
  const PredictedUncertainty ur = SummarizeUncertainty(Predict(cell, random), random);
  ASSERT_TRUE(ua.ok && ur.ok);
  EXPECT_LT(ua.T_M1_M2_mm, 0.8 * ur.T_M1_M2_mm) << "advised " << ua.T_M1_M2_mm << " random " << ur.T_M1_M2_mm;
  EXPECT_LT(TargetRatio(ua, CalibrationModel::kRigid, 0.1, 0.01),
            TargetRatio(ur, CalibrationModel::kRigid, 0.1, 0.01));
}

TEST(AdviseNextPoseTest, SaysWhyWhenThereIsNoAdvice) {
  const Cell cell;
  const NextPoseAdvice none = AdviseNextPose(Predict(cell, {}), {}, {}, {});
  EXPECT_FALSE(none.ok);
  EXPECT_NE(none.message.find("no poses yet"), std::string::npos);
  std::vector<PoseSubset> poses = {cell.Coupled(cell.q1h)};
  NextPoseOptions stuck;
  stuck.candidates = 20;
  stuck.max_joint_step_rad = 1e-9;  // no candidate can be reached
  const NextPoseAdvice a = AdviseNextPose(Predict(cell, poses), poses, {}, stuck);
  EXPECT_FALSE(a.ok);
  EXPECT_NE(a.message.find("none of 20 candidate poses"), std::string::npos) << a.message;
  EXPECT_EQ(ToJson(a)["candidates"]["drawn"], 20);
}

}  // namespace
}  // namespace kinecal
