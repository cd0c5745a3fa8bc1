#include "kinecal/moving_samples.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace kinecal {
namespace {

// A merged log at 125 Hz of robot 2 moving as q2(t) = a t + b t^2 on every joint.
MergedLog Motion(double a, double b, int n = 500) {
  MergedLog m;
  for (int i = 0; i < n; ++i) {
    const double t = 0.008 * i;
    m.t.push_back(t);
    m.q1.push_back(Vector6d::Constant(0.1 * t));
    m.q2.push_back(Vector6d::Constant(a * t + b * t * t));
  }
  return m;
}

MovingOptions On() {
  MovingOptions o;
  o.enabled = true;
  return o;
}

TEST(TimestampJitter, MeasuresTheSpreadOfTheStampsAndIgnoresDrops) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> jitter(0.0, 0.001);
  JointLog regular, jittered;
  for (int i = 0; i < 20000; ++i) {
    if (i % 97 == 0) continue;  // a dropped packet: a double step
    regular.t.push_back(0.008 * i);
    jittered.t.push_back(0.008 * i + jitter(rng));
  }
  regular.q.resize(regular.t.size());
  jittered.q.resize(jittered.t.size());
  EXPECT_LT(TimestampJitter(regular), 1e-9);
  // Stamps of 1 ms std out of order would not be a log; here they are only the std's measure.
  EXPECT_NEAR(TimestampJitter(jittered), 0.001, 0.0002);
  EXPECT_EQ(TimestampJitter(JointLog()), 0.0);
}

TEST(MovingPoses, DecimatesTheMovingSamplesWithTheirVelocityAndErrors) {
  const MergedLog m = Motion(0.5, 0.0);
  std::vector<std::uint8_t> stationary(m.size(), 0);
  for (std::size_t i = 100; i < 200; ++i) stationary[i] = 1;  // a rest
  TimingUncertainty u;
  u.offset_std_s = 3e-4;
  u.jitter2_s = 4e-4;
  std::vector<std::size_t> index;
  const std::vector<PoseSubset> p = MovingPoses(m, stationary, On(), 0.05, u, 0.008, &index);
  ASSERT_EQ(p.size(), index.size());
  ASSERT_GT(p.size(), 20u);
  for (std::size_t k = 0; k < p.size(); ++k) {
    EXPECT_FALSE(stationary[index[k]]);
    if (k > 0) {
      EXPECT_GE(p[k].t_first - p[k - 1].t_first, 0.1 - 1e-12);
    }
    EXPECT_EQ(p[k].samples, 1);
    EXPECT_TRUE(p[k].q2 == m.q2[index[k]]);
    EXPECT_NEAR(p[k].qdot2[3], 0.5, 1e-9);
    EXPECT_NEAR(p[k].time_sigma_s, 5e-4, 1e-12);      // sqrt(3^2 + 4^2) * 1e-4
    EXPECT_LT(p[k].interpolation_sigma_rad.maxCoeff(), 1e-9);  // a straight motion
  }
  // A curved motion: |qddot| h^2 / 8 = 2 * 0.008^2 / 8.
  const std::vector<PoseSubset> c =
      MovingPoses(Motion(0.0, 1.0), std::vector<std::uint8_t>(500, 0), On(), 0.05, u, 0.008, nullptr);
  ASSERT_FALSE(c.empty());
  EXPECT_NEAR(c[3].interpolation_sigma_rad[0], 2.0 * 0.008 * 0.008 / 8.0, 1e-9);
}

TEST(MovingPoses, NoneWhenDisabledOrAcrossGaps) {
  const MergedLog m = Motion(0.5, 0.0);
  const std::vector<std::uint8_t> moving(m.size(), 0);
  EXPECT_TRUE(MovingPoses(m, moving, MovingOptions(), 0.05, {}, 0.008, nullptr).empty());
  // Every step longer than max_gap_s: no sample has its neighbours.
  EXPECT_TRUE(MovingPoses(m, moving, On(), 0.005, {}, 0.008, nullptr).empty());
}

TEST(TimingUncertainty, GrowsWithTheDistanceFromTheReferenceTime) {
  TimingUncertainty u;
  u.offset_std_s = 1e-4;
  u.drift_std = 1e-6;
  u.reference_time_s = 100.0;
  EXPECT_NEAR(u.Sigma(100.0), 1e-4, 1e-15);
  EXPECT_NEAR(u.Sigma(200.0), std::sqrt(2.0) * 1e-4, 1e-15);
}

}  // namespace
}  // namespace kinecal
