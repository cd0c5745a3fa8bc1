#include "kinecal/base/seed.h"

namespace kinecal::base {

std::uint64_t SplitMix64(std::uint64_t x) {
  constexpr std::uint64_t kGoldenGamma = 0x9e3779b97f4a7c15ULL;
  constexpr std::uint64_t kMul1 = 0xbf58476d1ce4e5b9ULL;
  constexpr std::uint64_t kMul2 = 0x94d049bb133111ebULL;
  std::uint64_t z = x + kGoldenGamma;
  z = (z ^ (z >> 30)) * kMul1;
  z = (z ^ (z >> 27)) * kMul2;
  return z ^ (z >> 31);
}

std::uint64_t TrialSeed(std::uint64_t scenario_seed, std::uint64_t point, std::uint64_t trial) {
  return SplitMix64(SplitMix64(SplitMix64(scenario_seed) ^ point) ^ trial);
}

}  // namespace kinecal::base
