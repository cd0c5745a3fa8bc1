#include "kinecal/study/shard.h"

#include <filesystem>
#include <stdexcept>

#include "kinecal/input_error.h"

namespace kinecal::study {

std::vector<std::pair<int, int>> ShardKeys(int points, int trials, int index, int count) {
  std::vector<std::pair<int, int>> keys;
  for (int p = 0; p < points; ++p) {
    for (int t = 0; t < trials; ++t) {
      const long long g = static_cast<long long>(p) * trials + t;
      if (g % count == index) keys.push_back({p, t});
    }
  }
  return keys;
}

Shard ParseShardArg(const std::string& arg) {
  const std::size_t slash = arg.find('/');
  Shard shard;
  try {
    std::size_t used = 0;
    if (slash == std::string::npos) throw std::invalid_argument(arg);
    shard.index = std::stoi(arg.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument(arg);
    shard.count = std::stoi(arg.substr(slash + 1), &used);
    if (used != arg.size() - slash - 1) throw std::invalid_argument(arg);
  } catch (const std::logic_error&) {
    throw InputError("--shard", 0, "", "expected I/N (e.g. 0/4), got '" + arg + "'");
  }
  return shard;
}

std::string RankShardDir(const std::string& out_dir, int rank, int ranks) {
  return (std::filesystem::path(out_dir) / "ranks" /
          ("rank-" + std::to_string(rank) + "-of-" + std::to_string(ranks)))
      .string();
}

void ShardForRank(int rank, int ranks, StudySpec* spec, StudyOptions* options) {
  spec->shard_index = rank;
  spec->shard_count = ranks;
  options->out_dir = RankShardDir(options->out_dir, rank, ranks);
  if (rank != 0) options->progress = nullptr;
}

FinishedStudy MergeRankShards(const std::string& out_dir, int ranks, const ReportOptions& report) {
  std::vector<std::string> dirs;
  for (int r = 0; r < ranks; ++r) dirs.push_back(RankShardDir(out_dir, r, ranks));
  return MergeStudies(dirs, out_dir, report);
}

}  // namespace kinecal::study
