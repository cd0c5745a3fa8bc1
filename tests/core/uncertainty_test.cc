#include "kinecal/uncertainty.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "kinecal_testing.h"
#include "synthetic_cell.h"

namespace kinecal {
namespace {

double WorstStdMm(const Eigen::Matrix3d& c) {
  return 1e3 * std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c).eigenvalues().maxCoeff());
}

using Cell = testing::Ur10Cell;

TEST(UncertaintyTest, AgreesWithTheCalibrationsOwnCovariance) {
  const Cell cell;
  std::mt19937_64 rng(3);
  // Noise of averaged poses: 2e-5 rad over 100 samples.
  const std::vector<PoseSubset> poses = cell.Poses(20, 0.4, 2e-6, rng);
  for (CalibrationModel model : {CalibrationModel::kRigid, CalibrationModel::kKinematic}) {
    const KinematicCalibrationResult r =
        CalibrateKinematics(poses, cell.r, cell.r, cell.Start(poses), model);
    ASSERT_TRUE(r.ok()) << r.message;
    const PredictedUncertainty u = SummarizeUncertainty(r, poses);
    ASSERT_TRUE(u.ok);
    // Equal but for the whitening, which CalibrateKinematics linearises at its start and the
    // summary at the answer (parts per million apart here).
    EXPECT_NEAR(u.T_M1_M2_mm, WorstStdMm(r.covariance_T_M1_M2.topLeftCorner<3, 3>()),
                1e-4 * u.T_M1_M2_mm)
        << CalibrationModelName(model);
    EXPECT_GT(u.relative_mm, 0);
    EXPECT_GT(u.relative_deg, 0);
    EXPECT_GT(u.aligned_mm, 0);
    EXPECT_GT(u.aligned_deg, 0);
    if (model == CalibrationModel::kKinematic) {
      // T_M1_M2 is only as good as the base prior (0.5 mm); the relative pose is far better.
      EXPECT_GT(u.T_M1_M2_mm, 0.1);
      EXPECT_LT(u.relative_mm, 0.2 * u.T_M1_M2_mm);
    }
  }
}

TEST(UncertaintyTest, PredictedStdMatchesTheSpreadOfTheRigidAnswer) {
  // The predicted std of T_M1_M2 against the spread of the rigid answer over noise draws on the
  // same configurations: the std along the worst direction should be that spread (200 draws:
  // the sample std is within +-10% of the true one with 95% probability).
  const Cell cell;
  std::mt19937_64 rng(11);
  const std::vector<PoseSubset> clean = cell.Poses(12, 0.4, 0, rng);
  const double sigma = 2e-6;  // per averaged pose
  KinematicCalibrationOptions o;
  o.joint_noise_rad = sigma * 10;  // 100 samples each
  o.floor_sigma_m = o.floor_sigma_rad = 1e-10;  // the draws below have no other noise
  const KinematicCalibrationResult predicted =
      PredictCalibration(clean, cell.r, cell.r, cell.X, cell.Y, CalibrationModel::kRigid, o);
  ASSERT_TRUE(predicted.ok()) << predicted.message;
  const PredictedUncertainty u = SummarizeUncertainty(predicted, clean, o);
  ASSERT_TRUE(u.ok);
  // Worst direction of the predicted translation covariance.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(predicted.covariance_T_M1_M2.topLeftCorner<3, 3>());
  const Eigen::Vector3d worst = es.eigenvectors().col(2);
  std::normal_distribution<double> g(0, sigma);
  const int trials = 200;
  double sum2 = 0;
  for (int t = 0; t < trials; ++t) {
    std::vector<PoseSubset> noisy = clean;
    for (PoseSubset& s : noisy) {
      for (int i = 0; i < 6; ++i) s.q1[i] += g(rng), s.q2[i] += g(rng);
    }
    // The estimator the covariance describes: the whitened least-squares refit of the rigid
    // model (the plain solvers weight the poses differently and spread more).
    const KinematicCalibrationResult rigid =
        CalibrateKinematics(noisy, cell.r, cell.r, cell.Start(noisy), CalibrationModel::kRigid, o);
    ASSERT_TRUE(rigid.ok()) << rigid.message;
    // Right perturbation: T = X Exp(xi), so the translation error in X's frame.
    const Eigen::Vector3d d = cell.X.rotation().transpose() * (rigid.T_M1_M2.translation() - cell.X.translation());
    sum2 += std::pow(worst.dot(d), 2);
  }
  const double observed_mm = 1e3 * std::sqrt(sum2 / trials);
  EXPECT_GT(observed_mm, 0.75 * u.T_M1_M2_mm) << "predicted " << u.T_M1_M2_mm;
  EXPECT_LT(observed_mm, 1.3 * u.T_M1_M2_mm) << "predicted " << u.T_M1_M2_mm;
}

TEST(UncertaintyTest, MorePosesAndLargerRotationsShrinkTheStd) {
  const Cell cell;
  std::mt19937_64 rng(5);
  auto std_of = [&](int n, double spread) {
    const auto poses = cell.Poses(n, spread, 0, rng);
    const auto p = PredictCalibration(poses, cell.r, cell.r, cell.X, cell.Y, CalibrationModel::kRigid);
    EXPECT_TRUE(p.ok()) << p.message;
    return SummarizeUncertainty(p, poses);
  };
  const PredictedUncertainty few = std_of(6, 0.4), many = std_of(40, 0.4), narrow = std_of(40, 0.05);
  EXPECT_LT(many.T_M1_M2_mm, 0.7 * few.T_M1_M2_mm);
  EXPECT_LT(many.T_M1_M2_deg, 0.7 * few.T_M1_M2_deg);
  EXPECT_LT(many.T_M1_M2_mm, 0.3 * narrow.T_M1_M2_mm);
}

TEST(UncertaintyTest, RotationAboutOneAxisIsNotDetermined) {
  const Cell cell;
  std::vector<PoseSubset> poses;
  for (int k = 0; k < 8; ++k) {
    PoseSubset s;
    s.q1 = cell.q1h;
    s.q1[5] += 0.2 * k;  // only the last wrist joint turns: one rotation axis
    s.q2 = SolveIk(cell.r, cell.X.inverse() * cell.r.Fk(s.q1) * cell.Y, cell.q2h, 500).q;
    s.samples = 100;
    poses.push_back(s);
  }
  const auto p = PredictCalibration(poses, cell.r, cell.r, cell.X, cell.Y, CalibrationModel::kRigid);
  EXPECT_FALSE(p.ok());
  EXPECT_NE(p.message.find("singular"), std::string::npos);
  EXPECT_FALSE(SummarizeUncertainty(p, poses).ok);
}

TEST(UncertaintyTest, AModelThatDoesNotFitMeetsNoTarget) {
  // Arms with millimetre kinematic deviations calibrated with the rigid model over the nominal
  // kinematics: the residuals are far beyond the encoder noise, and however small the predicted
  // std, the error (millimetres of bias) is not bounded by it.
  const Cell cell;
  std::mt19937_64 rng(8);
  const RobotModel true1 = cell.r.WithDhDeltas(testing::DrawUrDeviations(5e-4, 2e-3, rng));
  const RobotModel true2 = cell.r.WithDhDeltas(testing::DrawUrDeviations(5e-4, 2e-3, rng));
  const Pose Y = true1.Fk(cell.q1h).inverse() * cell.X * true2.Fk(cell.q2h);
  std::vector<PoseSubset> poses =
      testing::CoupledSubsets(true1, true2, cell.X, Y, cell.q1h, cell.q2h, 30, 0.4, 2e-6, rng);
  for (PoseSubset& p : poses) p.samples = 100;
  const KinematicCalibrationResult r =
      CalibrateKinematics(poses, cell.r, cell.r, cell.Start(poses), CalibrationModel::kRigid);
  ASSERT_TRUE(r.ok()) << r.message;
  const PredictedUncertainty u = SummarizeUncertainty(r, poses);
  ASSERT_TRUE(u.ok);
  EXPECT_GT(u.variance_factor, 100 * kMaxVarianceFactor);
  EXPECT_FALSE(u.model_fits());
  EXPECT_NE(MisfitNote(u).find("the model does not fit: variance factor"), std::string::npos);
  EXPECT_FALSE(MeetsTarget(u, CalibrationModel::kRigid, 1e3, 1e3));
  EXPECT_LT(TargetRatio(u, CalibrationModel::kRigid, 1e3, 1e3), 1.0);  // the bound alone would say met
  // The kinematic model fits the same data.
  const KinematicCalibrationResult k =
      CalibrateKinematics(poses, cell.r, cell.r, cell.Start(poses), CalibrationModel::kKinematic);
  ASSERT_TRUE(k.ok()) << k.message;
  EXPECT_TRUE(SummarizeUncertainty(k, poses).model_fits()) << k.variance_factor;
  EXPECT_EQ(MisfitNote(SummarizeUncertainty(k, poses)), "");
}

TEST(UncertaintyTest, TargetsByModel) {
  // The target bounds the error: std x kErrorBoundFactor.
  const double k = kErrorBoundFactor;
  PredictedUncertainty u;
  u.ok = true;
  u.T_M1_M2_mm = 0.08 / k;
  u.T_M1_M2_deg = 0.02 / k;
  u.aligned_mm = 0.05 / k;
  u.aligned_deg = 0.005 / k;
  u.relative_mm = 1.0;  // not the target of either model
  EXPECT_FALSE(MeetsTarget(u, CalibrationModel::kRigid, 0.1, 0.01));  // rotation 2x over
  EXPECT_NEAR(TargetRatio(u, CalibrationModel::kRigid, 0.1, 0.01), 2.0, 1e-12);
  EXPECT_TRUE(MeetsTarget(u, CalibrationModel::kKinematic, 0.1, 0.01));
  EXPECT_NEAR(TargetRatio(u, CalibrationModel::kKinematic, 0.1, 0.01), 0.5, 1e-12);
  // A std at the target is not enough: the bound is 2.8 times over.
  u.T_M1_M2_mm = 0.1;
  u.T_M1_M2_deg = 0.001;
  EXPECT_FALSE(MeetsTarget(u, CalibrationModel::kRigid, 0.1, 0.01));
  u.ok = false;
  EXPECT_FALSE(MeetsTarget(u, CalibrationModel::kKinematic, 1e9, 1e9));
}

}  // namespace
}  // namespace kinecal
