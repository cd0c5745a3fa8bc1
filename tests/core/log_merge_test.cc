#include "kinecal/log_merge.h"

#include <gtest/gtest.h>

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
  JointLog holed;
  for (std::size_t i = 0; i < log2.size(); ++i) {
    if (log2.t[i] > 0.3 && log2.t[i] < 0.5) continue;
    holed.t.push_back(log2.t[i]);
    holed.q.push_back(log2.q[i]);
  }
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

}  // namespace
}  // namespace kinecal
