#include "kinecal/evaluation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "kinecal_testing.h"

namespace kinecal {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(EvaluationTest, CircularMeanWrapsAcrossPlusMinusPi) {
  double mean = 0, std_dev = 0;
  CircularMeanStd({-179.95 * kDeg, 179.95 * kDeg}, &mean, &std_dev);
  EXPECT_NEAR(std::abs(mean), M_PI, 1e-12);
  EXPECT_NEAR(std_dev / kDeg, 0.1 / std::sqrt(2.0), 1e-9);  // 0.1 deg apart, divisor n - 1
  CircularMeanStd({-179.9 * kDeg, -179.9 * kDeg, 179.9 * kDeg, 179.9 * kDeg}, &mean, &std_dev);
  EXPECT_NEAR(std::abs(mean), M_PI, 1e-12);
  EXPECT_LT(std_dev / kDeg, 0.2);
  CircularMeanStd({10 * kDeg, 20 * kDeg}, &mean, &std_dev);
  EXPECT_NEAR(mean / kDeg, 15.0, 1e-9);
  EXPECT_NEAR(std_dev / kDeg, std::sqrt(50.0), 1e-9);
}

TEST(EvaluationTest, ExactDataGiveTheCouplerWithZeroSpread) {
  std::mt19937_64 rng(7);
  const Pose T_M1_M2 = testing::RandomPose(rng, 1.5);
  const Pose T_E1_E2(RotationFromRpy(Eigen::Vector3d(-179.95, -0.15, -1.10) * kDeg),
                     Eigen::Vector3d(-0.94e-3, -0.92e-3, 25.82e-3));
  std::vector<PosePair> pairs;
  for (int n = 0; n < 21; ++n) {
    const Pose T_M1_E1 = testing::RandomPose(rng, 1.0);
    pairs.push_back({T_M1_E1, T_M1_M2.inverse() * T_M1_E1 * T_E1_E2});
  }
  const CouplerStats s = EvaluateCoupler(pairs, T_M1_M2);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(s.samples, 21);
  EXPECT_EQ(s.per_sample.size(), 21u);
  EXPECT_NEAR(s.mean.x_mm, -0.94, 1e-9);
  EXPECT_NEAR(s.mean.y_mm, -0.92, 1e-9);
  EXPECT_NEAR(s.mean.z_mm, 25.82, 1e-9);
  EXPECT_NEAR(s.mean.rx_deg, -179.95, 1e-8);
  EXPECT_NEAR(s.mean.ry_deg, -0.15, 1e-8);
  EXPECT_NEAR(s.mean.rz_deg, -1.10, 1e-8);
  for (double v : {s.std.x_mm, s.std.y_mm, s.std.z_mm, s.std.rx_deg, s.std.ry_deg, s.std.rz_deg}) {
    EXPECT_LT(v, 1e-8);
  }
}

TEST(EvaluationTest, RollNearPiSpreadIsSmallNotThreeSixtyDegrees) {
  // Rolls of -179.98 and +179.98 deg about x: 0.04 deg apart.
  const Pose T_M1_M2 = Pose::Identity();
  std::vector<PosePair> pairs;
  for (double roll : {-179.98, 179.98, -179.99, 179.99}) {
    pairs.push_back({Pose::Identity(), Pose::RotX(roll * kDeg)});
  }
  const CouplerStats s = EvaluateCoupler(pairs, T_M1_M2);
  EXPECT_LT(s.std.rx_deg, 0.05);
  EXPECT_NEAR(std::abs(s.mean.rx_deg), 180.0, 1e-9);
}

TEST(EvaluationTest, FewerThanTwoPosesSaySo) {
  EXPECT_FALSE(EvaluateCoupler({}, Pose::Identity()).ok());
  const CouplerStats one = EvaluateCoupler({{Pose::Identity(), Pose::Identity()}}, Pose::Identity());
  EXPECT_FALSE(one.ok());
  EXPECT_NE(one.message.find("1 poses"), std::string::npos) << one.message;
  EXPECT_EQ(one.samples, 1);
}

}  // namespace
}  // namespace kinecal
