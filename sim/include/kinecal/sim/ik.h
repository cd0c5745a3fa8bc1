// Inverse kinematics on core's RobotModel: damped Gauss-Newton (Levenberg-Marquardt) on the
// geometric Jacobian. Used to close the chain at the start pose (robot 2 from robot 1's flange
// and the coupler) and to check that target poses are reachable.
#pragma once

#include <string>

#include "kinecal/robot_model.h"

namespace kinecal::sim {

struct IkOptions {
  int max_iterations = 200;
  double tolerance_m = 1e-12;     ///< converged when the position error is below this
  double tolerance_rad = 1e-12;   ///< and the rotation error below this
  double initial_damping = 1e-3;  ///< LM damping lambda (scaled by the step outcome)
};

struct IkResult {
  bool converged = false;
  Eigen::VectorXd q;              ///< best joint values found [rad]
  double error_m = 0.0, error_rad = 0.0;
  int iterations = 0;
};

/// Joint values q with model.Fk(q) = T_root_tip, starting from q_seed (which picks the branch).
/// Never throws for unreachable targets: converged is false and q is the closest point found.
IkResult SolveIk(const RobotModel& model, const Pose& T_root_tip, const Eigen::VectorXd& q_seed,
                 const IkOptions& options = {});

/// Whether every q_i lies within [lower_i + margin, upper_i - margin].
bool WithinLimits(const RobotModel& model, const Eigen::VectorXd& q, double margin_rad);

}  // namespace kinecal::sim
