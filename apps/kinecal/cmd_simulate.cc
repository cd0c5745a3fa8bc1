// kinecal simulate SCENARIO.yaml --out DIR [--seed N] [--snapshots] [--frames FPS] [render options]
#include <iostream>
#include <memory>

#include "commands.h"
#include "kinecal/sim/outputs.h"
#include "kinecal/sim/scenario.h"
#include "kinecal/sim/simulate.h"
#include "render_args.h"
#include "kinecal/dataset/whole_scenario.h"

namespace kinecal::cli {

RunFn AddSimulateCommand(CLI::App& app) {
  struct Args {
    std::string scenario, out;
    std::optional<std::uint64_t> seed;
    PictureArgs pictures;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "simulate", "Simulate the two-robot experiment of a scenario and write its logs and truth");
  sub->add_option("scenario", args->scenario, "scenario YAML file")->required();
  sub->add_option("--out", args->out, "output directory")->required();
  AddSeedOption(sub, &args->seed, "seed (overrides the scenario's)");
  AddPictureArgs(sub, &args->pictures);
  return [args]() {
    sim::Scenario scenario = dataset::LoadWholeScenario(args->scenario);
    if (args->seed) scenario.seed = *args->seed;
    sim::SimulateOptions options;
    PictureSession pictures;  // only --snapshots / --frames touch OpenGL
    if (const int code = pictures.Start("kinecal simulate", scenario, args->pictures, args->out,
                                        &options)) {
      return code;
    }
    const sim::SimulationResult result = sim::Simulate(scenario, options);
    if (result.status != sim::SimStatus::kOk) {
      std::cerr << "kinecal simulate: " << args->scenario << ": " << result.message << "\n";
      // A script the arms cannot follow is a problem of the scenario; divergence of the physics.
      return int{result.status == sim::SimStatus::kDiverged ? kExitDiverged : kExitBadInput};
    }
    sim::WriteSimulationOutputs(result, args->out);
    pictures.Finish(std::cout);
    const nlohmann::json stats = sim::SimStatsJson(result, true);
    std::cout << "simulated " << scenario.name << " (seed " << scenario.seed << "): "
              << stats["simulated_time_s"].get<double>() << " s in "
              << stats["wall_time_s"].get<double>() << " s wall (planning "
              << stats["planning_wall_s"].get<double>() << " s, "
              << static_cast<long>(stats["steps_per_s"].get<double>())
              << " steps/s while stepping); closure "
              << stats["closure_moving_mm"].get<double>() * 1e3 << " um moving, "
              << stats["closure_rest_mm"].get<double>() * 1e3 << " um at rest -> " << args->out
              << "\n";
    return int{kExitOk};
  };
}

}  // namespace kinecal::cli
