#include "kinecal/stationary_filter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace kinecal {
namespace {

constexpr double kRate = 125.0;
constexpr std::uint64_t kSeed = 20180705;

// A merged log of `duration` s at kRate where joint 0 of robot 1 follows q(t).
template <typename F>
MergedLog Log(double duration, F&& q_of_t, double noise = 0.0, std::uint64_t seed = kSeed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  MergedLog log;
  for (int i = 0; i / kRate <= duration; ++i) {
    const double t = i / kRate;
    Vector6d q1 = Vector6d::Constant(0.5), q2 = Vector6d::Constant(-0.5);
    q1[0] = q_of_t(t);
    if (noise > 0) {
      for (int j = 0; j < kLogJoints; ++j) {
        q1[j] += noise * n(rng);
        q2[j] += noise * n(rng);
      }
    }
    log.t.push_back(t);
    log.q1.push_back(q1);
    log.q2.push_back(q2);
  }
  return log;
}

TEST(StationaryFilterTest, SpeedOfALinearRampIsItsSlopeAndOfAConstantZero) {
  const MergedLog ramp = Log(2.0, [](double t) { return 0.3 * t; });
  const std::vector<double> speed = EstimateJointSpeed(ramp, 0.2, 0.05);
  for (double s : speed) EXPECT_NEAR(s, 0.3, 1e-9);
  const MergedLog still = Log(2.0, [](double) { return 1.0; });
  for (double s : EstimateJointSpeed(still, 0.2, 0.05)) EXPECT_NEAR(s, 0.0, 1e-12);
}

TEST(StationaryFilterTest, RegressionIsFarMoreRobustToEncoderNoiseThanATwoSampleDifference) {
  constexpr double kNoise = 1e-4;
  const MergedLog log = Log(5.0, [](double) { return 1.0; }, kNoise);
  const std::vector<double> speed = EstimateJointSpeed(log, 0.2, 0.05);
  double worst = 0.0, worst_difference = 0.0;
  for (std::size_t i = 1; i < log.size(); ++i) {
    worst = std::max(worst, speed[i]);
    Eigen::Matrix<double, 12, 1> d;
    d << log.q1[i] - log.q1[i - 1], log.q2[i] - log.q2[i - 1];
    worst_difference = std::max(worst_difference, d.norm() / (log.t[i] - log.t[i - 1]));
  }
  EXPECT_LT(worst, 0.005);               // well below the default epsilon of 0.01 rad/s
  EXPECT_GT(worst_difference, 0.05);     // a two-sample difference would see motion everywhere
  EXPECT_GT(worst_difference, 20 * worst);
}

TEST(StationaryFilterTest, WindowsDoNotCrossGapsAndTooFewSamplesAreNeverStationary) {
  MergedLog log = Log(1.0, [](double) { return 0.0; });
  // Keep one isolated sample after a 1 s gap.
  log.t.push_back(2.0);
  log.q1.push_back(log.q1.back());
  log.q2.push_back(log.q2.back());
  const std::vector<double> speed = EstimateJointSpeed(log, 0.2, 0.05);
  EXPECT_TRUE(std::isinf(speed.back()));
  EXPECT_NEAR(speed[speed.size() - 2], 0.0, 1e-12);
}

// The definition, sample by sample: the least-squares slope over the samples within window_s / 2
// of sample i and in its gap-free run, each window summed afresh (O(n x window)).
std::vector<double> DirectSpeed(const MergedLog& log, double window_s, double max_gap_s) {
  const double half = 0.5 * window_s;
  std::vector<double> speed(log.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < log.size(); ++i) {
    std::size_t lo = i, hi = i + 1;
    while (lo > 0 && log.t[lo] - log.t[lo - 1] <= max_gap_s && log.t[i] - log.t[lo - 1] <= half) {
      --lo;
    }
    while (hi < log.size() && log.t[hi] - log.t[hi - 1] <= max_gap_s &&
           log.t[hi] - log.t[i] <= half) {
      ++hi;
    }
    if (hi - lo < 3) continue;
    Eigen::Matrix<double, 12, 1> mean_q = Eigen::Matrix<double, 12, 1>::Zero();
    double mean_t = 0.0;
    for (std::size_t j = lo; j < hi; ++j) {
      mean_t += log.t[j] - log.t[i];
      mean_q.head<6>() += log.q1[j] - log.q1[i];
      mean_q.tail<6>() += log.q2[j] - log.q2[i];
    }
    mean_t /= static_cast<double>(hi - lo);
    mean_q /= static_cast<double>(hi - lo);
    double s_tt = 0.0;
    Eigen::Matrix<double, 12, 1> s_tq = Eigen::Matrix<double, 12, 1>::Zero();
    for (std::size_t j = lo; j < hi; ++j) {
      const double dt = log.t[j] - log.t[i] - mean_t;
      Eigen::Matrix<double, 12, 1> dq;
      dq << log.q1[j] - log.q1[i], log.q2[j] - log.q2[i];
      s_tt += dt * dt;
      s_tq += dt * (dq - mean_q);
    }
    if (s_tt > 0.0) speed[i] = s_tq.norm() / s_tt;
  }
  return speed;
}

TEST(StationaryFilterTest, SlidingWindowSpeedEqualsTheDirectRegressionAtEverySample) {
  // 20 s of dwells and moves with encoder noise, dropped samples and two gaps, at 125 and 2000 Hz
  // (windows of 25 and 400 samples).
  for (double rate : {125.0, 2000.0}) {
    std::mt19937_64 rng(kSeed);
    std::normal_distribution<double> noise(0.0, 1e-4);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    MergedLog log;
    for (int k = 0; k / rate <= 20.0; ++k) {
      if (u(rng) < 0.02) continue;  // dropped
      const double t = k / rate + (k / rate > 7.0 ? 0.3 : 0.0) + (k / rate > 13.0 ? 0.1 : 0.0);
      Vector6d q1 = Vector6d::Constant(0.5), q2 = Vector6d::Constant(-0.5);
      q1[0] += 0.4 * std::sin(0.8 * t) * std::sin(0.8 * t);
      q2[3] -= 0.2 * std::sin(0.8 * t);
      for (int j = 0; j < kLogJoints; ++j) {
        q1[j] += noise(rng);
        q2[j] += noise(rng);
      }
      log.t.push_back(t);
      log.q1.push_back(q1);
      log.q2.push_back(q2);
    }
    const std::vector<double> speed = EstimateJointSpeed(log, 0.2, 0.05);
    const std::vector<double> direct = DirectSpeed(log, 0.2, 0.05);
    ASSERT_EQ(speed.size(), direct.size());
    int infinite = 0;
    for (std::size_t i = 0; i < speed.size(); ++i) {
      if (std::isinf(direct[i])) {
        EXPECT_TRUE(std::isinf(speed[i])) << "sample " << i << " at " << rate << " Hz";
        ++infinite;
        continue;
      }
      EXPECT_NEAR(speed[i], direct[i], 1e-12 + 1e-9 * direct[i])
          << "sample " << i << " at " << rate << " Hz";
    }
    EXPECT_LT(infinite, 10);  // only next to the gaps
  }
}

// Dwell 1 s, move 1 s, dwell 0.5 s, move, dwell 1.5 s.
double Profile(double t) {
  auto smooth = [](double x) { return x <= 0 ? 0.0 : x >= 1 ? 1.0 : x * x * (3 - 2 * x); };
  return 0.5 * smooth(t - 1.0) + 0.5 * smooth(t - 2.5);
}

StationaryOptions MinDwell(double seconds) {
  StationaryOptions options;
  options.min_dwell_s = seconds;
  return options;
}

TEST(StationaryFilterTest, FindsDwellsAndDropsShortOnes) {
  const MergedLog log = Log(5.0, Profile, 2e-5);
  const StationaryOptions options = MinDwell(0.8);
  const StationaryResult r = FindDwells(log, options);
  ASSERT_EQ(r.dwells.size(), 2u);
  EXPECT_EQ(r.short_dwells, 1);
  // The dropped run's length is recorded: the 0.5 s rest less the velocity window's blur.
  ASSERT_EQ(r.short_dwell_s.size(), 1u);
  EXPECT_GT(r.short_dwell_s[0], 0.2);
  EXPECT_LT(r.short_dwell_s[0], 0.8);
  EXPECT_NEAR(log.t[r.dwells[0].begin], 0.0, 1e-9);
  EXPECT_GT(log.t[r.dwells[0].end - 1], 0.85);
  EXPECT_LE(log.t[r.dwells[0].end - 1], 1.02);
  EXPECT_GE(log.t[r.dwells[1].begin], 3.5);
  EXPECT_LT(log.t[r.dwells[1].begin], 3.65);
  EXPECT_EQ(r.dwells[1].end, log.size());
  int in_dwells = 0;
  for (const Dwell& d : r.dwells) in_dwells += static_cast<int>(d.end - d.begin);
  EXPECT_EQ(r.dwell_samples, in_dwells);
  EXPECT_GT(r.stationary_samples, r.dwell_samples);
}

TEST(StationaryFilterTest, AGapSplitsADwell) {
  MergedLog log = Log(3.0, [](double) { return 0.0; });
  const std::size_t cut = log.size() / 2;
  for (std::size_t i = cut; i < log.size(); ++i) log.t[i] += 0.2;  // 0.2 s without samples
  StationaryOptions options;
  options.min_dwell_s = 1.0;
  EXPECT_EQ(FindDwells(log, options).dwells.size(), 2u);
}

TEST(StationaryFilterTest, DisabledKeepsEverySample) {
  const MergedLog log = Log(5.0, Profile);
  StationaryOptions options;
  options.enabled = false;
  const StationaryResult r = FindDwells(log, options);
  ASSERT_EQ(r.dwells.size(), 1u);
  EXPECT_EQ(r.dwell_samples, static_cast<int>(log.size()));
}

// The first n samples of a log (what a live recording holds so far).
MergedLog Prefix(const MergedLog& log, std::size_t n) {
  MergedLog p;
  p.t.assign(log.t.begin(), log.t.begin() + n);
  p.q1.assign(log.q1.begin(), log.q1.begin() + n);
  p.q2.assign(log.q2.begin(), log.q2.begin() + n);
  return p;
}

// A log growing in steps of 1 .. 60 samples: the estimator gives each sample its speed once the
// log extends half a window past it, and the speeds are bit-equal to the whole log's.
TEST(StationaryFilterTest, SpeedsOfAGrowingLogAreFinalHalfAWindowOnAndEqualTheBatch) {
  MergedLog log = Log(5.0, Profile, 1e-4);
  for (std::size_t i = log.size() / 3; i < log.size(); ++i) log.t[i] += 0.2;  // and a gap
  const double window = 0.2;
  const std::vector<double> batch = EstimateJointSpeed(log, window, 0.05);
  std::mt19937_64 rng(kSeed);
  std::uniform_int_distribution<std::size_t> step(1, 60);
  JointSpeedEstimator estimator(window, 0.05);
  std::vector<double> speed;
  for (std::size_t n = 0; n < log.size();) {
    n = std::min(log.size(), n + step(rng));
    const MergedLog so_far = Prefix(log, n);
    estimator.Advance(so_far, false, &speed);
    ASSERT_EQ(speed.size(), estimator.done());
    // Every sample more than half a window before the last one is done; none after it.
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(i < speed.size(), so_far.t[n - 1] - so_far.t[i] > 0.5 * window) << i << " of " << n;
    }
  }
  estimator.Advance(log, true, &speed);
  ASSERT_EQ(speed.size(), batch.size());
  for (std::size_t i = 0; i < batch.size(); ++i) ASSERT_EQ(speed[i], batch[i]) << "sample " << i;
}

TEST(StationaryFilterTest, DwellsOfAGrowingLogCloseWhenMotionFollowsAndEqualTheBatch) {
  const MergedLog log = Log(5.0, Profile, 2e-5);
  const StationaryOptions options = MinDwell(0.8);
  const StationaryResult batch = FindDwells(log, options);
  ASSERT_EQ(batch.dwells.size(), 2u);
  DwellFinder finder(options);
  StationaryResult live;
  std::size_t n = 0;
  // Up to 1.3 s the first dwell (0 ... ~1 s) has ended in motion whose speed is final.
  for (; log.t[n] < 1.3; n += 7) finder.Advance(Prefix(log, n), false, &live);
  ASSERT_EQ(live.dwells.size(), 1u);
  EXPECT_EQ(live.dwells[0].begin, batch.dwells[0].begin);
  EXPECT_EQ(live.dwells[0].end, batch.dwells[0].end);
  // The last dwell runs to the end of the log: only the end of input closes it.
  finder.Advance(log, false, &live);
  EXPECT_EQ(live.dwells.size(), 1u);
  EXPECT_EQ(live.short_dwells, batch.short_dwells);
  finder.Advance(log, true, &live);
  ASSERT_EQ(live.dwells.size(), batch.dwells.size());
  for (std::size_t k = 0; k < batch.dwells.size(); ++k) {
    EXPECT_EQ(live.dwells[k].begin, batch.dwells[k].begin);
    EXPECT_EQ(live.dwells[k].end, batch.dwells[k].end);
  }
  EXPECT_EQ(live.stationary_samples, batch.stationary_samples);
  EXPECT_EQ(live.dwell_samples, batch.dwell_samples);
  EXPECT_EQ(finder.done(), log.size());
}

}  // namespace
}  // namespace kinecal
