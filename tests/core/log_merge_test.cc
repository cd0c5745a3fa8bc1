#include "kinecal/log_merge.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace kinecal {
namespace {

constexpr double kExact = 1e-12;

// q_j(t) = slope_j * t + j: linear signals interpolate exactly.
Vector6d Linear(double t, double slope) {
  Vector6d q;
  for (int j = 0; j < kLogJoints; ++j) q[j] = slope * (j + 1) * t + j;
  return q;
}

JointLog Stream(double phase, double rate, double duration, double slope) {
  JointLog log;
  for (double t = phase; t <= duration; t += 1.0 / rate) {
    log.t.push_back(t);
    log.q.push_back(Linear(t, slope));
  }
  return log;
}

// The log without its samples in (from, to).
JointLog Holed(const JointLog& log, double from, double to) {
  JointLog holed;
  for (std::size_t i = 0; i < log.size(); ++i) {
    if (log.t[i] > from && log.t[i] < to) continue;
    holed.t.push_back(log.t[i]);
    holed.q.push_back(log.q[i]);
  }
  return holed;
}

TEST(LogMergeTest, InterpolatesTheOtherRobotAtEachTimelineSample) {
  const JointLog log1 = Stream(0.001, 125.0, 2.0, 0.3);
  const JointLog log2 = Stream(0.0047, 500.0, 2.0, -0.7);
  const MergeResult m = MergeLogs(log1, log2, {});
  EXPECT_EQ(m.dropped_gap, 0);
  EXPECT_EQ(m.dropped_outside, 1);  // robot 1's first sample precedes robot 2's first
  ASSERT_EQ(m.log.size() + 1, log1.size());
  for (std::size_t i = 0; i < m.log.size(); ++i) {
    EXPECT_EQ(m.log.t[i], log1.t[i + 1]);
    EXPECT_LT((m.log.q1[i] - log1.q[i + 1]).norm(), kExact);
    EXPECT_LT((m.log.q2[i] - Linear(m.log.t[i], -0.7)).norm(), 1e-9);
  }
}

TEST(LogMergeTest, Robot2Timeline) {
  const JointLog log1 = Stream(0.0, 125.0, 1.0, 0.3);
  const JointLog log2 = Stream(0.003, 125.0, 0.9, -0.7);
  MergeOptions options;
  options.timeline = MergeTimeline::kRobot2;
  const MergeResult m = MergeLogs(log1, log2, options);
  ASSERT_EQ(m.log.size(), log2.size());
  for (std::size_t i = 0; i < m.log.size(); ++i) {
    EXPECT_LT((m.log.q1[i] - Linear(m.log.t[i], 0.3)).norm(), 1e-9);
    EXPECT_LT((m.log.q2[i] - log2.q[i]).norm(), kExact);
  }
}

TEST(LogMergeTest, NeverInterpolatesAcrossALongGapAndCountsTheDrops) {
  const JointLog log1 = Stream(0.0, 100.0, 1.0, 0.3);
  JointLog log2 = Stream(0.0025, 100.0, 1.0, -0.7);
  // Remove robot 2's samples in (0.3, 0.5): a 0.2 s gap.
  const JointLog holed = Holed(log2, 0.3, 0.5);
  MergeOptions options;
  options.max_gap_s = 0.05;
  const MergeResult m = MergeLogs(log1, holed, options);
  // Robot 2's samples either side of the gap are at 0.2925 and 0.5025: robot 1's samples at
  // 0.30 ... 0.50 fall into it.
  EXPECT_EQ(m.dropped_gap, 21);
  for (double t : m.log.t) EXPECT_FALSE(t > 0.2925 && t < 0.5025) << t;
  // A single dropped packet (0.02 s gap) is bridged.
  JointLog one_drop = log2;
  one_drop.t.erase(one_drop.t.begin() + 50);
  one_drop.q.erase(one_drop.q.begin() + 50);
  EXPECT_EQ(MergeLogs(log1, one_drop, options).dropped_gap, 0);
}

TEST(LogMergeTest, EmptyOtherLogDropsEverything) {
  const JointLog log1 = Stream(0.0, 100.0, 0.5, 0.3);
  const MergeResult m = MergeLogs(log1, JointLog{}, {});
  EXPECT_EQ(m.log.size(), 0u);
  EXPECT_EQ(m.dropped_outside, static_cast<int>(log1.size()));
}

JointLog Head(const JointLog& log, std::size_t n) {
  JointLog h;
  h.t.assign(log.t.begin(), log.t.begin() + n);
  h.q.assign(log.q.begin(), log.q.begin() + n);
  return h;
}

// Two logs growing by turns, one far ahead at times: each timeline sample is merged once the
// other log extends past it, and the result is the batch merge's, bit for bit.
TEST(LogMergeTest, LogsGrowingByTurnsMergeAsTheWholeLogs) {
  // A gap in each log.
  const JointLog log1 = Holed(Stream(0.001, 125.0, 3.0, 0.3), 2.0, 2.2);
  const JointLog log2 = Holed(Stream(0.0047, 125.0, 3.0, -0.7), 1.0, 1.2);
  for (const MergeTimeline timeline : {MergeTimeline::kRobot1, MergeTimeline::kRobot2}) {
    MergeOptions options;
    options.timeline = timeline;
    const MergeResult batch = MergeLogs(log1, log2, options);
    LogMerger merger(options);
    MergeResult live;
    std::size_t n1 = 0, n2 = 0;
    for (int step = 0; n1 < log1.size() || n2 < log2.size(); ++step) {
      n1 = std::min(log1.size(), n1 + (step % 5 == 0 ? 90 : 3));
      n2 = std::min(log2.size(), n2 + 4);
      const JointLog h1 = Head(log1, n1), h2 = Head(log2, n2);
      merger.Advance(h1, h2, false, &live);
      const JointLog& timeline_log = timeline == MergeTimeline::kRobot1 ? h1 : h2;
      const JointLog& other = timeline == MergeTimeline::kRobot1 ? h2 : h1;
      // Decided: exactly the timeline samples before the other log's last one.
      std::size_t before = 0;
      while (before < timeline_log.size() && !other.t.empty() &&
             timeline_log.t[before] < other.t.back()) {
        ++before;
      }
      EXPECT_EQ(merger.done(), before);
    }
    merger.Advance(log1, log2, true, &live);
    EXPECT_EQ(live.log.t, batch.log.t);
    ASSERT_EQ(live.log.size(), batch.log.size());
    for (std::size_t i = 0; i < batch.log.size(); ++i) {
      ASSERT_TRUE(live.log.q1[i] == batch.log.q1[i] && live.log.q2[i] == batch.log.q2[i]) << i;
    }
    EXPECT_EQ(live.dropped_gap, batch.dropped_gap);
    EXPECT_GT(batch.dropped_gap, 0);
    EXPECT_EQ(live.dropped_outside, batch.dropped_outside);
  }
}

}  // namespace
}  // namespace kinecal
