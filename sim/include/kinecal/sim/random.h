// Seeded random streams for the simulator. Every random draw in a simulation comes from a Rng
// derived from the scenario seed and a fixed stream name, so the same scenario and seed give the
// same output on every platform (no std:: distributions, whose algorithms are unspecified).
#pragma once

#include <cstdint>
#include <string>

namespace kinecal::sim {

/// A small portable generator (SplitMix64 seeding a xoshiro256** state).
class Rng {
 public:
  /// The stream for `stream_name` under `seed` (e.g. "deviations/robot1").
  Rng(std::uint64_t seed, const std::string& stream_name);
  std::uint64_t NextU64();
  /// Uniform in [0, 1).
  double Uniform();
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Standard normal (Box-Muller, both values used).
  double Normal();
  double Normal(double mean, double sigma) { return mean + sigma * Normal(); }

 private:
  std::uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace kinecal::sim
