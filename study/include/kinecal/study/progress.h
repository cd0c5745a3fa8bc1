// Progress of a study on stderr: a bar with rate and ETA redrawn in place when the stream is a
// terminal, plain progress lines (at most one per kPlainLineInterval or per 5 % of the trials)
// otherwise, so logs of batch jobs stay readable.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace kinecal::study {

/// Where a study stands.
struct ProgressState {
  std::size_t total = 0;    ///< trials in this study (or shard)
  std::size_t skipped = 0;  ///< found finished in trials.csv on start
  std::size_t done = 0;     ///< finished in this run
  std::size_t failed = 0;   ///< of which not ok
  double elapsed_s = 0.0;   ///< since this run started
};

/// Trials per second of this run (0 before the first trial).
double Rate(const ProgressState& s);
/// Seconds until the remaining trials are done at the current rate (-1: unknown).
double EtaSeconds(const ProgressState& s);
/// "1:02:03", "4:05" or "?" for negative.
std::string FormatDuration(double seconds);
/// "[#########.......]  37/120  2 failed  1.42 trials/s  ETA 0:58" (width of the bar in chars).
std::string ProgressBar(const ProgressState& s, int bar_width);
/// "montecarlo: 37/120 trials (2 failed), 1.42 trials/s, ETA 0:58".
std::string ProgressLine(const ProgressState& s);

/// Prints progress to a stream. Not thread-safe: the study calls it under its lock.
class ProgressPrinter {
 public:
  /// Minimum time between two redraws of the bar, and between two plain lines.
  static constexpr double kBarInterval = 0.1;
  static constexpr double kPlainLineInterval = 10.0;

  ProgressPrinter(std::FILE* out, bool tty, std::size_t total, std::size_t skipped);
  /// One more trial finished (failed: not ok).
  void TrialDone(bool failed);
  /// Final line (and newline after the bar).
  void Finish();
  const ProgressState& state() const { return state_; }

 private:
  void Print(bool force);
  std::FILE* out_;
  bool tty_;
  ProgressState state_;
  std::chrono::steady_clock::time_point start_;
  double last_print_s_ = -1e9;
  std::size_t last_printed_done_ = 0;
};

}  // namespace kinecal::study
