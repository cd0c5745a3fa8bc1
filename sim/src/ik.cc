#include "kinecal/sim/ik.h"

#include <Eigen/Dense>

namespace kinecal::sim {
namespace {

constexpr double kMinDamping = 1e-12;
constexpr double kMaxDamping = 1e6;
constexpr double kDampingDecrease = 0.2;
constexpr double kDampingIncrease = 10.0;

// Pose error [v; w] in the root frame: translation difference and rotation vector of
// R_target R^T.
Vector6d PoseResidual(const Pose& T_target, const Pose& T) {
  Vector6d e;
  e.head<3>() = T_target.translation() - T.translation();
  e.tail<3>() = LogSO3(T_target.rotation() * T.rotation().transpose());
  return e;
}

// Geometric Jacobian [v; w] of the tip in the root frame.
Eigen::MatrixXd Jacobian(const RobotModel& model, const std::vector<Pose>& T_root_links) {
  const int n = model.dof();
  Eigen::MatrixXd J(6, n);
  const Eigen::Vector3d p_tip = T_root_links.back().translation();
  for (int i = 0; i < n; ++i) {
    const JointInfo& j = model.joints()[i];
    const Eigen::Vector3d axis = T_root_links[i].rotation() * j.axis;
    if (j.type == JointInfo::Type::kRevolute) {
      J.col(i) << axis.cross(p_tip - T_root_links[i].translation()), axis;
    } else {
      J.col(i) << axis, Eigen::Vector3d::Zero();
    }
  }
  return J;
}

}  // namespace

IkResult SolveIk(const RobotModel& model, const Pose& T_root_tip, const Eigen::VectorXd& q_seed,
                 const IkOptions& options) {
  IkResult result;
  result.q = q_seed;
  std::vector<Pose> links = model.FkAll(result.q);
  Vector6d e = PoseResidual(T_root_tip, links.back());
  double cost = e.squaredNorm();
  double lambda = options.initial_damping;
  for (int it = 0; it < options.max_iterations; ++it) {
    result.iterations = it;
    if (e.head<3>().norm() < options.tolerance_m && e.tail<3>().norm() < options.tolerance_rad) {
      result.converged = true;
      break;
    }
    const Eigen::MatrixXd J = Jacobian(model, links);
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * e;
    bool improved = false;
    while (lambda < kMaxDamping) {
      const Eigen::MatrixXd A =
          JtJ + lambda * Eigen::MatrixXd::Identity(model.dof(), model.dof());
      const Eigen::VectorXd dq = A.ldlt().solve(g);
      const Eigen::VectorXd q_new = result.q + dq;
      std::vector<Pose> links_new = model.FkAll(q_new);
      const Vector6d e_new = PoseResidual(T_root_tip, links_new.back());
      if (e_new.squaredNorm() < cost) {
        result.q = q_new;
        links = std::move(links_new);
        e = e_new;
        cost = e.squaredNorm();
        lambda = std::max(kMinDamping, lambda * kDampingDecrease);
        improved = true;
        break;
      }
      lambda *= kDampingIncrease;
    }
    if (!improved) break;  // a local minimum: the target is out of reach from this seed
  }
  result.error_m = e.head<3>().norm();
  result.error_rad = e.tail<3>().norm();
  if (!result.converged) {
    result.converged =
        result.error_m < options.tolerance_m && result.error_rad < options.tolerance_rad;
  }
  return result;
}

bool WithinLimits(const RobotModel& model, const Eigen::VectorXd& q, double margin_rad) {
  for (int i = 0; i < model.dof(); ++i) {
    const JointInfo& j = model.joints()[i];
    if (q[i] < j.lower + margin_rad || q[i] > j.upper - margin_rad) return false;
  }
  return true;
}

}  // namespace kinecal::sim
