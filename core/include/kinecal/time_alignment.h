// Aligning two controllers' clocks from their joint logs (continuous guidance, issue 18).
//
// The two flanges are screwed together, so the flange's angular speed is one signal seen by both
// robots: |omega_E1(t)| = |omega_E2(t)| (the coupler is rigid, and the norm of an angular
// velocity does not depend on the frame it is written in). Each log's |omega| comes from the
// forward kinematics of its own robot, on a uniform resample of the log on its own clock; the
// offset between the two is found by cross-correlation (coarse, over +- max_offset_s), then
// refined to a fraction of a sample by least squares (Gauss-Newton on the continuous offset) in
// windows along the session, and the drift is the slope of a weighted line through the windows'
// offsets.
//
// Convention (robot 2's clock against robot 1's, t_ref a reference time on robot 1's clock):
//   t2 - t_ref = (1 + drift) * (t1 - t_ref) + offset
// where t1 and t2 are the timestamps the two logs give one physical instant. With t_ref = 0 this
// is the simulator's convention for a controller clock against simulated time
// (sim/include/kinecal/sim/scenario.h: controller clock = (1 + drift) * t_sim + offset). The
// estimate takes t_ref at the middle of robot 1's log, where the offset and the drift are least
// correlated; a given mapping (pipeline.timing: given) has t_ref = 0.
#pragma once

#include <string>
#include <vector>

#include "kinecal/joint_log.h"
#include "kinecal/robot_model.h"

namespace kinecal {

/// Robot 2's clock against robot 1's (see the file comment).
struct ClockMapping {
  double offset_s = 0.0;         ///< t2 - t1 at t1 = reference_time_s [s]
  double drift = 0.0;            ///< dimensionless rate difference (1e-6 = 1 ppm)
  double reference_time_s = 0.0; ///< t_ref on robot 1's clock [s]

  /// Robot 1's timestamp of the instant robot 2 stamps t2.
  double ToRobot1(double t2) const {
    return reference_time_s + (t2 - reference_time_s - offset_s) / (1.0 + drift);
  }
  /// Robot 2's timestamp of the instant robot 1 stamps t1.
  double ToRobot2(double t1) const {
    return reference_time_s + (1.0 + drift) * (t1 - reference_time_s) + offset_s;
  }
};

/// A copy of robot 2's log with every timestamp mapped onto robot 1's clock (still strictly
/// increasing: drift > -1 is required, std::invalid_argument otherwise).
JointLog MapToRobot1Clock(const JointLog& log2, const ClockMapping& mapping);

struct TimeAlignmentOptions {
  /// The offset is searched within +- this of 0 [s] (the logs' timestamps must already agree
  /// this well, e.g. both stamped by one PC, or a given offset applied first).
  double max_offset_s = 0.5;
  /// The drift is assumed within +- this [ppm]; it widens each window's search about the coarse
  /// offset by max_drift_ppm * (distance from the middle of the log).
  double max_drift_ppm = 200.0;
  /// Period of the uniform resample of both logs [s].
  double sample_period_s = 0.008;
  /// |omega| is the rotation angle between the flange orientations +- this far apart, over
  /// twice this [s] (a symmetric difference: it smooths encoder noise without shifting time).
  double derivative_half_span_s = 0.02;
  /// Robot 1's log is cut into windows of about this length (the nearest whole number of
  /// them, at least one); each gives one offset [s].
  double window_s = 20.0;
  /// A sample "moves" when the flange turns faster than this [rad/s].
  double min_angular_speed_rad_s = 0.05;
  /// A window enters the fit only with at least this much moving time [s]...
  double min_window_motion_s = 1.0;
  /// ...and the whole log needs at least this much, else the result is degenerate [s].
  double min_motion_s = 2.0;
  /// Never interpolate a log across a gap between samples longer than this [s] (as merge).
  double max_gap_s = 0.05;
};

enum class TimeAlignmentStatus { kOk, kDegenerate };
/// "ok" or "degenerate".
std::string StatusName(TimeAlignmentStatus s);

/// One window's offset.
struct WindowOffset {
  /// Where in the window the offset was measured, robot 1's clock [s]: the middle of the
  /// window, or once measured the mean time weighted by the squared slopes of |omega|.
  double t_s = 0.0;
  double offset_s = 0.0;    ///< t2 - t1 in the window [s]
  double std_s = 0.0;       ///< its least-squares standard deviation [s]
  double motion_s = 0.0;    ///< moving time in the window [s]
  bool used = false;        ///< in the line fit (false: too little motion, or rejected)
};

struct TimeAlignmentResult {
  TimeAlignmentStatus status = TimeAlignmentStatus::kDegenerate;
  /// What was found, or why the clocks could not be aligned (and what to do).
  std::string message;
  /// The estimate (reference_time_s: the middle of robot 1's log). Degenerate: all zero, not
  /// to be used.
  ClockMapping mapping;
  /// Standard deviations of mapping.offset_s [s] and mapping.drift; the line fit's, scaled up by
  /// the windows' scatter when that exceeds their own std (Birge ratio).
  double offset_std_s = 0.0;
  double drift_std = 0.0;
  /// false: fewer than three windows entered the fit, the drift is taken as 0 (drift_std 0) and
  /// the message says so.
  bool drift_estimated = false;
  double coarse_offset_s = 0.0;    ///< the cross-correlation's peak [s]
  double peak_correlation = 0.0;   ///< its normalised correlation (1: the same signal)
  double motion_s = 0.0;           ///< moving time of robot 1's log [s]
  std::vector<WindowOffset> windows;
  bool ok() const { return status == TimeAlignmentStatus::kOk; }
};

/// Estimates robot 2's clock against robot 1's from the two logs of one coupled session and the
/// two robots' models (base -> flange, as the pipeline's FK). Degenerate data (too little
/// rotation of the flanges, logs that do not overlap, an ambiguous correlation) give status
/// kDegenerate and a message, never a silent zero. Deterministic.
TimeAlignmentResult EstimateTimeAlignment(const JointLog& log1, const JointLog& log2,
                                          const RobotModel& r1, const RobotModel& r2,
                                          const TimeAlignmentOptions& options = {});

}  // namespace kinecal
