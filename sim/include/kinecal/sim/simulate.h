// A whole simulated experiment: build the cell from a scenario, plan the operator's script, run
// the calibration and evaluation sessions, and collect the logs and the truth.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "kinecal/robot_model.h"
#include "kinecal/sim/gravity_controller.h"
#include "kinecal/sim/operator.h"
#include "kinecal/sim/pair_simulator.h"
#include "kinecal/sim/sampling.h"
#include "kinecal/sim/scenario.h"

namespace kinecal::sim {

/// What a scenario's cell is, without anything built from it: nominal and true robots and the
/// MJCF text of the true cell. Enough for a renderer; cheap (no MuJoCo model, no planning).
struct CellModels {
  std::array<RobotModel, 2> nominal;
  std::array<RobotModel, 2> truth;
  std::array<DhDeltas, 2> true_deltas;  ///< empty when the robot is exact
  std::string mjcf;
};

/// The cell built from a scenario: its models, the MuJoCo simulation of the true cell, each
/// controller's gravity model (nominal kinematics, configured payload) and the home
/// configuration that closes the chain at operator.home.
struct Cell : CellModels {
  std::unique_ptr<PairSimulator> sim;
  std::array<std::unique_ptr<GravityController>, 2> controllers;
  PlannedTarget home;
  Eigen::Vector3d grip_E1;              ///< where the hand holds the coupler, in E1
};

/// The planning view of a built cell (true models, bases, coupler, collision queries).
PlanningCell MakePlanningCell(const Cell& cell, const Scenario& scenario);

/// The models and MJCF text BuildCell would build the cell from (the same for the same
/// scenario). Throws InputError (bad models or joint parameters).
CellModels DescribeCell(const Scenario& scenario);

/// Builds the cell. Throws InputError (bad models, or operator.home not reachable from the
/// seeds) or SimError (MuJoCo refused the scene).
Cell BuildCell(const Scenario& scenario);

/// The DH deviations of robot i (0 or 1): explicit, or drawn from the seed.
DhDeltas TrueDeltas(const Scenario& scenario, int robot, int dof);

struct StationaryInterval {
  int target = 0;
  double start_s = 0.0, end_s = 0.0;  ///< simulated time: released and at rest, until moved on
};

struct TrajectorySample {
  double t = 0.0;
  Eigen::VectorXd q1, q2;
};

struct SessionResult {
  std::string name;  ///< "calibration" or "evaluation"
  std::vector<PlannedTarget> targets;
  std::array<std::vector<Packet>, 2> packets;
  std::array<StreamStats, 2> stream_stats;
  std::vector<StationaryInterval> stationary;
  std::vector<TrajectorySample> trajectory;  ///< true joint values at the trajectory rate
  double max_closure_moving_m = 0.0, max_closure_moving_rad = 0.0;
  double max_closure_rest_m = 0.0, max_closure_rest_rad = 0.0;
  double max_hand_force_n = 0.0;
  double sim_time_s = 0.0;
  long steps = 0;
};

enum class SimStatus { kOk, kPlanningFailed, kDiverged };

/// The status as the outputs write it ("ok", "planning_failed", "diverged").
const char* StatusName(SimStatus status);

struct SimulationResult {
  SimStatus status = SimStatus::kOk;
  std::string message;                ///< what went wrong, and when
  Scenario scenario;                  ///< as run (with the seed)
  std::array<DhDeltas, 2> true_deltas;
  Pose T_M1_M2;                       ///< truth: base of robot 2 in base of robot 1
  Pose T_E1_E2;                       ///< truth: the coupler
  SessionResult calibration, evaluation;
  double wall_time_s = 0.0;           ///< excluded from every file (not reproducible)
  double planning_wall_s = 0.0;       ///< of which planning the operator's targets
  double stepping_wall_s = 0.0;       ///< of which running the sessions
  double cpu_time_s = 0.0;            ///< process CPU time of the whole simulation (not in files)
  long steps = 0;
  std::string mjcf;
};

/// The true state of a running session, as handed to SimulateOptions' observers.
struct SessionState {
  const std::string* session = nullptr;  ///< "calibration" or "evaluation"
  int pose = 0;                          ///< index of the target being approached or held
  double t = 0.0;                        ///< simulated time [s] since the session started
  const Eigen::VectorXd* q1 = nullptr;   ///< true joint values of robot 1 [rad]
  const Eigen::VectorXd* q2 = nullptr;   ///< and of robot 2
};
/// Called synchronously from the stepping loop; it must not keep the pointers.
using SessionObserver = std::function<void(const SessionState&)>;

struct SimulateOptions {
  bool record_trajectory = true;
  double trajectory_rate_hz = 125.0;
  /// Called once per stationary pose, at the end of its dwell (released, at rest), with `pose`
  /// the target index. Empty: not called.
  SessionObserver on_stationary;
  /// Called every 1 / frame_rate_hz of simulated time (and at the session start), with `pose`
  /// the target being approached or held. Used for frame sequences of the motion.
  SessionObserver on_frame;
  double frame_rate_hz = 0.0;  ///< 0: on_frame is never called
};

/// Plans the targets of session `session` ("calibration" or "evaluation") of a built cell exactly
/// as Simulate does (same random stream), so that a caller can rerun part of a session. Throws
/// std::invalid_argument for another session name.
PlanResult PlanScenarioSession(const Cell& cell, const Scenario& scenario,
                               const std::string& session);

/// Runs both sessions. Problems of the run itself (planning, divergence) come back as status and
/// message; bad input throws InputError.
SimulationResult Simulate(const Scenario& scenario, const SimulateOptions& options = {});

/// Runs one session of a built cell from its home configuration through `targets`.
/// Returns false (with `message`) if the simulation diverged.
bool RunSession(Cell& cell, const Scenario& scenario, const std::vector<PlannedTarget>& targets,
                const std::string& name, const SimulateOptions& options, SessionResult* out,
                std::string* message);

}  // namespace kinecal::sim
