// Shards of a study: the slice of (point, trial) keys a shard runs, `--shard I/N` as written on
// the command line, and the layout of an MPI study (rank r of N runs shard r/N into its own
// directory under DIR, and rank 0 merges the shards into DIR). The MPI calls themselves stay in
// the CLI; this library only knows ranks as numbers.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "kinecal/study/study.h"

namespace kinecal::study {

/// The (point, trial) keys of shard `index` of `count`, in (point, trial) order: global index
/// g = point * trials + trial, kept when g % count == index.
std::vector<std::pair<int, int>> ShardKeys(int points, int trials, int index, int count);

/// Shard `index` of `count` (0-based), as a study spec holds it.
struct Shard {
  int index = 0;
  int count = 1;
};

/// Parses `--shard I/N` (two decimal integers around one '/'). The range 0 <= I < N is checked
/// by PlanStudy. Throws InputError("--shard", ...) quoting `arg` for anything else.
Shard ParseShardArg(const std::string& arg);

/// The directory of rank `rank`'s shard under an MPI study's `out_dir`:
/// out_dir/ranks/rank-R-of-N.
std::string RankShardDir(const std::string& out_dir, int rank, int ranks);

/// Makes `spec` and `options` those of rank `rank` of `ranks`: shard rank/ranks, written into
/// RankShardDir(options->out_dir, rank, ranks), with progress from rank 0 only.
void ShardForRank(int rank, int ranks, StudySpec* spec, StudyOptions* options);

/// Rank 0's last step: merges the shards of all `ranks` ranks under `out_dir` into `out_dir`
/// (MergeStudies over RankShardDir(out_dir, r, ranks) for r = 0 .. ranks-1).
FinishedStudy MergeRankShards(const std::string& out_dir, int ranks, const ReportOptions& report);

}  // namespace kinecal::study
