// kinecal montecarlo SCENARIO.yaml --trials N [--sweep KEY=V1,V2,...]... [--set KEY=VALUE]...
//   [--jobs J] [--budget] [--shard I/N] [--compare BASELINE] [--write-baseline FILE] --out DIR
// kinecal merge DIR... --out DIR
// Thin: parses arguments, runs kinecal::study, prints the per-point summary, maps errors to exit
// codes. File layout and seed rule: docs/montecarlo.md.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.h"
#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"
#include "kinecal/study/compare.h"
#include "kinecal/study/study.h"
#include "scenario_check.h"

#ifdef KINECAL_HAVE_MPI
#include <mpi.h>
#endif

namespace kinecal::cli {
namespace {

namespace fs = std::filesystem;

#ifdef KINECAL_HAVE_MPI
// MPI_Init / MPI_Finalize around one montecarlo command (a process started without mpirun is a
// world of one rank).
class MpiSession {
 public:
  MpiSession() {
    MPI_Init(nullptr, nullptr);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiSession() { MPI_Finalize(); }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0, size_ = 1;
};

int AllMax(int x) {
  int y = x;
  MPI_Allreduce(&x, &y, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return y;
}

int FromRoot(int x) {
  MPI_Bcast(&x, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return x;
}
#endif

// Rank r's shard directory under an MPI study's DIR.
std::string RankDir(const std::string& out, int rank, int size) {
  return (fs::path(out) / "ranks" / ("rank-" + std::to_string(rank) + "-of-" + std::to_string(size))).string();
}

void ParseShard(const std::string& arg, int* index, int* count) {
  const std::size_t slash = arg.find('/');
  try {
    std::size_t used = 0;
    if (slash == std::string::npos) throw std::invalid_argument(arg);
    *index = std::stoi(arg.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument(arg);
    *count = std::stoi(arg.substr(slash + 1), &used);
    if (used != arg.size() - slash - 1) throw std::invalid_argument(arg);
  } catch (const std::logic_error&) {
    throw InputError("--shard", 0, "", "expected I/N (e.g. 0/4), got '" + arg + "'");
  }
}

void PrintSummary(const study::FinishedStudy& fin) {
  for (const study::PointSummary& p : fin.points) {
    const study::Quantiles& mm = p.errors.at("err_M_mm");
    const study::Quantiles& deg = p.errors.at("err_M_deg");
    std::printf("point %d%s%s: %d/%d ok, T_M1_M2 error median %.4g mm / %.4g deg, p90 %.4g mm / "
                "%.4g deg\n",
                p.point, p.sweep.empty() ? "" : " ", base::DescribeOverrides(p.sweep).c_str(),
                p.ok, p.trials, mm.median, deg.median, mm.p90, deg.p90);
  }
  if (!fin.complete) {
    std::printf("incomplete: %zu of %zu trials in the table\n", fin.rows.size(), fin.expected);
  }
}

study::ReportOptions ReportOptionsFrom(bool no_plots, const std::string& gnuplot) {
  study::ReportOptions r;
  r.plots = !no_plots;
  r.gnuplot = gnuplot;
  return r;
}

struct MontecarloArgs {
  std::string scenario, out, shard, compare, write_baseline, gnuplot = "gnuplot";
  std::vector<std::string> sweeps, sets;
  int trials = 0, jobs = 0;
  bool budget = false, no_plots = false, quiet = false;
};

// The end of a study: the per-point summary, --write-baseline, --compare; the exit code.
int Conclude(const MontecarloArgs& args, const study::StudySpec& spec,
             const study::FinishedStudy& finished, const study::Baseline& baseline) {
  PrintSummary(finished);
  const std::string name = finished.summary.at("scenario").get<std::string>();
  if (!args.write_baseline.empty()) {
    WriteFileAtomic(args.write_baseline,
                    study::BaselineJson(name, spec.trials, spec.sets, study::Tolerance{},
                                        finished.points)
                            .dump(2) +
                        "\n");
    std::printf("baseline written to %s\n", args.write_baseline.c_str());
  }
  if (!args.compare.empty()) {
    const study::Comparison c = study::CompareWithBaseline(baseline, name, spec.trials, spec.sets,
                                                           finished.points, args.compare);
    std::printf("Comparison with %s:\n%s", args.compare.c_str(), c.report.c_str());
    if (!c.ok()) return kExitRegression;
  }
  return kExitOk;
}

}  // namespace

RunFn AddMontecarloCommand(CLI::App& app) {
  auto args = std::make_shared<MontecarloArgs>();
  CLI::App* sub = app.add_subcommand(
      "montecarlo", "Monte Carlo study: many simulated experiments, optionally over a grid of scenario keys");
  sub->add_option("scenario", args->scenario, "scenario YAML file")->required();
  sub->add_option("--trials", args->trials, "trials per sweep point")->required();
  sub->add_option("--sweep", args->sweeps,
                  "KEY=V1,V2,...: a dotted scenario key and its values (repeat for a grid)")
      ->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sub->add_option("--set", args->sets, "KEY=VALUE: set a scenario key for every trial (repeatable)")
      ->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sub->add_option("--jobs", args->jobs, "worker threads (default: the number of cores)");
  sub->add_option("--out", args->out, "study directory (created; rerun to resume)")->required();
  sub->add_flag("--budget", args->budget,
                "error budget: each error source alone, none and all (no --sweep)");
  sub->add_option("--shard", args->shard, "I/N: run slice I (0-based) of N; join with kinecal merge");
  sub->add_option("--compare", args->compare,
                  "baseline JSON: print differences, exit 5 if a figure is worse than its tolerance");
  sub->add_option("--write-baseline", args->write_baseline, "write this study's baseline JSON");
  sub->add_flag("--no-plots", args->no_plots, "do not run gnuplot");
  sub->add_option("--gnuplot", args->gnuplot, "gnuplot executable")->capture_default_str();
  sub->add_flag("--quiet", args->quiet, "no progress on stderr");
  return [args]() {
    (void)LoadWholeScenario(args->scenario);  // every section, before any trial
    study::StudySpec spec;
    spec.scenario_path = args->scenario;
    spec.trials = args->trials;
    spec.budget = args->budget;
    for (const std::string& s : args->sweeps) spec.sweeps.push_back(base::ParseSweepArg(s));
    for (const std::string& s : args->sets) spec.sets.push_back(base::ParseSetArg(s));
    if (!args->shard.empty()) ParseShard(args->shard, &spec.shard_index, &spec.shard_count);
    study::StudyOptions options;
    options.jobs = JobsFromArg(args->jobs);
    options.out_dir = args->out;
    options.progress = args->quiet ? nullptr : stderr;
    options.progress_tty = ::isatty(STDERR_FILENO) != 0;
    options.report = ReportOptionsFrom(args->no_plots, args->gnuplot);
    // Read the baseline first: a missing file should fail before hours of trials.
    study::Baseline baseline;
    if (!args->compare.empty()) {
      baseline = study::ReadBaseline(args->compare);
      study::CheckBaselineMatches(baseline, study::PlanStudy(spec).scenario_name, spec.trials,
                                  spec.sets, args->compare);
    }
    int rank = 0, size = 1;
#ifdef KINECAL_HAVE_MPI
    MpiSession mpi;
    rank = mpi.rank();
    size = mpi.size();
#endif
    if (size > 1) {
      // Under mpirun each rank runs shard rank/size into its own directory; rank 0 merges.
      if (!args->shard.empty()) {
        throw InputError("--shard", 0, "", "cannot be combined with several MPI ranks");
      }
      spec.shard_index = rank;
      spec.shard_count = size;
      options.out_dir = RankDir(args->out, rank, size);
      if (rank != 0) options.progress = nullptr;
    }
    study::FinishedStudy finished;
    int code = kExitOk;
    std::string error;
    try {
      const study::StudyOutcome out = study::RunStudy(spec, options);
      finished = out.finished;
      std::printf("%s%zu trials run (%zu failed), %zu already done; %.2f trials/s with %d jobs; "
                  "results in %s\n",
                  size > 1 ? ("rank " + std::to_string(rank) + ": ").c_str() : "", out.run,
                  out.failed, out.skipped, out.timing.trials_per_s, options.jobs,
                  options.out_dir.c_str());
    } catch (const InputError& e) {
      if (size == 1) throw;
      code = kExitBadInput;
      error = e.what();
    } catch (const std::exception& e) {
      if (size == 1) throw;
      code = kExitFailure;
      error = std::string("kinecal: error: ") + e.what();
    }
#ifdef KINECAL_HAVE_MPI
    if (size > 1) {
      const int worst = AllMax(code);
      const int root_code = FromRoot(code);
      // One message per distinct failure: rank 0's, or a failing rank's when rank 0 was fine.
      if (code != kExitOk && (rank == 0 || root_code == kExitOk)) {
        std::fprintf(stderr, "rank %d: %s\n", rank, error.c_str());
      }
      if (worst != kExitOk) return worst;
      if (rank == 0) {
        std::vector<std::string> dirs;
        for (int r = 0; r < size; ++r) dirs.push_back(RankDir(args->out, r, size));
        try {
          finished = study::MergeStudies(dirs, args->out, options.report);
          std::printf("merged %d ranks into %s\n", size, args->out.c_str());
          code = Conclude(*args, spec, finished, baseline);
        } catch (const InputError& e) {
          std::fprintf(stderr, "%s\n", e.what());
          code = kExitBadInput;
        } catch (const std::exception& e) {
          std::fprintf(stderr, "kinecal: error: %s\n", e.what());
          code = kExitFailure;
        }
      }
      return FromRoot(code);
    }
#endif
    (void)code;  // read by the MPI path only
    return Conclude(*args, spec, finished, baseline);
  };
}

RunFn AddMergeCommand(CLI::App& app) {
  struct Args {
    std::vector<std::string> dirs;
    std::string out, gnuplot = "gnuplot";
    bool no_plots = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("merge", "Join the shards of a Monte Carlo study into one study");
  sub->add_option("dirs", args->dirs, "shard output directories")->required();
  sub->add_option("--out", args->out, "merged study directory")->required();
  sub->add_flag("--no-plots", args->no_plots, "do not run gnuplot");
  sub->add_option("--gnuplot", args->gnuplot, "gnuplot executable")->capture_default_str();
  return [args]() {
    const study::FinishedStudy fin =
        study::MergeStudies(args->dirs, args->out, ReportOptionsFrom(args->no_plots, args->gnuplot));
    PrintSummary(fin);
    std::printf("merged %zu shard directories: %zu rows; results in %s\n", args->dirs.size(),
                fin.rows.size(), args->out.c_str());
    return fin.complete ? int{kExitOk} : int{kExitIncomplete};
  };
}

}  // namespace kinecal::cli
