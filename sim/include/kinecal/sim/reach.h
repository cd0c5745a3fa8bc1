// Checks of a joint configuration that planning needs beyond core's IK (kinecal::SolveIk):
// joint limits with a margin, and the distance from a singular configuration.
#pragma once

#include "kinecal/robot_model.h"

namespace kinecal::sim {

/// Whether every q_i lies within [lower_i + margin, upper_i - margin] [rad].
bool WithinLimits(const RobotModel& model, const Eigen::VectorXd& q, double margin_rad);

/// Smallest singular value of the geometric Jacobian at q (0 at a singular configuration; mixed
/// units, m per rad for the position rows and 1 for the rotation rows).
double MinSingularValue(const RobotModel& model, const Eigen::VectorXd& q);

}  // namespace kinecal::sim
