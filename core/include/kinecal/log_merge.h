// Putting two robots' joint logs, sampled at their own phases and rates, onto one timeline.
#pragma once

#include <cstddef>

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

/// MergeLogs as a loop over two logs that grow at their ends (a live recording): each Advance
/// merges the timeline samples whose merge is final. MergeLogs is one Advance over the whole
/// logs, so logs fed in pieces give the very same merged log and counts.
class LogMerger {
 public:
  explicit LogMerger(const MergeOptions& options) : options_(options) {}

  /// Merges (or drops and counts) into *result the next timeline samples of log1 / log2 that
  /// are final: those before the other robot's last sample (interpolated between two of its
  /// samples that can no longer change); with `complete` (no sample will follow) all of them.
  /// log1 and log2 are the same logs at every call, only grown at their ends. The work is
  /// bounded by the new samples.
  void Advance(const JointLog& log1, const JointLog& log2, bool complete, MergeResult* result);
  /// Timeline samples decided so far (merged or dropped).
  std::size_t done() const { return i_; }

 private:
  MergeOptions options_;
  std::size_t i_ = 0;  // the next timeline sample
  std::size_t k_ = 0;  // the last sample of the other log at or before it
};

/// Pairs each sample of the timeline robot with the other robot's joint angles linearly
/// interpolated at the same time [s]. Both logs must have strictly increasing timestamps (as the
/// readers guarantee); an empty log gives an empty result.
MergeResult MergeLogs(const JointLog& log1, const JointLog& log2, const MergeOptions& options);

}  // namespace kinecal
