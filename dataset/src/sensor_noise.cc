#include "kinecal/dataset/sensor_noise.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "kinecal/sim/random.h"

namespace kinecal::dataset {
namespace {

constexpr int kQuantileBits = 16;
constexpr std::size_t kQuantiles = std::size_t{1} << kQuantileBits;

// The standard normal's kQuantiles quantiles at the middle of their bins:
// Phi^-1((i + 0.5) / kQuantiles), Phi(x) = erfc(-x / sqrt 2) / 2, by bisection (and symmetry).
// A pixel's noise is one of them, picked by kQuantileBits bits of the stream: four per draw of
// the generator, ~30x cheaper than Box-Muller (sim::Rng::Normal) per pixel.
const std::array<float, kQuantiles>& NormalQuantiles() {
  static const std::array<float, kQuantiles> table = [] {
    std::array<float, kQuantiles> t{};
    for (std::size_t i = kQuantiles / 2; i < kQuantiles; ++i) {
      const double p = (static_cast<double>(i) + 0.5) / kQuantiles;
      double lo = 0.0, hi = 10.0;
      for (int k = 0; k < 48; ++k) {
        const double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
      }
      t[i] = static_cast<float>(0.5 * (lo + hi));
      t[kQuantiles - 1 - i] = -t[i];
    }
    return t;
  }();
  return table;
}

// Standard normal deviates from a stream, kQuantileBits bits each.
class Deviates {
 public:
  Deviates(std::uint64_t seed, const std::string& stream)
      : rng_(seed, stream), table_(NormalQuantiles()) {}
  double Next() {
    if (left_ == 0) {
      bits_ = rng_.NextU64();
      left_ = 64 / kQuantileBits;
    }
    const double x = table_[bits_ & (kQuantiles - 1)];
    bits_ >>= kQuantileBits;
    --left_;
    return x;
  }

 private:
  sim::Rng rng_;
  const std::array<float, kQuantiles>& table_;
  std::uint64_t bits_ = 0;
  int left_ = 0;
};

}  // namespace

std::string NoiseStream(int session, std::size_t picture, std::size_t camera) {
  return "dataset/noise/" + std::to_string(session) + "/" + std::to_string(picture) + "/" +
         std::to_string(camera);
}

void AddSensorNoise(const sim::SensorNoiseSpec& noise, std::uint64_t seed,
                    const std::string& stream, std::vector<std::uint8_t>* rgb,
                    std::vector<float>* depth_m) {
  if (!noise.any()) return;
  Deviates rng(seed, stream);
  if (noise.rgb_sigma > 0.0 && rgb != nullptr) {
    for (std::uint8_t& b : *rgb) {
      const double v = std::nearbyint(b + noise.rgb_sigma * rng.Next());
      b = static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0));
    }
  }
  if (noise.depth_sigma_m > 0.0 && depth_m != nullptr) {
    for (float& z : *depth_m) {
      if (z <= 0.0f) continue;
      const double noisy = z + noise.depth_sigma_m * rng.Next();
      z = std::max(static_cast<float>(noisy), kMinNoisyDepth_m);
    }
  }
}

}  // namespace kinecal::dataset
