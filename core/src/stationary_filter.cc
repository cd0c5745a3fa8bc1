#include "kinecal/stationary_filter.h"

#include <cmath>
#include <limits>

namespace kinecal {
namespace {

// A least-squares slope needs at least this many samples to be more than a two-point difference.
constexpr std::size_t kMinRegressionSamples = 3;
constexpr int kJoints12 = 2 * kLogJoints;
using Vector12d = Eigen::Matrix<double, kJoints12, 1>;

// Running sums over a sliding window of samples, relative to an anchor sample at most one window
// length behind the window (so that no large numbers cancel): count, sum dt, sum dt^2, sum dq,
// sum dt dq with dt = t_j - t_anchor, dq = q_j - q_anchor (q = [q1; q2]). Samples enter at the
// front and leave at the back; when the anchor falls further behind, the sums are recomputed
// from the window's first sample, which also drops the round-off of the subtractions. That
// happens once per window length, so each sample is added and removed O(1) times on average:
// O(n) for a whole log, whatever the window length (it was O(n x window)).
class WindowSums {
 public:
  explicit WindowSums(const MergedLog& log) : log_(log) {}

  // Makes the window [lo, hi), anchored at lo.
  void Reset(std::size_t lo, std::size_t hi) {
    anchor_ = lo;
    count_ = 0;
    s_t_ = s_tt_ = 0.0;
    s_q_.setZero();
    s_tq_.setZero();
    for (std::size_t j = lo; j < hi; ++j) Add(j, 1.0);
  }
  // Moves the window from [lo, hi) to [new_lo, new_hi) (new_lo >= lo, new_hi >= hi).
  void Slide(std::size_t lo, std::size_t hi, std::size_t new_lo, std::size_t new_hi) {
    if (new_lo >= hi || new_lo - anchor_ > new_hi - new_lo) {
      Reset(new_lo, new_hi);
      return;
    }
    for (std::size_t j = hi; j < new_hi; ++j) Add(j, 1.0);
    for (std::size_t j = lo; j < new_lo; ++j) Add(j, -1.0);
  }

  // Least-squares slope of each joint angle against time, sum(dt dq) / sum(dt^2) with dt, dq
  // centred on the window's means, as its norm; infinity when the times do not spread.
  double Speed() const {
    const double n = static_cast<double>(count_);
    const double s_tt = s_tt_ - s_t_ * s_t_ / n;
    const Vector12d s_tq = s_tq_ - s_t_ * s_q_ / n;
    return s_tt > 0.0 ? s_tq.norm() / s_tt : std::numeric_limits<double>::infinity();
  }

 private:
  void Add(std::size_t j, double sign) {
    const double dt = log_.t[j] - log_.t[anchor_];
    Vector12d dq;
    dq << log_.q1[j] - log_.q1[anchor_], log_.q2[j] - log_.q2[anchor_];
    count_ += sign > 0 ? 1 : -1;
    s_t_ += sign * dt;
    s_tt_ += sign * dt * dt;
    s_q_ += sign * dq;
    s_tq_ += (sign * dt) * dq;
  }

  const MergedLog& log_;
  std::size_t anchor_ = 0;
  long count_ = 0;
  double s_t_ = 0.0, s_tt_ = 0.0;
  Vector12d s_q_ = Vector12d::Zero(), s_tq_ = Vector12d::Zero();
};

}  // namespace

std::vector<double> EstimateJointSpeed(const MergedLog& log, double window_s, double max_gap_s) {
  const std::size_t n = log.size();
  const double half = 0.5 * window_s;
  std::vector<double> speed(n, std::numeric_limits<double>::infinity());
  // The samples of segment [seg_begin, seg_end) have no gap longer than max_gap_s between them.
  std::size_t seg_begin = 0;
  std::size_t lo = 0, hi = 0;  // window [lo, hi) of sample i, within its segment
  WindowSums sums(log);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t old_lo = lo, old_hi = hi;
    if (i > 0 && log.t[i] - log.t[i - 1] > max_gap_s) {
      seg_begin = i;
      lo = hi = i;
    }
    if (hi < i) hi = i;
    while (lo < i && log.t[i] - log.t[lo] > half) ++lo;
    while (hi < n && log.t[hi] - log.t[i] <= half &&
           (hi == i || log.t[hi] - log.t[hi - 1] <= max_gap_s)) {
      ++hi;
    }
    if (lo < seg_begin) lo = seg_begin;
    if (seg_begin == i || old_hi <= lo) {
      sums.Reset(lo, hi);
    } else {
      sums.Slide(old_lo, old_hi, lo, hi);
    }
    if (hi - lo < kMinRegressionSamples) continue;
    speed[i] = sums.Speed();
  }
  return speed;
}

StationaryResult FindDwells(const MergedLog& log, const StationaryOptions& options) {
  StationaryResult result;
  const std::size_t n = log.size();
  std::vector<bool> still(n, true);
  if (options.enabled) {
    const std::vector<double> speed =
        EstimateJointSpeed(log, options.velocity_window_s, options.max_gap_s);
    for (std::size_t i = 0; i < n; ++i) still[i] = speed[i] < options.max_speed_rad_s;
  }
  std::size_t i = 0;
  while (i < n) {
    if (!still[i]) {
      ++i;
      continue;
    }
    std::size_t end = i + 1;
    while (end < n && still[end] && log.t[end] - log.t[end - 1] <= options.max_gap_s) ++end;
    result.stationary_samples += static_cast<int>(end - i);
    const double duration = log.t[end - 1] - log.t[i];
    if (!options.enabled || duration >= options.min_dwell_s) {
      result.dwells.push_back({i, end});
      result.dwell_samples += static_cast<int>(end - i);
    } else {
      ++result.short_dwells;
    }
    i = end;
  }
  return result;
}

}  // namespace kinecal
