// The camera's sensor noise of a dataset's pictures (the scenario's appearance.sensor,
// kinecal/sim/appearance.h): added to the colour and depth images after they are drawn and after
// the labels (segmentation, keypoints and their visibility) were computed from the noiseless
// ones. Seeded: the same seed and stream give the same noise, whatever thread draws it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "kinecal/sim/appearance.h"

namespace kinecal::dataset {

/// Smallest depth noise leaves [m]: a pixel that shows something keeps a positive depth (0 means
/// nothing there).
inline constexpr float kMinNoisyDepth_m = 1e-3f;

/// The stream of one picture's noise: "dataset/noise/<session>/<picture>/<camera>".
std::string NoiseStream(int session, std::size_t picture, std::size_t camera);

/// Adds noise.rgb_sigma * N(0, 1) to every byte of `rgb` (rounded to the nearest level, clamped
/// to 0..255), then noise.depth_sigma_m * N(0, 1) to every depth > 0 of `depth_m` (clamped to at
/// least kMinNoisyDepth_m; zeros stay zero), in that order from sim::Rng(seed, stream). N(0, 1)
/// is one of the standard normal's 65536 bin-centre quantiles (|x| < 4.4), picked by 16 bits
/// of the stream (four per 64-bit draw).
/// A zero sigma leaves its image untouched and draws nothing. `depth_m` may be null.
void AddSensorNoise(const sim::SensorNoiseSpec& noise, std::uint64_t seed,
                    const std::string& stream, std::vector<std::uint8_t>* rgb,
                    std::vector<float>* depth_m);

}  // namespace kinecal::dataset
