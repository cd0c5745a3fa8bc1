// Putting two robots' joint logs, sampled at their own phases and rates, onto one timeline.
#pragma once

#include "kinecal/joint_log.h"

namespace kinecal {

/// Which robot's sample times form the merged timeline.
enum class MergeTimeline { kRobot1, kRobot2 };

struct MergeOptions {
  /// The other robot's state is interpolated at each sample time of this robot.
  MergeTimeline timeline = MergeTimeline::kRobot1;
  /// Never interpolate across a gap between two consecutive samples of the other robot that is
  /// longer than this [s]; such timeline samples are dropped. Also used by the stationary filter:
  /// a dwell never spans a gap on the merged timeline longer than this.
  double max_gap_s = 0.05;
};

struct MergeResult {
  MergedLog log;
  /// Timeline samples dropped because the other robot's bracketing samples were more than
  /// max_gap_s apart.
  int dropped_gap = 0;
  /// Timeline samples dropped because they lie before the other robot's first or after its last
  /// sample (no extrapolation).
  int dropped_outside = 0;
};

/// Pairs each sample of the timeline robot with the other robot's joint angles linearly
/// interpolated at the same time [s]. Both logs must have strictly increasing timestamps (as the
/// readers guarantee); an empty log gives an empty result.
MergeResult MergeLogs(const JointLog& log1, const JointLog& log2, const MergeOptions& options);

}  // namespace kinecal
