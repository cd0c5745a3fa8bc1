// The stationary filter of Gaspar et al. 2018, Eq. (13):
//   A_Filt = {(theta1^n, theta2^n) | ||(theta1_dot^n, theta2_dot^n)||_2 < epsilon},
// with joint velocities estimated robustly from noisy encoder angles, and a minimum dwell time.
#pragma once

#include <cstddef>
#include <memory>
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
  /// The length of each run dropped for being short [s] (last minus first sample time), in
  /// time order (short_dwells entries).
  std::vector<double> short_dwell_s;
};

/// EstimateJointSpeed as a loop over a merged log that grows at its end (a live recording): each
/// Advance computes the speeds that the samples so far determine. EstimateJointSpeed is one
/// Advance over the whole log, so a log fed in pieces gets the very same numbers.
class JointSpeedEstimator {
 public:
  JointSpeedEstimator(double window_s, double max_gap_s);
  ~JointSpeedEstimator();
  JointSpeedEstimator(JointSpeedEstimator&&) noexcept;
  JointSpeedEstimator& operator=(JointSpeedEstimator&&) noexcept;

  /// Appends to *speed (which holds the speeds of the samples before done()) the speed of each
  /// following sample of `log` that is final: the log extends more than window_s / 2 past it
  /// (so its window can gain no sample); with `complete` (no sample will follow) every sample.
  /// `log` is the same log at every call, only grown at its end. The work is bounded by the new
  /// samples plus a window.
  void Advance(const MergedLog& log, bool complete, std::vector<double>* speed);
  /// Samples whose speed is final.
  std::size_t done() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// The joint speed ||(theta1_dot, theta2_dot)||_2 [rad/s] at every merged sample, each joint's
/// velocity being the slope of a least-squares line through the samples within
/// +-window_s / 2 (not crossing a gap longer than max_gap_s). Samples whose window holds fewer
/// than three samples get +infinity (never stationary).
std::vector<double> EstimateJointSpeed(const MergedLog& log, double window_s, double max_gap_s);

/// FindDwells as a loop over a merged log that grows at its end: a run of stationary samples is
/// closed (kept as a dwell or counted as short) once a sample with a final speed that is not
/// stationary, or a gap, follows it. FindDwells is one Advance over the whole log.
class DwellFinder {
 public:
  explicit DwellFinder(const StationaryOptions& options);

  /// Classifies the samples of `log` whose speed became final and appends the runs they close
  /// to *result (dwells and counts); with `complete` also the run at the end of the log. `log`
  /// is the same log at every call, only grown at its end.
  void Advance(const MergedLog& log, bool complete, StationaryResult* result);
  /// Samples classified so far (every one before is final).
  std::size_t done() const { return next_; }

 private:
  void Close(const MergedLog& log, std::size_t end, StationaryResult* result);

  StationaryOptions options_;
  JointSpeedEstimator speed_;
  std::vector<double> speeds_;  // of samples [0, speeds_.size())
  std::size_t next_ = 0;        // the first sample not yet classified
  bool in_run_ = false;         // samples [run_begin_, next_) are a stationary run still open
  std::size_t run_begin_ = 0;
};

/// Finds the dwells (Eq. 13 plus the minimum dwell time).
StationaryResult FindDwells(const MergedLog& log, const StationaryOptions& options);

}  // namespace kinecal
