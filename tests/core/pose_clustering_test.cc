#include "kinecal/pose_clustering.h"

#include <gtest/gtest.h>

#include <random>

namespace kinecal {
namespace {

constexpr std::uint64_t kSeed = 42;
constexpr double kNoise = 1e-4;

struct Builder {
  MergedLog log;
  std::vector<Dwell> dwells;
  std::mt19937_64 rng{kSeed};
  double t = 0.0;

  // Appends a dwell of n samples at (q1, q2) with encoder noise, optionally drifting.
  void AddDwell(const Vector6d& q1, const Vector6d& q2, int n, double drift_per_sample = 0.0) {
    std::normal_distribution<double> noise(0.0, kNoise);
    const std::size_t begin = log.size();
    for (int i = 0; i < n; ++i, t += 0.008) {
      Vector6d a = q1, b = q2;
      a[0] += drift_per_sample * i;
      for (int j = 0; j < kLogJoints; ++j) {
        a[j] += noise(rng);
        b[j] += noise(rng);
      }
      log.t.push_back(t);
      log.q1.push_back(a);
      log.q2.push_back(b);
    }
    dwells.push_back({begin, log.size()});
    t += 1.0;
  }
};

const Vector6d kA = Vector6d::Constant(0.1), kB = Vector6d::Constant(0.4);

TEST(PoseClusteringTest, AveragesEachDwell) {
  Builder b;
  b.AddDwell(kA, kB, 200);
  b.AddDwell(kB, kA, 200);
  const ClusterResult r = ClusterPoses(b.log, b.dwells, {});
  ASSERT_EQ(r.subsets.size(), 2u);
  EXPECT_EQ(r.found, 2);
  EXPECT_LT((r.subsets[0].q1 - kA).norm(), 5 * kNoise * std::sqrt(6.0 / 200));
  EXPECT_LT((r.subsets[0].q2 - kB).norm(), 5 * kNoise * std::sqrt(6.0 / 200));
  EXPECT_LT((r.subsets[1].q1 - kB).norm(), 5 * kNoise * std::sqrt(6.0 / 200));
  EXPECT_EQ(r.subsets[1].samples, 200);
  EXPECT_LT(r.subsets[0].t_first, r.subsets[1].t_first);
}

TEST(PoseClusteringTest, AReturnToAnEarlierPoseIsMergedOrKeptSeparate) {
  Builder b;
  b.AddDwell(kA, kB, 100);
  b.AddDwell(kB, kA, 100);
  b.AddDwell(kA, kB, 150);
  ClusterOptions options;
  const ClusterResult merged = ClusterPoses(b.log, b.dwells, options);
  ASSERT_EQ(merged.subsets.size(), 2u);
  EXPECT_EQ(merged.subsets[0].samples, 250);
  EXPECT_EQ(merged.subsets[0].visits, 2);
  options.merge_returns = false;
  const ClusterResult separate = ClusterPoses(b.log, b.dwells, options);
  ASSERT_EQ(separate.subsets.size(), 3u);
  EXPECT_EQ(separate.subsets[2].samples, 150);
}

TEST(PoseClusteringTest, ASlowDriftWithinADwellStartsNewSubsets) {
  Builder b;
  ClusterOptions options;
  // Drift 0.03 rad over the dwell: several radii.
  b.AddDwell(kA, kB, 300, 0.03 / 300);
  const ClusterResult r = ClusterPoses(b.log, b.dwells, options);
  EXPECT_GE(r.found, 3);
  for (const PoseSubset& s : r.subsets) EXPECT_GE(s.samples, options.min_samples);
}

TEST(PoseClusteringTest, DropsSmallSubsets) {
  Builder b;
  b.AddDwell(kA, kB, 100);
  b.AddDwell(kB, kA, 5);
  ClusterOptions options;
  options.min_samples = 10;
  const ClusterResult r = ClusterPoses(b.log, b.dwells, options);
  EXPECT_EQ(r.found, 2);
  EXPECT_EQ(r.dropped_small, 1);
  EXPECT_EQ(r.dropped_small_samples, std::vector<int>{5});
  ASSERT_EQ(r.subsets.size(), 1u);
  EXPECT_EQ(r.subsets[0].samples, 100);
}

TEST(PoseClusteringTest, NoDwellsNoSubsets) {
  const ClusterResult r = ClusterPoses(MergedLog{}, {}, {});
  EXPECT_EQ(r.found, 0);
  EXPECT_TRUE(r.subsets.empty());
  EXPECT_TRUE(r.sample_subset.empty());
}

TEST(PoseClusteringTest, LabelsEverySampleWithItsKeptSubset) {
  Builder b;
  b.AddDwell(kA, kB, 100);  // subset 0
  b.AddDwell(kB, kA, 5);    // dropped (too small)
  b.AddDwell(kA, kB, 50);   // a return: merged into subset 0
  b.AddDwell(kB, kB, 40);   // subset 1
  ClusterOptions options;
  options.min_samples = 10;
  const ClusterResult r = ClusterPoses(b.log, b.dwells, options);
  ASSERT_EQ(r.subsets.size(), 2u);
  ASSERT_EQ(r.sample_subset.size(), b.log.size());
  std::vector<int> count(2, 0);
  for (std::size_t d = 0; d < b.dwells.size(); ++d) {
    const int expected[] = {0, -1, 0, 1};
    for (std::size_t i = b.dwells[d].begin; i < b.dwells[d].end; ++i) {
      EXPECT_EQ(r.sample_subset[i], expected[d]) << "dwell " << d << " sample " << i;
      if (r.sample_subset[i] >= 0) ++count[r.sample_subset[i]];
    }
  }
  EXPECT_EQ(count[0], r.subsets[0].samples);
  EXPECT_EQ(count[1], r.subsets[1].samples);
}

TEST(PoseClusteringTest, SamplesOutsideTheDwellsAreUnlabelled) {
  Builder b;
  b.AddDwell(kA, kB, 100);
  b.AddDwell(kB, kA, 100);
  // Only the second dwell is given to the clustering: the first one's samples stay -1.
  const ClusterResult r = ClusterPoses(b.log, {b.dwells[1]}, {});
  ASSERT_EQ(r.sample_subset.size(), b.log.size());
  for (std::size_t i = 0; i < b.dwells[1].begin; ++i) EXPECT_EQ(r.sample_subset[i], -1);
  for (std::size_t i = b.dwells[1].begin; i < b.dwells[1].end; ++i) EXPECT_EQ(r.sample_subset[i], 0);
}

// Dwells given one at a time, with the result looked at in between: the subsets so far, and at
// the end exactly ClusterPoses's result.
TEST(PoseClusteringTest, DwellsAddedOneAtATimeGiveTheBatchSubsets) {
  Builder b;
  b.AddDwell(kA, kB, 100);
  b.AddDwell(kB, kA, 5);
  b.AddDwell(kA, kB, 50);  // a return
  b.AddDwell(kB, kB, 40);
  b.AddDwell(kB, kA, 8);  // a return to the small one: now large enough
  ClusterOptions options;
  options.min_samples = 10;
  const ClusterResult batch = ClusterPoses(b.log, b.dwells, options);
  PoseClusterer clusterer(options);
  const int kept_after[] = {1, 1, 1, 2, 3};
  for (std::size_t d = 0; d < b.dwells.size(); ++d) {
    clusterer.AddDwell(b.log, b.dwells[d]);
    const ClusterResult so_far = clusterer.Result(0);
    EXPECT_EQ(static_cast<int>(so_far.subsets.size()), kept_after[d]) << "after dwell " << d;
    EXPECT_TRUE(so_far.sample_subset.empty());
  }
  const ClusterResult live = clusterer.Result(b.log.size());
  ASSERT_EQ(live.subsets.size(), batch.subsets.size());
  for (std::size_t k = 0; k < batch.subsets.size(); ++k) {
    EXPECT_TRUE(live.subsets[k].q1 == batch.subsets[k].q1);
    EXPECT_TRUE(live.subsets[k].q2 == batch.subsets[k].q2);
    EXPECT_EQ(live.subsets[k].samples, batch.subsets[k].samples);
    EXPECT_EQ(live.subsets[k].visits, batch.subsets[k].visits);
  }
  EXPECT_EQ(live.sample_subset, batch.sample_subset);
  EXPECT_EQ(live.found, batch.found);
  EXPECT_EQ(live.dropped_small, batch.dropped_small);
}

}  // namespace
}  // namespace kinecal
