// The stationary filter of Gaspar et al. 2018, Eq. (13):
//   A_Filt = {(theta1^n, theta2^n) | ||(theta1_dot^n, theta2_dot^n)||_2 < epsilon},
// with joint velocities estimated robustly from noisy encoder angles, and a minimum dwell time.
#pragma once

#include <cstddef>
#include <vector>

#include "kinecal/joint_log.h"

namespace kinecal {

struct StationaryOptions {
  /// false: every merged sample counts as stationary and the whole log (split at gaps) forms
  /// dwells regardless of min_dwell_s (for diagnosis: shows what the filter removes).
  bool enabled = true;
  /// Width of the time window [s] of the local linear regression that estimates each joint
  /// velocity (centred on the sample; one-sided at the ends of the log and at gaps).
  double velocity_window_s = 0.2;
  /// epsilon of Eq. (13): a sample is stationary when the norm of the 12-vector of both robots'
  /// joint velocities is below this [rad/s].
  double max_speed_rad_s = 0.01;
  /// A contiguous run of stationary samples is kept only if it lasts at least this long [s].
  double min_dwell_s = 1.0;
  /// A run is broken where consecutive merged samples are further apart than this [s].
  double max_gap_s = 0.05;
};

/// A contiguous run of stationary samples: indices [begin, end) into the merged log.
struct Dwell {
  std::size_t begin = 0;
  std::size_t end = 0;
};

struct StationaryResult {
  /// Runs at least min_dwell_s long, in time order.
  std::vector<Dwell> dwells;
  /// Samples with speed below max_speed_rad_s (before the dwell-time check).
  int stationary_samples = 0;
  /// Samples inside the kept dwells.
  int dwell_samples = 0;
  /// Runs dropped for being shorter than min_dwell_s.
  int short_dwells = 0;
};

/// The joint speed ||(theta1_dot, theta2_dot)||_2 [rad/s] at every merged sample, each joint's
/// velocity being the slope of a least-squares line through the samples within
/// +-window_s / 2 (not crossing a gap longer than max_gap_s). Samples whose window holds fewer
/// than three samples get +infinity (never stationary).
std::vector<double> EstimateJointSpeed(const MergedLog& log, double window_s, double max_gap_s);

/// Finds the dwells (Eq. 13 plus the minimum dwell time).
StationaryResult FindDwells(const MergedLog& log, const StationaryOptions& options);

}  // namespace kinecal
