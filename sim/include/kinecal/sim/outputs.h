// Files of a simulated experiment (`kinecal simulate --out DIR`), all written atomically:
//   calib_robot1.csv, calib_robot2.csv, eval_robot1.csv, eval_robot2.csv  RTDE logs
//   truth.json                 T_M1_M2, T_E1_E2 (4x4 row-major, m), true DH deviations, true
//                              stationary intervals, closure errors, stream statistics
//   true_joints_calib.csv, true_joints_eval.csv   true joint trajectories of both robots
//   scenario.yaml              the resolved scenario (seed, explicit deviations) to repeat the run
//   scene.xml                  the generated MJCF
// Nothing in them depends on wall time, so the same scenario and seed give identical bytes.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "kinecal/sim/simulate.h"

namespace kinecal::sim {

/// The truth.json document.
nlohmann::json TruthJson(const SimulationResult& result);
/// Simulation statistics (closure errors, times, steps); with wall-time fields when asked.
nlohmann::json SimStatsJson(const SimulationResult& result, bool with_wall_time);
/// Writes every file above into `dir` (created if missing), all or none. Throws OutputError
/// (naming the path and the reason) if one cannot be written.
void WriteSimulationOutputs(const SimulationResult& result, const std::string& dir);

/// Names of the log files in an output directory.
std::string LogPath(const std::string& dir, const std::string& session, int robot);

}  // namespace kinecal::sim
