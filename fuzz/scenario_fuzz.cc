// libFuzzer target: scenario YAML (`kinecal simulate|run|montecarlo|dataset SCENARIO.yaml`,
// sim/src/scenario.cc), its `pipeline:` and `method:` included. Model paths are fixed: see
// scenario_fuzz.h.
#include "fuzz_target.h"
#include "kinecal/sim/scenario.h"
#include "scenario_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = kinecal::fuzz::Text(data, size);
  if (!kinecal::fuzz::NamesOnlyFixedModels(text)) return -1;  // not added to the corpus
  return kinecal::fuzz::Run([&] {
    (void)kinecal::sim::ParseScenario(text, kinecal::fuzz::kScenarioPath,
                                      kinecal::fuzz::kModelsDir);
  });
}
