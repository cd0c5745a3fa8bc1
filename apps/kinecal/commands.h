// The `kinecal` executable's subcommands. Each file cmd_<name>.cc adds one subcommand to the
// CLI11 app and returns the function that runs it. The CLI is thin: it parses arguments, calls
// core/sim, prints, and maps errors to exit codes.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "kinecal/solver.h"

namespace kinecal::cli {

/// Exit codes shared by all subcommands.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,     ///< output that cannot be written (the path and the reason on stderr), or
                        ///< an unexpected internal error
  kExitBadInput = 2,    ///< bad input: file:line: message on stderr, no output file written
  kExitDegenerate = 3,  ///< degenerate data (too few poses, rotation about one axis, ...), or
                        ///< the solver did not converge on them (status not-converged)
  kExitDiverged = 4,    ///< the simulation diverged
  kExitRegression = 5,  ///< montecarlo --compare: a figure is worse than the baseline allows
  kExitIncomplete = 6,  ///< merge: trials of the study are missing from the shards; dataset:
                        ///< stopped before every episode was written (rerun to finish)
};

using RunFn = std::function<int()>;

/// Runs `run` and maps what it throws to an exit code, for every subcommand alike: an InputError
/// is kExitBadInput with its message ("file:line: ..."), any other std::exception kExitFailure
/// with "kinecal: error: " and its message. The message (without a newline) goes to `*error`,
/// or with a newline to stderr when `error` is nullptr. Returns run()'s code when it throws
/// nothing.
int RunMappingErrors(const RunFn& run, std::string* error = nullptr);

/// Adds `--method NAME` to a subcommand, listing every method. With no `default_is`, the default
/// is DefaultMethod() (and *method holds its name); otherwise *method stays empty unless given,
/// and the help says the default is `default_is` (e.g. "the scenario's method:").
void AddMethodOption(CLI::App* sub, std::string* method, const std::string& default_is = "");

/// Adds `--seed N` (overrides the scenario's seed) to a subcommand; `*seed` holds it when given.
/// Anything but a decimal integer 0 .. 2^64-1 is a parse error (exit 2), not a wrapped number.
void AddSeedOption(CLI::App* sub, std::optional<std::uint64_t>* seed, const std::string& help);
/// The worker threads a `--jobs` value asks for: 0 (the default) means the number of cores;
/// throws InputError("--jobs", ...) for a negative value.
int JobsFromArg(int jobs);
/// A CLI11 check for a real number in [lo, hi]: unlike CLI::Range, it also refuses nan (which
/// compares false both ways) and anything that is not a whole number token.
CLI::Validator FiniteRange(double lo, double hi);

RunFn AddSolveCommand(CLI::App& app);
RunFn AddFkCommand(CLI::App& app);
RunFn AddCalibrateCommand(CLI::App& app);
RunFn AddAdviseCommand(CLI::App& app);
#ifdef KINECAL_HAVE_SIM
RunFn AddSimulateCommand(CLI::App& app);
RunFn AddRunCommand(CLI::App& app);
RunFn AddInitCommand(CLI::App& app);
RunFn AddMontecarloCommand(CLI::App& app);
RunFn AddMergeCommand(CLI::App& app);
RunFn AddRenderCommand(CLI::App& app);
RunFn AddDatasetCommand(CLI::App& app);
RunFn AddDeviationsCommand(CLI::App& app);
RunFn AddEnoughDataCommand(CLI::App& app);
RunFn AddTimingStudyCommand(CLI::App& app);
#endif

}  // namespace kinecal::cli
