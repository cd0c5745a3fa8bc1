// Shards of a study: the key slicing, --shard I/N, and the MPI layout (rank r's shard directory,
// rank 0's merge), with ranks played by successive RunStudy calls in one process.
#include "kinecal/study/shard.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <set>

#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"
#include "study_testing.h"

namespace kinecal::study {
namespace {

TEST(Shard, ShardKeysPartitionTheTrialsInOrder) {
  std::set<std::pair<int, int>> all;
  for (int i = 0; i < 3; ++i) {
    const std::vector<std::pair<int, int>> keys = ShardKeys(4, 5, i, 3);
    EXPECT_TRUE(std::is_sorted(keys.begin(), keys.end()));
    for (const auto& k : keys) {
      EXPECT_EQ((k.first * 5 + k.second) % 3, i);
      EXPECT_TRUE(all.insert(k).second);
    }
  }
  EXPECT_EQ(all.size(), 20u);
}

TEST(Shard, ParseShardArgReadsIOverN) {
  const Shard s = ParseShardArg("2/7");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 7);
}

TEST(Shard, ParseShardArgRefusesAnythingElseQuotingIt) {
  for (const std::string arg : {"", "3", "a/4", "1/4x", "1x/4", "1/", "/4", "1/2/3",
                                "99999999999/2"}) {
    try {
      ParseShardArg(arg);
      ADD_FAILURE() << "expected InputError for '" << arg << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "--shard");
      EXPECT_NE(std::string(e.what()).find("expected I/N (e.g. 0/4), got '" + arg + "'"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(Shard, RankShardDirIsUnderRanks) {
  EXPECT_EQ(RankShardDir("out/study", 1, 3), "out/study/ranks/rank-1-of-3");
}

TEST(Shard, ShardForRankGivesEachRankItsShardAndOnlyRankZeroProgress) {
  for (int rank = 0; rank < 3; ++rank) {
    StudySpec spec;
    StudyOptions options;
    options.out_dir = "DIR";
    options.progress = stderr;
    ShardForRank(rank, 3, &spec, &options);
    EXPECT_EQ(spec.shard_index, rank);
    EXPECT_EQ(spec.shard_count, 3);
    EXPECT_EQ(options.out_dir, RankShardDir("DIR", rank, 3));
    EXPECT_EQ(options.progress, rank == 0 ? stderr : nullptr);
  }
}

// Two "ranks" run their shards one after the other; rank 0's merge gives the unsharded study.
TEST(Shard, RankShardsMergeIntoTheUnshardedStudy) {
  const std::string dir = testing::FreshDir("rank_shards");
  StudySpec whole_spec;
  whole_spec.scenario_path = testing::ShortPaperScenario(dir);
  whole_spec.trials = 3;
  StudyOptions whole_options;
  whole_options.report.plots = false;
  whole_options.out_dir = dir + "/whole";
  RunStudy(whole_spec, whole_options);
  constexpr int kRanks = 2;
  for (int rank = 0; rank < kRanks; ++rank) {
    StudySpec spec = whole_spec;
    StudyOptions options = whole_options;
    options.out_dir = dir + "/mpi";
    ShardForRank(rank, kRanks, &spec, &options);
    EXPECT_EQ(RunStudy(spec, options).total, rank == 0 ? 2u : 1u);
  }
  const FinishedStudy merged = MergeRankShards(dir + "/mpi", kRanks, whole_options.report);
  EXPECT_TRUE(merged.complete);
  EXPECT_EQ(merged.rows.size(), 3u);
  EXPECT_EQ(ReadFile(dir + "/mpi/summary.json"), ReadFile(dir + "/whole/summary.json"));
}

}  // namespace
}  // namespace kinecal::study
