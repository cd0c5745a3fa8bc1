#include "scenario_check.h"

#include "kinecal/dataset/episode.h"
#include "kinecal/dataset/ranges.h"
#include "kinecal/input_error.h"
#include "kinecal/sim/experiment.h"
#include "kinecal/solver.h"

#ifdef KINECAL_HAVE_RENDER
#include "kinecal/render/camera.h"
#endif

namespace kinecal::cli {

sim::Scenario LoadWholeScenario(const std::string& path) {
  sim::Scenario scenario = sim::LoadScenario(path);  // its pipeline: and method: included
#ifdef KINECAL_HAVE_RENDER
  (void)render::ScenarioCameras(scenario);
#endif
  const dataset::DatasetSpec spec = dataset::ParseDatasetSpec(scenario);
  if (spec.has_section) dataset::CheckImageSpec(scenario, spec.images);
  return scenario;
}

}  // namespace kinecal::cli
