// kinecal montecarlo SCENARIO.yaml --trials N [--sweep KEY=V1,V2,...]... [--set KEY=VALUE]...
//   [--jobs J] [--budget] [--shard I/N] [--compare BASELINE] [--write-baseline FILE] --out DIR
// kinecal merge DIR... --out DIR
// Thin: parses arguments, runs kinecal::study, prints the per-point summary, maps errors to exit
// codes. File layout and seed rule: docs/montecarlo.md.
#include <unistd.h>

#include <cstdio>
#include <memory>

#include "commands.h"
#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"
#include "kinecal/study/compare.h"
#include "kinecal/study/shard.h"
#include "kinecal/study/study.h"
#include "kinecal/dataset/whole_scenario.h"

#ifdef KINECAL_HAVE_MPI
#include <mpi.h>
#endif

namespace kinecal::cli {
namespace {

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

void PrintSummary(const study::FinishedStudy& fin) {
  for (const study::PointSummary& p : fin.points) {
    const study::Quantiles& mm = p.errors.at("err_M_mm");
    const study::Quantiles& deg = p.errors.at("err_M_deg");
    std::printf("point %d%s%s: %d/%d ok, T_M1_M2 error median %.4g mm / %.4g deg, p90 %.4g mm / "
                "%.4g deg\n",
                p.point, p.sweep.empty() ? "" : " ", base::DescribeOverrides(p.sweep).c_str(),
                p.ok, p.trials, mm.median, deg.median, mm.p90, deg.p90);
    if (p.warned > 0) {
      std::fflush(stdout);  // the warning after its point's line
      std::fprintf(stderr, "kinecal montecarlo: warning: point %d: %d of %d trials dropped data: %s\n",
                   p.point, p.warned, p.trials, p.first_warning.c_str());
    }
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

void AddMontecarloOptions(CLI::App* sub, MontecarloArgs* args) {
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
}

study::StudySpec SpecFrom(const MontecarloArgs& args) {
  study::StudySpec spec;
  spec.scenario_path = args.scenario;
  spec.trials = args.trials;
  spec.budget = args.budget;
  for (const std::string& s : args.sweeps) spec.sweeps.push_back(base::ParseSweepArg(s));
  for (const std::string& s : args.sets) spec.sets.push_back(base::ParseSetArg(s));
  if (!args.shard.empty()) {
    const study::Shard shard = study::ParseShardArg(args.shard);
    spec.shard_index = shard.index;
    spec.shard_count = shard.count;
  }
  return spec;
}

study::StudyOptions OptionsFrom(const MontecarloArgs& args) {
  study::StudyOptions options;
  options.jobs = JobsFromArg(args.jobs);
  options.out_dir = args.out;
  options.progress = args.quiet ? nullptr : stderr;
  options.progress_tty = ::isatty(STDERR_FILENO) != 0;
  options.report = ReportOptionsFrom(args.no_plots, args.gnuplot);
  return options;
}

// The --compare baseline, read and checked before any trial: a missing file should fail before
// hours of trials. Empty without --compare.
study::Baseline BaselineFor(const MontecarloArgs& args, const study::StudySpec& spec) {
  study::Baseline baseline;
  if (!args.compare.empty()) {
    baseline = study::ReadBaseline(args.compare);
    study::CheckBaselineMatches(baseline, study::PlanStudy(spec).scenario_name, spec.trials,
                                spec.sets, args.compare);
  }
  return baseline;
}

// Runs the study (or one rank's shard of it) and prints its one-line account, prefixed by
// `rank_prefix`.
study::FinishedStudy RunAndPrint(const study::StudySpec& spec, const study::StudyOptions& options,
                                 const std::string& rank_prefix) {
  const study::StudyOutcome out = study::RunStudy(spec, options);
  std::printf("%s%zu trials run (%zu failed), %zu already done; %.2f trials/s with %d jobs; "
              "results in %s\n",
              rank_prefix.c_str(), out.run, out.failed, out.skipped, out.timing.trials_per_s,
              options.jobs, options.out_dir.c_str());
  return out.finished;
}

#ifdef KINECAL_HAVE_MPI
// Under mpirun each rank runs shard rank/size into its own directory (study::ShardForRank);
// when every rank succeeded rank 0 merges them into --out and concludes. Every rank returns the
// same exit code: the worst rank's, or rank 0's merge's.
int RunOnRanks(const MontecarloArgs& args, study::StudySpec spec, study::StudyOptions options,
               const study::Baseline& baseline, const MpiSession& mpi) {
  const int rank = mpi.rank(), size = mpi.size();
  if (!args.shard.empty()) {
    throw InputError("--shard", 0, "", "cannot be combined with several MPI ranks");
  }
  study::ShardForRank(rank, size, &spec, &options);
  std::string error;
  const int code = RunMappingErrors(
      [&] {
        (void)RunAndPrint(spec, options, "rank " + std::to_string(rank) + ": ");
        return int{kExitOk};
      },
      &error);
  const int worst = AllMax(code);
  const int root_code = FromRoot(code);
  // One message per distinct failure: rank 0's, or a failing rank's when rank 0 was fine.
  if (code != kExitOk && (rank == 0 || root_code == kExitOk)) {
    std::fprintf(stderr, "rank %d: %s\n", rank, error.c_str());
  }
  if (worst != kExitOk) return worst;
  int merge_code = kExitOk;
  if (rank == 0) {
    merge_code = RunMappingErrors([&] {
      const study::FinishedStudy finished = study::MergeRankShards(args.out, size, options.report);
      std::printf("merged %d ranks into %s\n", size, args.out.c_str());
      return Conclude(args, spec, finished, baseline);
    });
  }
  return FromRoot(merge_code);
}
#endif

}  // namespace

RunFn AddMontecarloCommand(CLI::App& app) {
  auto args = std::make_shared<MontecarloArgs>();
  CLI::App* sub = app.add_subcommand(
      "montecarlo", "Monte Carlo study: many simulated experiments, optionally over a grid of scenario keys");
  AddMontecarloOptions(sub, args.get());
  return [args]() {
    (void)dataset::LoadWholeScenario(args->scenario);  // every section, before any trial
    const study::StudySpec spec = SpecFrom(*args);
    const study::StudyOptions options = OptionsFrom(*args);
    const study::Baseline baseline = BaselineFor(*args, spec);
#ifdef KINECAL_HAVE_MPI
    MpiSession mpi;
    if (mpi.size() > 1) return RunOnRanks(*args, spec, options, baseline, mpi);
#endif
    const study::FinishedStudy finished = RunAndPrint(spec, options, "");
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
