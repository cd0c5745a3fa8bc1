#include "kinecal/sim/random.h"

#include <gtest/gtest.h>

#include <cmath>

namespace kinecal::sim {
namespace {

TEST(Rng, SameSeedAndStreamRepeat) {
  Rng a(42, "x"), b(42, "x"), c(42, "y");
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t va = a.NextU64();
    EXPECT_EQ(va, b.NextU64());
    differs = differs || va != c.NextU64();
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, NormalMoments) {
  Rng rng(7, "normal");
  constexpr int kN = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < kN; ++i) {
    const double x = rng.Normal();
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / kN, 0.0, 0.01);
  EXPECT_NEAR(sum2 / kN, 1.0, 0.01);
}

TEST(Rng, UniformRange) {
  Rng rng(3, "u");
  for (int i = 0; i < 10000; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

}  // namespace
}  // namespace kinecal::sim
