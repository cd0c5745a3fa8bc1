// The sensor noise of a dataset's pictures (kinecal/dataset/sensor_noise.h): off leaves the bytes
// alone, on it has the asked spread, the same seed and stream give the same noise and another
// stream other noise, depth stays positive where something is and zero where nothing is.
#include "kinecal/dataset/sensor_noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace kinecal::dataset {
namespace {

constexpr std::size_t kPixels = 40000;

std::vector<std::uint8_t> Grey(std::uint8_t level) {
  return std::vector<std::uint8_t>(3 * kPixels, level);
}

TEST(SensorNoise, OffLeavesThePictureAlone) {
  std::vector<std::uint8_t> rgb = Grey(100);
  rgb[7] = 0;
  rgb[8] = 255;
  std::vector<float> depth(kPixels, 2.5f);
  depth[3] = 0.0f;
  const std::vector<std::uint8_t> rgb0 = rgb;
  const std::vector<float> depth0 = depth;
  AddSensorNoise({}, 1, NoiseStream(0, 0, 0), &rgb, &depth);
  EXPECT_EQ(rgb, rgb0);
  EXPECT_EQ(depth, depth0);
  // Colour noise alone leaves the depth alone, and the other way round.
  sim::SensorNoiseSpec colour;
  colour.rgb_sigma = 3.0;
  AddSensorNoise(colour, 1, NoiseStream(0, 0, 0), &rgb, &depth);
  EXPECT_NE(rgb, rgb0);
  EXPECT_EQ(depth, depth0);
  sim::SensorNoiseSpec range;
  range.depth_sigma_m = 0.01;
  std::vector<std::uint8_t> rgb1 = rgb0;
  AddSensorNoise(range, 1, NoiseStream(0, 0, 0), &rgb1, &depth);
  EXPECT_EQ(rgb1, rgb0);
  EXPECT_NE(depth, depth0);
}

TEST(SensorNoise, HasTheAskedSpreadAndNoBias) {
  sim::SensorNoiseSpec noise;
  noise.rgb_sigma = 4.0;
  noise.depth_sigma_m = 0.02;
  std::vector<std::uint8_t> rgb = Grey(128);
  std::vector<float> depth(kPixels, 3.0f);
  AddSensorNoise(noise, 42, NoiseStream(1, 3, 1), &rgb, &depth);
  double sum = 0, sq = 0;
  for (const std::uint8_t b : rgb) {
    sum += b - 128.0;
    sq += (b - 128.0) * (b - 128.0);
  }
  const double n = static_cast<double>(rgb.size());
  EXPECT_NEAR(sum / n, 0.0, 0.1);
  // Rounding to whole levels adds 1/12 to the variance.
  EXPECT_NEAR(std::sqrt(sq / n - 1.0 / 12.0), 4.0, 0.1);
  double dsum = 0, dsq = 0;
  for (const float z : depth) {
    dsum += z - 3.0;
    dsq += (z - 3.0) * (z - 3.0);
  }
  EXPECT_NEAR(dsum / kPixels, 0.0, 0.001);
  EXPECT_NEAR(std::sqrt(dsq / kPixels), 0.02, 0.001);
}

TEST(SensorNoise, SeededPerStream) {
  sim::SensorNoiseSpec noise;
  noise.rgb_sigma = 2.0;
  noise.depth_sigma_m = 0.005;
  auto draw = [&](std::uint64_t seed, const std::string& stream) {
    std::vector<std::uint8_t> rgb = Grey(60);
    std::vector<float> depth(kPixels, 1.5f);
    AddSensorNoise(noise, seed, stream, &rgb, &depth);
    return std::make_pair(rgb, depth);
  };
  EXPECT_EQ(draw(5, NoiseStream(0, 2, 1)), draw(5, NoiseStream(0, 2, 1)));
  EXPECT_NE(draw(5, NoiseStream(0, 2, 1)).first, draw(6, NoiseStream(0, 2, 1)).first);
  EXPECT_NE(draw(5, NoiseStream(0, 2, 1)).first, draw(5, NoiseStream(0, 2, 0)).first);
  EXPECT_NE(draw(5, NoiseStream(0, 2, 1)).first, draw(5, NoiseStream(1, 2, 1)).first);
  EXPECT_NE(draw(5, NoiseStream(0, 2, 1)).first, draw(5, NoiseStream(0, 3, 1)).first);
  EXPECT_EQ(NoiseStream(1, 12, 0), "dataset/noise/1/12/0");
}

TEST(SensorNoise, ClampsColourAndKeepsDepthPositiveWhereSomethingIs) {
  sim::SensorNoiseSpec noise;
  noise.rgb_sigma = 50.0;
  noise.depth_sigma_m = 1.0;
  std::vector<std::uint8_t> rgb(3 * kPixels);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = i % 2 ? 250 : 5;
  std::vector<float> depth(kPixels, 0.05f);
  for (std::size_t i = 0; i < kPixels; i += 2) depth[i] = 0.0f;  // nothing there
  AddSensorNoise(noise, 9, NoiseStream(0, 0, 0), &rgb, &depth);
  int at_zero = 0, at_full = 0;
  for (const std::uint8_t b : rgb) {
    at_zero += b == 0;
    at_full += b == 255;
  }
  EXPECT_GT(at_zero, 1000);  // clamped, not wrapped around
  EXPECT_GT(at_full, 1000);
  int clamped = 0;
  for (std::size_t i = 0; i < kPixels; ++i) {
    if (i % 2 == 0) {
      EXPECT_EQ(depth[i], 0.0f);
    } else {
      EXPECT_GE(depth[i], kMinNoisyDepth_m);
      clamped += depth[i] == kMinNoisyDepth_m;
    }
  }
  EXPECT_GT(clamped, 1000);
}

}  // namespace
}  // namespace kinecal::dataset
