#include "kinecal/stationary_filter.h"

#include <cmath>
#include <limits>

namespace kinecal {
namespace {

// A least-squares slope needs at least this many samples to be more than a two-point difference.
constexpr std::size_t kMinRegressionSamples = 3;
constexpr int kJoints12 = 2 * kLogJoints;

}  // namespace

std::vector<double> EstimateJointSpeed(const MergedLog& log, double window_s, double max_gap_s) {
  const std::size_t n = log.size();
  const double half = 0.5 * window_s;
  std::vector<double> speed(n, std::numeric_limits<double>::infinity());
  // The samples of segment [seg_begin, seg_end) have no gap longer than max_gap_s between them.
  std::size_t seg_begin = 0;
  std::size_t lo = 0, hi = 0;  // window [lo, hi) of sample i, within its segment
  for (std::size_t i = 0; i < n; ++i) {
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
    const std::size_t count = hi - lo;
    if (count < kMinRegressionSamples) continue;
    // Slope of each joint angle against time: sum(dt dq) / sum(dt^2) with dt, dq centred on the
    // window's means; computed relative to sample i so that no large numbers cancel.
    double mean_dt = 0.0;
    Eigen::Matrix<double, kJoints12, 1> mean_dq = Eigen::Matrix<double, kJoints12, 1>::Zero();
    for (std::size_t j = lo; j < hi; ++j) {
      mean_dt += log.t[j] - log.t[i];
      mean_dq.head<kLogJoints>() += log.q1[j] - log.q1[i];
      mean_dq.tail<kLogJoints>() += log.q2[j] - log.q2[i];
    }
    mean_dt /= static_cast<double>(count);
    mean_dq /= static_cast<double>(count);
    double s_tt = 0.0;
    Eigen::Matrix<double, kJoints12, 1> s_tq = Eigen::Matrix<double, kJoints12, 1>::Zero();
    for (std::size_t j = lo; j < hi; ++j) {
      const double dt = log.t[j] - log.t[i] - mean_dt;
      s_tt += dt * dt;
      s_tq.head<kLogJoints>() += dt * (log.q1[j] - log.q1[i] - mean_dq.head<kLogJoints>());
      s_tq.tail<kLogJoints>() += dt * (log.q2[j] - log.q2[i] - mean_dq.tail<kLogJoints>());
    }
    if (s_tt > 0.0) speed[i] = s_tq.norm() / s_tt;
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
