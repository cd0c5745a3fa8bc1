#include "kinecal/sim/outputs.h"

#include <cstdio>
#include <filesystem>
#include <utility>
#include <vector>

#include "kinecal/atomic_file.h"
#include "kinecal/result_json.h"

namespace kinecal::sim {
namespace {

nlohmann::json DeltasJson(const DhDeltas& d) {
  if (d.empty()) return nullptr;
  return {{"delta_theta_rad", d.delta_theta},
          {"delta_a_m", d.delta_a},
          {"delta_d_m", d.delta_d},
          {"delta_alpha_rad", d.delta_alpha}};
}

nlohmann::json IntervalsJson(const SessionResult& s) {
  nlohmann::json out = nlohmann::json::array();
  for (const StationaryInterval& i : s.stationary) {
    out.push_back({{"target", i.target}, {"start_s", i.start_s}, {"end_s", i.end_s}});
  }
  return out;
}

nlohmann::json SessionStatsJson(const SessionResult& s) {
  nlohmann::json streams = nlohmann::json::array();
  for (int r = 0; r < 2; ++r) {
    streams.push_back({{"samples", s.stream_stats[r].ticks},
                       {"dropped", s.stream_stats[r].dropped},
                       {"packets", s.packets[r].size()}});
  }
  return {{"targets", s.targets.size()},
          {"stationary_intervals", s.stationary.size()},
          {"closure_moving_mm", s.max_closure_moving_m * 1e3},
          {"closure_moving_mrad", s.max_closure_moving_rad * 1e3},
          {"closure_rest_mm", s.max_closure_rest_m * 1e3},
          {"closure_rest_mrad", s.max_closure_rest_rad * 1e3},
          {"max_hand_force_n", s.max_hand_force_n},
          {"simulated_time_s", s.sim_time_s},
          {"steps", s.steps},
          {"streams", streams}};
}

std::string TrajectoryCsv(const SessionResult& s) {
  std::string out = "t";
  const int dof = s.trajectory.empty() ? 6 : static_cast<int>(s.trajectory.front().q1.size());
  for (int r = 1; r <= 2; ++r) {
    for (int i = 0; i < dof; ++i) out += " r" + std::to_string(r) + "_q_" + std::to_string(i);
  }
  out += "\n";
  char buf[48];
  for (const TrajectorySample& x : s.trajectory) {
    std::snprintf(buf, sizeof(buf), "%.4f", x.t);
    out += buf;
    for (const Eigen::VectorXd* q : {&x.q1, &x.q2}) {
      for (int i = 0; i < q->size(); ++i) {
        std::snprintf(buf, sizeof(buf), " %.12f", (*q)[i]);
        out += buf;
      }
    }
    out += "\n";
  }
  return out;
}

}  // namespace

nlohmann::json SimStatsJson(const SimulationResult& r, bool with_wall_time) {
  const SessionResult* sessions[2] = {&r.calibration, &r.evaluation};
  double moving_m = 0, moving_rad = 0, rest_m = 0, rest_rad = 0, sim_time = 0;
  for (const SessionResult* s : sessions) {
    moving_m = std::max(moving_m, s->max_closure_moving_m);
    moving_rad = std::max(moving_rad, s->max_closure_moving_rad);
    rest_m = std::max(rest_m, s->max_closure_rest_m);
    rest_rad = std::max(rest_rad, s->max_closure_rest_rad);
    sim_time += s->sim_time_s;
  }
  nlohmann::json j = {{"closure_moving_mm", moving_m * 1e3},
                      {"closure_moving_mrad", moving_rad * 1e3},
                      {"closure_rest_mm", rest_m * 1e3},
                      {"closure_rest_mrad", rest_rad * 1e3},
                      {"simulated_time_s", sim_time},
                      {"steps", r.steps},
                      {"calibration", SessionStatsJson(r.calibration)},
                      {"evaluation", SessionStatsJson(r.evaluation)}};
  if (with_wall_time) {
    j["wall_time_s"] = r.wall_time_s;
    j["cpu_time_s"] = r.cpu_time_s;
    j["planning_wall_s"] = r.planning_wall_s;
    j["stepping_wall_s"] = r.stepping_wall_s;
    j["steps_per_s"] =
        r.stepping_wall_s > 0 ? static_cast<double>(r.steps) / r.stepping_wall_s : 0.0;
  }
  return j;
}

nlohmann::json TruthJson(const SimulationResult& r) {
  return {{"scenario", r.scenario.name},
          {"seed", r.scenario.seed},
          {"T_M1_M2", PoseToJson(r.T_M1_M2)},
          {"T_E1_E2", PoseToJson(r.T_E1_E2)},
          {"T_W_M1", PoseToJson(r.scenario.robots[0].T_W_M)},
          {"T_W_M2", PoseToJson(r.scenario.robots[1].T_W_M)},
          {"dh_deviations", {{"robot1", DeltasJson(r.true_deltas[0])},
                             {"robot2", DeltasJson(r.true_deltas[1])}}},
          {"stationary_intervals", {{"calibration", IntervalsJson(r.calibration)},
                                    {"evaluation", IntervalsJson(r.evaluation)}}},
          {"sim", SimStatsJson(r, false)}};
}

std::string LogPath(const std::string& dir, const std::string& session, int robot) {
  return (std::filesystem::path(dir) / (session + "_robot" + std::to_string(robot + 1) + ".csv"))
      .string();
}

void WriteSimulationOutputs(const SimulationResult& r, const std::string& dir) {
  CreateOutputDirectory(dir);
  const std::filesystem::path d(dir);
  // All or nothing: a full disk leaves no set of logs without its truth.
  std::vector<std::pair<std::string, std::string>> files;
  for (int robot = 0; robot < 2; ++robot) {
    files.emplace_back(LogPath(dir, "calib", robot), RtdeCsv(r.calibration.packets[robot]));
    files.emplace_back(LogPath(dir, "eval", robot), RtdeCsv(r.evaluation.packets[robot]));
  }
  files.emplace_back((d / "truth.json").string(), TruthJson(r).dump(2) + "\n");
  files.emplace_back((d / "true_joints_calib.csv").string(), TrajectoryCsv(r.calibration));
  files.emplace_back((d / "true_joints_eval.csv").string(), TrajectoryCsv(r.evaluation));
  files.emplace_back((d / "scenario.yaml").string(), ScenarioToYaml(r.scenario, r.true_deltas));
  files.emplace_back((d / "scene.xml").string(), r.mjcf);
  WriteFilesAtomic(files);
}

}  // namespace kinecal::sim
