// kinecal deviations SCENARIO.yaml [--draws N] [--configs M] [--seed S] [--json]
//
// How far each simulated arm's true kinematics put its flange from the nominal model's: the
// grounding figure of a scenario's kinematic deviations, to set beside a real arm's (a factory
// calibration against nominal: `kinecal fk --calibration`, docs/validation.md).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numeric>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "kinecal/input_error.h"
#include "kinecal/robot_model.h"
#include "kinecal/sim/random.h"
#include "kinecal/sim/scenario.h"
#include "kinecal/sim/simulate.h"
#include "kinecal/study/summary.h"
#include "kinecal/dataset/whole_scenario.h"

namespace kinecal::cli {
namespace {

struct Spread {
  double mean = 0, p90 = 0, max = 0;
};

// Mean, p90 (the studies' percentile, study::Percentile) and max of v, times scale.
Spread SpreadOf(const std::vector<double>& v, double scale) {
  Spread s;
  if (v.empty()) return s;
  s.mean = scale * std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  s.p90 = scale * study::Percentile(v, 0.9);
  s.max = scale * *std::max_element(v.begin(), v.end());
  return s;
}

nlohmann::json SpreadJson(const Spread& s) {
  return {{"mean", s.mean}, {"p90", s.p90}, {"max", s.max}};
}

// Configurations uniform within the joint limits, clipped to one turn either way.
std::vector<Eigen::VectorXd> DrawConfigurations(const RobotModel& model, int count,
                                                std::uint64_t seed, int robot) {
  sim::Rng rng(seed, "deviations/configurations/robot" + std::to_string(robot + 1));
  std::vector<Eigen::VectorXd> q(static_cast<std::size_t>(count), Eigen::VectorXd(model.dof()));
  for (Eigen::VectorXd& c : q) {
    for (int j = 0; j < model.dof(); ++j) {
      const JointInfo& info = model.joints()[static_cast<std::size_t>(j)];
      c[j] = rng.Uniform(std::max(info.lower, -M_PI), std::min(info.upper, M_PI));
    }
  }
  return q;
}

}  // namespace

RunFn AddDeviationsCommand(CLI::App& app) {
  struct Args {
    std::string scenario;
    int draws = 20, configs = 1000;
    std::optional<std::uint64_t> seed;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "deviations",
      "How far each robot's true kinematics put the flange from nominal (over draws and poses)");
  sub->add_option("scenario", args->scenario, "scenario YAML file")->required();
  sub->add_option("--draws", args->draws,
                  "deviation draws (seeds S, S+1, ...; 1 when the deviations are explicit)")
      ->capture_default_str()->check(CLI::Range(1, 100000));
  sub->add_option("--configs", args->configs,
                  "joint configurations per draw, uniform within the joint limits (at most one "
                  "turn either way)")
      ->capture_default_str()->check(CLI::Range(1, 1000000));
  AddSeedOption(sub, &args->seed, "first seed (default: the scenario's)");
  sub->add_flag("--json", args->json, "print the figures as JSON");
  return [args]() {
    sim::Scenario scenario = dataset::LoadWholeScenario(args->scenario);
    const std::uint64_t seed0 = args->seed ? *args->seed : scenario.seed;
    nlohmann::json out{{"scenario", scenario.name}, {"first_seed", seed0},
                       {"configurations", args->configs}, {"robots", nlohmann::json::array()}};
    for (int i = 0; i < 2; ++i) {
      const sim::DeviationSpec& spec = scenario.robots[i].deviations;
      const RobotModel nominal = RobotModel::FromUrdfFile(scenario.robots[i].urdf_path);
      const std::vector<Eigen::VectorXd> q = DrawConfigurations(nominal, args->configs, seed0, i);
      const int draws = spec.drawn() ? args->draws : 1;
      std::vector<double> position, rotation;
      for (int k = 0; k < draws; ++k) {
        scenario.seed = seed0 + static_cast<std::uint64_t>(k);
        const DhDeltas deltas = sim::TrueDeltas(scenario, i, nominal.dof());
        const RobotModel truth = deltas.empty() ? nominal : nominal.WithDhDeltas(deltas);
        const FkDifference d = CompareFk(nominal, truth, q);
        position.insert(position.end(), d.position_m.begin(), d.position_m.end());
        rotation.insert(rotation.end(), d.rotation_rad.begin(), d.rotation_rad.end());
      }
      const Spread mm = SpreadOf(position, 1e3), deg = SpreadOf(rotation, 180.0 / M_PI);
      const std::string source = !spec.true_calibration.empty() ? "true_calibration " + spec.true_calibration
                                 : spec.drawn()                  ? "drawn"
                                 : spec.explicit_deltas.empty()  ? "none (exact)"
                                                                 : "explicit";
      out["robots"].push_back({{"robot", i + 1},
                               {"urdf", scenario.robots[i].urdf_path},
                               {"deviations", source},
                               {"draws", draws},
                               {"flange_position_mm", SpreadJson(mm)},
                               {"flange_rotation_deg", SpreadJson(deg)}});
      if (args->json) continue;
      std::cout << "robot " << i + 1 << " (" << scenario.robots[i].urdf_path << "): deviations "
                << source << ", " << draws << " draw" << (draws == 1 ? "" : "s") << " x "
                << args->configs << " configurations\n"
                << std::fixed << std::setprecision(3) << "  flange position   mean " << mm.mean
                << " mm, p90 " << mm.p90 << ", max " << mm.max << "\n"
                << "  flange rotation   mean " << deg.mean << " deg, p90 " << deg.p90 << ", max "
                << deg.max << "\n"
                << std::defaultfloat;
    }
    if (args->json) std::cout << out.dump(2) << "\n";
    return int{kExitOk};
  };
}

}  // namespace kinecal::cli
