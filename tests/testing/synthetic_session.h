// Synthetic recordings of two coupled robots for tests and benchmarks (no gtest dependency).
//
// The truth is a pair of constant transforms T_M1_M2 (base of robot 2 in base of robot 1) and
// T_E1_E2 (flange 2 in flange 1). Robot 1 dwells at a sequence of configurations joined by
// minimum-jerk joint-space moves; robot 2's configuration closes the chain,
//   T_M2_E2 = inverse(T_M1_M2) * T_M1_E1 * T_E1_E2,
// solved by kinecal::SolveIk. Each controller's log is then sampled at its own
// rate and phase, with a latency, dropped packets and Gaussian encoder noise.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "kinecal/joint_log.h"
#include "kinecal/robot_model.h"
#include "kinecal/se3.h"

namespace kinecal::testing {

/// The ground truth of a coupled pair.
struct CoupledTruth {
  Pose T_M1_M2;
  Pose T_E1_E2;
};

struct SessionSpec {
  int distinct_poses = 16;       ///< dwell configurations
  int returns = 2;               ///< extra dwells that revisit earlier configurations exactly
  double dwell_s = 2.0;          ///< time held still at each pose [s]
  double move_s = 1.0;           ///< duration of each minimum-jerk move [s]
  double rate1_hz = 125.0;       ///< robot 1's controller rate
  double rate2_hz = 125.0;       ///< robot 2's controller rate
  double phase1_s = 0.0;         ///< time of robot 1's first sample [s]
  double phase2_s = 0.0037;      ///< time of robot 2's first sample [s]
  double lag2_s = 0.008;         ///< robot 2's sample stamped t holds its state at t - lag2_s
  double drop_probability = 0.01;  ///< chance that a sample is lost
  double noise_rad = 2e-5;       ///< standard deviation of the encoder noise [rad]
  double pose_spread_m = 0.12;   ///< flange positions spread +- this about the centre [m]
  double pose_spread_rad = 0.5;  ///< flange orientations spread +- this about each axis [rad]
  /// If non-zero, every pose's flange orientation differs from the centre's only by a rotation
  /// about this unit axis of the flange frame (degenerate data: all motions about one axis).
  Eigen::Vector3d rotation_axis = Eigen::Vector3d::Zero();
  double knot_dt_s = 0.01;       ///< robot 2's closure is solved at this spacing during moves [s]
  std::uint64_t seed = 1;
};

struct SyntheticSession {
  JointLog log1, log2;
  /// The noise-free configurations of the dwells, in visiting order.
  std::vector<Vector6d> dwell_q1, dwell_q2;
  double duration_s = 0.0;
};

/// Builds a session. Throws std::runtime_error if a closure solve fails (never for the defaults).
SyntheticSession MakeSession(const RobotModel& r1, const RobotModel& r2, const CoupledTruth& truth,
                             const SessionSpec& spec);

/// Writes a log in the RTDE recorder's layout: `timestamp`, target_q_*, actual_q_*, actual_qd_*
/// (the unused columns hold plausible values), space- or comma-separated.
std::string ToRtdeText(const JointLog& log, bool comma_separated = false);
/// Writes a merged A_Raw log (t, q1_*, q2_*), space-separated.
std::string ToMergedText(const MergedLog& log);

}  // namespace kinecal::testing
