#include "kinecal/dataset/whole_scenario.h"

#include "kinecal/dataset/episode.h"
#include "kinecal/dataset/ranges.h"

#ifdef KINECAL_DATASET_HAVE_RENDER
#include "kinecal/render/camera.h"
#endif

namespace kinecal::dataset {

void CheckWholeScenario(const sim::Scenario& scenario) {
#ifdef KINECAL_DATASET_HAVE_RENDER
  (void)render::ScenarioCameras(scenario);
#endif
  const DatasetSpec spec = ParseDatasetSpec(scenario);
  if (spec.has_section) CheckImageSpec(scenario, spec.images);
}

sim::Scenario LoadWholeScenario(const std::string& path) {
  sim::Scenario scenario = sim::LoadScenario(path);
  CheckWholeScenario(scenario);
  return scenario;
}

}  // namespace kinecal::dataset
