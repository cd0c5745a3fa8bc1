// The home configuration of a robot whose scenario gives no `q_seed_deg`: IK for the flange pose
// the operator's home asks of it, from many seeds, keeping the solutions within the joint limits
// with a margin and away from singular configurations, and preferring the most manipulable one.
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "kinecal/robot_model.h"
#include "kinecal/se3.h"

namespace kinecal::sim {

struct HomeSearchOptions {
  int seeds = 64;                   ///< IK starts, drawn uniformly within the joint limits
  std::uint64_t seed = 0x486f6d65;  ///< of their draw ("Home"): fixed, not the scenario's seed
  double limit_margin_rad = 0.15;   ///< solutions keep this far from every joint limit
  double min_singular_value = 0.05; ///< of the 6 x dof Jacobian (MinSingularValue)
};

/// The search's answer and, when it found nothing, why.
struct HomeSearchResult {
  bool ok = false;
  Eigen::VectorXd q;                ///< the chosen configuration [rad], each joint wrapped into
                                    ///< [-pi, pi] where its limits allow
  double manipulability = 0.0;      ///< sqrt(det(J J^T)) at q (Yoshikawa 1985)
  double min_singular_value = 0.0;  ///< at q
  int converged = 0;                ///< seeds whose IK reached the pose
  int within_limits = 0;            ///< of those, within the limits with the margin
  int regular = 0;                  ///< of those, away from singular configurations
  /// Why nothing was found ("" when ok): out of reach, joint limits or singular, with numbers.
  std::string message;
};

/// Searches a configuration of `model` with its tip at T_root_tip (options.seeds IK starts);
/// deterministic: the same inputs give the same answer. Among the solutions within the limits
/// and away from singularities, the one of largest manipulability (ties: the first found).
HomeSearchResult FindHomeConfiguration(const RobotModel& model, const Pose& T_root_tip,
                                       const HomeSearchOptions& options = {});

}  // namespace kinecal::sim
