// Tests of the per-trial seed derivation.
#include "kinecal/base/seed.h"

#include <gtest/gtest.h>

#include <set>

namespace kinecal::base {
namespace {

TEST(SplitMix64, MatchesTheReferenceOutputs) {
  // The reference generator (state += gamma; return mix(state)) from state 0 gives these first
  // outputs; SplitMix64(x) is that output for state x.
  EXPECT_EQ(SplitMix64(0), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(SplitMix64(0x9e3779b97f4a7c15ULL), 0x6e789e6aa1b965f4ULL);
}

TEST(TrialSeed, IsTheDocumentedComposition) {
  const std::uint64_t s = 2018, p = 3, t = 7;
  EXPECT_EQ(TrialSeed(s, p, t), SplitMix64(SplitMix64(SplitMix64(s) ^ p) ^ t));
}

TEST(TrialSeed, DistinctOverAGridAndScenarioSeeds) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t s : {0ULL, 1ULL, 2018ULL}) {
    for (std::uint64_t p = 0; p < 20; ++p) {
      for (std::uint64_t t = 0; t < 50; ++t) EXPECT_TRUE(seen.insert(TrialSeed(s, p, t)).second);
    }
  }
}

TEST(TrialSeed, SwappingPointAndTrialGivesAnotherSeed) {
  EXPECT_NE(TrialSeed(1, 2, 3), TrialSeed(1, 3, 2));
}

}  // namespace
}  // namespace kinecal::base
