// Per-trial seeds of a Monte Carlo study (kinecal::study) and per-episode seeds of a training
// dataset (kinecal::dataset: TrialSeed(seed, 0, episode)). A trial's seed depends only on the
// scenario seed, the sweep point index and the trial index, never on --jobs, --shard or the order
// trials finish.
#pragma once

#include <cstdint>

namespace kinecal::base {

/// The SplitMix64 output function (Steele, Lea & Flood 2014, "Fast splittable pseudorandom
/// number generators"): z = x + 0x9e3779b97f4a7c15, then two xor-shift-multiply rounds. A
/// bijection on 64-bit words with good avalanche, so neighbouring inputs give unrelated outputs.
std::uint64_t SplitMix64(std::uint64_t x);

/// The seed of trial `trial` at sweep point `point` of a study of a scenario with seed
/// `scenario_seed`:
///   TrialSeed = SplitMix64(SplitMix64(SplitMix64(scenario_seed) ^ point) ^ trial).
/// Documented in docs/montecarlo.md; changing it changes every study's numbers.
std::uint64_t TrialSeed(std::uint64_t scenario_seed, std::uint64_t point, std::uint64_t trial);

}  // namespace kinecal::base
