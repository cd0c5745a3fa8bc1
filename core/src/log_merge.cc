#include "kinecal/log_merge.h"

namespace kinecal {

MergeResult MergeLogs(const JointLog& log1, const JointLog& log2, const MergeOptions& options) {
  const bool robot1_timeline = options.timeline == MergeTimeline::kRobot1;
  const JointLog& timeline = robot1_timeline ? log1 : log2;
  const JointLog& other = robot1_timeline ? log2 : log1;
  MergeResult result;
  MergedLog& merged = result.log;
  merged.t.reserve(timeline.size());
  merged.q1.reserve(timeline.size());
  merged.q2.reserve(timeline.size());

  // One forward sweep: k is the last sample of `other` at or before the timeline time.
  std::size_t k = 0;
  for (std::size_t i = 0; i < timeline.size(); ++i) {
    const double t = timeline.t[i];
    if (other.size() == 0 || t < other.t.front() || t > other.t.back()) {
      ++result.dropped_outside;
      continue;
    }
    while (k + 1 < other.size() && other.t[k + 1] <= t) ++k;
    Vector6d q_other;
    if (k + 1 == other.size()) {
      q_other = other.q[k];  // t equals the last sample's time
    } else {
      const double t0 = other.t[k], t1 = other.t[k + 1];
      if (t1 - t0 > options.max_gap_s) {
        ++result.dropped_gap;
        continue;
      }
      const double s = (t - t0) / (t1 - t0);
      q_other = (1.0 - s) * other.q[k] + s * other.q[k + 1];
    }
    merged.t.push_back(t);
    merged.q1.push_back(robot1_timeline ? timeline.q[i] : q_other);
    merged.q2.push_back(robot1_timeline ? q_other : timeline.q[i]);
  }
  return result;
}

}  // namespace kinecal
