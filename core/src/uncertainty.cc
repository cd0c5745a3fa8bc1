#include "kinecal/uncertainty.h"

#include "kinecal/se3.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace kinecal {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Directions with information below this fraction of the prior's are unobservable (as in
// CalibrateKinematics).
constexpr double kUnobserved = 0.01;

// sqrt of the largest eigenvalue of a 3 x 3 covariance block.
double WorstStd(const Eigen::Matrix3d& block) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (block + block.transpose()),
                                                           Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
}

// Prior-scaled units: pose twists by the length / angle prior stds, corrections by theirs.
Eigen::VectorXd UnitScale(const KinematicCalibrationResult& r, const KinematicCalibrationOptions& o) {
  const int n1 = static_cast<int>(r.p1.size()), n2 = static_cast<int>(r.p2.size());
  Eigen::VectorXd s(12 + n1 + n2);
  for (int i = 0; i < 12; ++i) s[i] = (i % 6) < 3 ? o.prior_sigma_length_m : o.prior_sigma_angle_rad;
  auto fill = [&](const RobotModel& m, int offset, int count) {
    if (count == 0) return;
    const KinematicModel k(m);
    for (int i = 0; i < count; ++i) {
      s[offset + i] = k.parameters()[i].is_length ? o.prior_sigma_length_m : o.prior_sigma_angle_rad;
    }
  };
  fill(r.robot1, 12, n1);
  fill(r.robot2, 12 + n1, n2);
  return s;
}

}  // namespace

Eigen::MatrixXd DataInformation(const KinematicCalibrationResult& estimate,
                                const std::vector<PoseSubset>& poses,
                                const KinematicCalibrationOptions& options) {
  const int n = 12 + static_cast<int>(estimate.p1.size() + estimate.p2.size());
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(n, n);
  for (const PoseSubset& pose : poses) {
    const Eigen::MatrixXd rows = ClosureInformationRows(estimate, pose, options);
    F.noalias() += rows.transpose() * rows;
  }
  return F;
}

PredictedUncertainty SummarizeInformation(const KinematicCalibrationResult& estimate,
                                          const Eigen::MatrixXd& F_data,
                                          const Eigen::VectorXd& prior_information,
                                          double variance_scale, const PredictionGeometry& geometry,
                                          const KinematicCalibrationOptions& options) {
  PredictedUncertainty u;
  const int n = static_cast<int>(F_data.rows());
  if (n < 12 || prior_information.size() != n) return u;
  const Eigen::VectorXd s = UnitScale(estimate, options);
  // Scaled data information; its eigenvectors below kUnobserved are the unobservable directions.
  const Eigen::MatrixXd F_s = s.asDiagonal() * F_data * s.asDiagonal();
  const Eigen::MatrixXd H_s = F_s + Eigen::MatrixXd((prior_information.array() * s.array().square()).matrix().asDiagonal());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eh(0.5 * (H_s + H_s.transpose()));
  if (eh.info() != Eigen::Success || eh.eigenvalues().minCoeff() <= 1e-12 * std::max(1.0, eh.eigenvalues().maxCoeff())) {
    return u;  // T_M1_M2 / T_E1_E2 not determined
  }
  const Eigen::MatrixXd cov = variance_scale * s.asDiagonal() * eh.eigenvectors() *
                              eh.eigenvalues().cwiseInverse().asDiagonal() *
                              eh.eigenvectors().transpose() * s.asDiagonal();
  u.T_M1_M2_mm = 1e3 * WorstStd(cov.block<3, 3>(0, 0));
  u.T_M1_M2_deg = 180.0 / kPi * WorstStd(cov.block<3, 3>(3, 3));
  // The observable part: pseudo-inverse of the data information over its observed directions.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ef(0.5 * (F_s + F_s.transpose()));
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    if (ef.eigenvalues()[i] >= kUnobserved) inv[i] = 1.0 / ef.eigenvalues()[i];
  }
  const Eigen::MatrixXd cov_obs = variance_scale * s.asDiagonal() * ef.eigenvectors() *
                                  inv.asDiagonal() * ef.eigenvectors().transpose() * s.asDiagonal();
  for (const Eigen::MatrixXd& J : geometry.relative) {
    const Eigen::Matrix<double, 6, 6> c = J * cov_obs * J.transpose();
    u.relative_mm = std::max(u.relative_mm, 1e3 * WorstStd(c.block<3, 3>(0, 0)));
    u.relative_deg = std::max(u.relative_deg, 180.0 / kPi * WorstStd(c.block<3, 3>(3, 3)));
  }
  // Flange-aligned, from the full covariance.
  for (int k = 0; k + 6 <= geometry.aligned.rows(); k += 6) {
    const Eigen::MatrixXd J = geometry.aligned.middleRows(k, 6);
    const Eigen::Matrix<double, 6, 6> c = J * cov * J.transpose();
    u.aligned_mm = std::max(u.aligned_mm, 1e3 * WorstStd(c.block<3, 3>(0, 0)));
    u.aligned_deg = std::max(u.aligned_deg, 180.0 / kPi * WorstStd(c.block<3, 3>(3, 3)));
  }
  u.ok = std::isfinite(u.T_M1_M2_mm) && std::isfinite(u.relative_mm) && std::isfinite(u.aligned_mm);
  return u;
}

PredictedUncertainty SummarizeUncertainty(const KinematicCalibrationResult& estimate,
                                          const std::vector<PoseSubset>& poses,
                                          const KinematicCalibrationOptions& options) {
  if (!estimate.ok() || estimate.covariance.rows() == 0) return {};
  const double scale =
      options.scale_covariance ? std::max(1.0, estimate.variance_factor) : 1.0;
  PredictedUncertainty u = SummarizeInformation(estimate, DataInformation(estimate, poses, options),
                              PriorInformation(estimate, options), scale,
                              MakePredictionGeometry(estimate, poses), options);
  u.variance_factor = estimate.variance_factor;
  return u;
}

bool PredictedUncertainty::model_fits() const { return variance_factor <= kMaxVarianceFactor; }

PredictionGeometry MakePredictionGeometry(const KinematicCalibrationResult& estimate,
                                          const std::vector<PoseSubset>& poses) {
  PredictionGeometry g;
  g.relative.resize(poses.size());
  for (std::size_t k = 0; k < poses.size(); ++k) {
    RelativePoseJacobian(estimate, poses[k].q1, poses[k].q2, &g.relative[k]);
  }
  if (poses.empty()) return g;
  const std::vector<JointPair> configurations =
      UncoupledConfigurations(poses, kAlignedConfigurations, 0.3, 1);
  const int m = static_cast<int>(configurations.size());
  const int n = 12 + static_cast<int>(estimate.p1.size() + estimate.p2.size());
  Eigen::MatrixXd J(6 * m, n), A(6 * m, 12);
  for (int k = 0; k < m; ++k) {
    Eigen::MatrixXd Jk;
    const Pose T = RelativePoseJacobian(estimate, configurations[k].q1, configurations[k].q2, &Jk);
    J.middleRows(6 * k, 6) = Jk;
    A.block<6, 6>(6 * k, 0) = -Adjoint(T.inverse());
    A.block<6, 6>(6 * k, 6).setIdentity();
  }
  // Translations and rotations alike in metres and radians, as AlignFlangeOffsets fits them.
  const Eigen::MatrixXd AtA = A.transpose() * A;
  const Eigen::MatrixXd fit = A * AtA.ldlt().solve(A.transpose() * J);
  g.aligned = J - fit;
  return g;
}

double TargetRatio(const PredictedUncertainty& u, CalibrationModel model, double target_mm,
                   double target_deg) {
  if (!u.ok) return std::numeric_limits<double>::infinity();
  const bool rigid = model == CalibrationModel::kRigid;
  const double mm = rigid ? u.T_M1_M2_mm : u.aligned_mm;
  const double deg = rigid ? u.T_M1_M2_deg : u.aligned_deg;
  return kErrorBoundFactor * std::max(mm / target_mm, deg / target_deg);
}

bool MeetsTarget(const PredictedUncertainty& u, CalibrationModel model, double target_mm,
                 double target_deg) {
  return u.model_fits() && TargetRatio(u, model, target_mm, target_deg) <= 1.0;
}

std::string MisfitNote(const PredictedUncertainty& u) {
  if (u.model_fits()) return "";
  char why[160];
  std::snprintf(why, sizeof why,
                " (the model does not fit: variance factor %.3g > %g; try --model kinematic)",
                u.variance_factor, kMaxVarianceFactor);
  return why;
}

std::string DescribeUncertainty(const PredictedUncertainty& u) {
  char buf[240];
  std::snprintf(buf, sizeof buf,
                "T_M1_M2 %.4f mm, %.5f deg; relative flange pose %.4f mm, %.5f deg; aligned "
                "%.4f mm, %.5f deg",
                u.T_M1_M2_mm, u.T_M1_M2_deg, u.relative_mm, u.relative_deg, u.aligned_mm,
                u.aligned_deg);
  return buf;
}

}  // namespace kinecal
