#include "kinecal/dataset/sensor_noise.h"

#include <algorithm>
#include <cmath>

#include "kinecal/sim/random.h"

namespace kinecal::dataset {

std::string NoiseStream(int session, std::size_t picture, std::size_t camera) {
  return "dataset/noise/" + std::to_string(session) + "/" + std::to_string(picture) + "/" +
         std::to_string(camera);
}

void AddSensorNoise(const sim::SensorNoiseSpec& noise, std::uint64_t seed,
                    const std::string& stream, std::vector<std::uint8_t>* rgb,
                    std::vector<float>* depth_m) {
  if (!noise.any()) return;
  sim::Rng rng(seed, stream);
  if (noise.rgb_sigma > 0.0 && rgb != nullptr) {
    for (std::uint8_t& b : *rgb) {
      const double v = std::nearbyint(b + noise.rgb_sigma * rng.Normal());
      b = static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0));
    }
  }
  if (noise.depth_sigma_m > 0.0 && depth_m != nullptr) {
    for (float& z : *depth_m) {
      if (z <= 0.0f) continue;
      const double noisy = z + noise.depth_sigma_m * rng.Normal();
      z = std::max(static_cast<float>(noisy), kMinNoisyDepth_m);
    }
  }
}

}  // namespace kinecal::dataset
