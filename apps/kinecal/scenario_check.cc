#include "scenario_check.h"

#include <yaml-cpp/yaml.h>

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
  sim::Scenario scenario = sim::LoadScenario(path);
  (void)sim::ScenarioPipelineConfig(scenario);
  Method method;
  if (!scenario.method.empty() && !ParseMethod(scenario.method, &method)) {
    const YAML::Node node = sim::ScenarioSection(scenario, "method");
    throw InputError(scenario.source, node.IsDefined() ? node.Mark().line + 1 : 0, "method",
                     "unknown method '" + scenario.method + "'");
  }
#ifdef KINECAL_HAVE_RENDER
  (void)render::ScenarioCameras(scenario);
#endif
  const dataset::DatasetSpec spec = dataset::ParseDatasetSpec(scenario);
  if (sim::ScenarioSection(scenario, "dataset").IsDefined()) {
    dataset::CheckImageSpec(scenario, spec.images);
  }
  return scenario;
}

}  // namespace kinecal::cli
