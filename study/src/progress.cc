#include "kinecal/study/progress.h"

#include <algorithm>
#include <cmath>

namespace kinecal::study {
namespace {

constexpr int kBarWidth = 30;
constexpr double kPlainLineFraction = 0.05;

}  // namespace

double Rate(const ProgressState& s) {
  return s.done > 0 && s.elapsed_s > 0 ? static_cast<double>(s.done) / s.elapsed_s : 0.0;
}

double EtaSeconds(const ProgressState& s) {
  const double rate = Rate(s);
  if (rate <= 0) return -1.0;
  const std::size_t finished = s.skipped + s.done;
  const std::size_t remaining = s.total > finished ? s.total - finished : 0;
  return static_cast<double>(remaining) / rate;
}

std::string FormatDuration(double seconds) {
  if (seconds < 0 || !std::isfinite(seconds)) return "?";
  const long t = std::lround(seconds);
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  }
  return buf;
}

std::string ProgressBar(const ProgressState& s, int bar_width) {
  const std::size_t finished = s.skipped + s.done;
  const double frac = s.total > 0 ? static_cast<double>(finished) / static_cast<double>(s.total) : 1.0;
  const int filled = static_cast<int>(std::floor(frac * bar_width));
  std::string out = "[";
  for (int i = 0; i < bar_width; ++i) out += i < filled ? '#' : '.';
  char buf[160];
  std::snprintf(buf, sizeof buf, "] %zu/%zu  %zu failed  %.2f trials/s  ETA %s", finished, s.total,
                s.failed, Rate(s), FormatDuration(EtaSeconds(s)).c_str());
  return out + buf;
}

std::string ProgressLine(const ProgressState& s) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "montecarlo: %zu/%zu trials (%zu failed), %.2f trials/s, ETA %s",
                s.skipped + s.done, s.total, s.failed, Rate(s),
                FormatDuration(EtaSeconds(s)).c_str());
  return buf;
}

ProgressPrinter::ProgressPrinter(std::FILE* out, bool tty, std::size_t total, std::size_t skipped)
    : out_(out), tty_(tty), start_(std::chrono::steady_clock::now()) {
  state_.total = total;
  state_.skipped = skipped;
  if (!out_) return;
  if (skipped > 0) {
    std::fprintf(out_, "montecarlo: %zu of %zu trials already in trials.csv, resuming\n", skipped,
                 total);
  }
  Print(true);
}

void ProgressPrinter::TrialDone(bool failed) {
  ++state_.done;
  if (failed) ++state_.failed;
  Print(false);
}

void ProgressPrinter::Print(bool force) {
  state_.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (!out_) return;
  const double since = state_.elapsed_s - last_print_s_;
  if (tty_) {
    if (!force && since < kBarInterval && state_.skipped + state_.done < state_.total) return;
    // "\033[K" clears what a longer previous bar left at the end of the line.
    std::fprintf(out_, "\r%s\033[K", ProgressBar(state_, kBarWidth).c_str());
  } else {
    const std::size_t step = std::max<std::size_t>(
        1, static_cast<std::size_t>(kPlainLineFraction * static_cast<double>(state_.total)));
    const bool step_reached = state_.done >= last_printed_done_ + step;
    if (!force && !step_reached && since < kPlainLineInterval) return;
    std::fprintf(out_, "%s\n", ProgressLine(state_).c_str());
    last_printed_done_ = state_.done;
  }
  std::fflush(out_);
  last_print_s_ = state_.elapsed_s;
}

void ProgressPrinter::Finish() {
  if (!out_) return;
  if (tty_) {
    Print(true);
    std::fprintf(out_, "\n");
  } else if (state_.done != last_printed_done_) {
    Print(true);
  }
  std::fflush(out_);
}

}  // namespace kinecal::study
