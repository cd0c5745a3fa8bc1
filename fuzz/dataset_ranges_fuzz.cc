// libFuzzer target: the `dataset:` section of a scenario (`kinecal dataset`,
// dataset/src/ranges.cc). The input is the section's text, appended to a small valid scenario
// (kBase; its models fixed as in scenario_fuzz.h), so the fuzzer spends its time on the ranges;
// every range it accepts is probed against the scenario (ParseDatasetSpec), and a few episodes'
// parameters are drawn and applied as `kinecal dataset` does.
#include "fuzz_target.h"
#include "kinecal/dataset/ranges.h"
#include "kinecal/sim/scenario.h"
#include "scenario_fuzz.h"

namespace {

const char* const kBase = R"(name: fuzz_base
seed: 7
robots:
  - urdf: ur10.urdf
    base: {translation_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
    q_seed_deg: [0, -100, -100, -70, 90, 0]
  - urdf: ur10.urdf
    base: {translation_m: [1.4, 0, 0], rpy_deg: [0, 0, 180]}
    q_seed_deg: [0, -80, 100, -110, -90, 0]
    sampling: {latency_s: 0.004}
coupler:
  file: destaco_tp30.yaml
  T_E1_E2: {translation_mm: [0, 0, 25.8], rpy_deg: [180, 0, 0]}
operator:
  home: {translation_m: [0.7, 0, 0.6], rpy_deg: [0, 90, 0]}
  calibration: 4
  evaluation: 3
)";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string section = kinecal::fuzz::Text(data, size);
  if (!kinecal::fuzz::NamesOnlyFixedModels(section)) return -1;  // not added to the corpus
  return kinecal::fuzz::Run([&] {
    const kinecal::sim::Scenario s = kinecal::sim::ParseScenario(
        kBase + section, kinecal::fuzz::kScenarioPath, kinecal::fuzz::kModelsDir);
    const kinecal::dataset::DatasetSpec spec = kinecal::dataset::ParseDatasetSpec(s);
    for (std::uint64_t episode = 0; episode < 2; ++episode) {
      const std::uint64_t seed = kinecal::dataset::EpisodeSeed(s.seed, episode);
      (void)kinecal::dataset::EpisodeScenario(
          s, kinecal::dataset::DrawParameters(spec, seed), seed);
    }
  });
}
