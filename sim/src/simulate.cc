#include "kinecal/sim/simulate.h"

#include <chrono>
#include <ctime>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "kinecal/input_error.h"
#include "kinecal/sim/reach.h"
#include "kinecal/sim/scene.h"

namespace kinecal::sim {
namespace {

// A released pair counts as at rest once every joint moves slower than this.
constexpr double kRestSpeed_rad_s = 2e-3;
// Sample times within this of a step boundary belong to that step (floating-point slack).
constexpr double kTimeEps = 1e-9;
const char* const kPrefixes[2] = {"r1_", "r2_"};

SceneRobot MakeSceneRobot(const Scenario& s, int i, const RobotModel& model, double coupler_mass) {
  const RobotSpec& r = s.robots[i];
  SceneRobot out{kPrefixes[i], model, r.urdf_path, r.T_W_M, r.damping, r.frictionloss,
                 r.armature, coupler_mass, s.coupler.part_length_m[i], s.coupler.radius_m};
  return out;
}

void CheckJointParams(const RobotSpec& r, int dof, int i) {
  if (static_cast<int>(r.damping.size()) != dof || static_cast<int>(r.frictionloss.size()) != dof ||
      static_cast<int>(r.armature.size()) != dof || r.q_seed.size() != dof) {
    throw std::invalid_argument("robot " + std::to_string(i + 1) + ": joint parameters need " +
                                std::to_string(dof) + " values");
  }
}

}  // namespace

const char* StatusName(SimStatus status) {
  switch (status) {
    case SimStatus::kOk: return "ok";
    case SimStatus::kPlanningFailed: return "planning_failed";
    case SimStatus::kDiverged: return "diverged";
  }
  return "invalid";  // not an enumerator (every one is named above; -Wswitch checks)
}

PlanningCell MakePlanningCell(const Cell& cell, const Scenario& s) {
  return PlanningCell{{&cell.truth[0], &cell.truth[1]},
                      {s.robots[0].T_W_M, s.robots[1].T_W_M},
                      s.coupler.T_E1_E2,
                      cell.sim.get()};
}

DhDeltas TrueDeltas(const Scenario& scenario, int robot, int dof) {
  const DeviationSpec& spec = scenario.robots[robot].deviations;
  if (!spec.explicit_deltas.empty()) return spec.explicit_deltas;
  if (spec.sigma_length_m <= 0.0 && spec.sigma_angle_rad <= 0.0) return {};
  Rng rng(scenario.seed, "deviations/robot" + std::to_string(robot + 1));
  DhDeltas d;
  for (int j = 0; j < dof; ++j) {
    d.delta_theta.push_back(rng.Normal(0.0, spec.sigma_angle_rad));
    d.delta_a.push_back(rng.Normal(0.0, spec.sigma_length_m));
    d.delta_d.push_back(rng.Normal(0.0, spec.sigma_length_m));
    d.delta_alpha.push_back(rng.Normal(0.0, spec.sigma_angle_rad));
  }
  return d;
}

CellModels DescribeCell(const Scenario& s) {
  CellModels cell;
  std::array<SceneRobot, 2> scene_robots;
  for (int i = 0; i < 2; ++i) {
    cell.nominal[i] = RobotModel::FromUrdfFile(s.robots[i].urdf_path);
    CheckJointParams(s.robots[i], cell.nominal[i].dof(), i);
    cell.true_deltas[i] = TrueDeltas(s, i, cell.nominal[i].dof());
    cell.truth[i] = cell.true_deltas[i].empty() ? cell.nominal[i]
                                                : cell.nominal[i].WithDhDeltas(cell.true_deltas[i]);
    scene_robots[i] = MakeSceneRobot(s, i, cell.truth[i], s.coupler.mass_kg[i]);
  }
  cell.mjcf = BuildPairMjcf(scene_robots, s.coupler.T_E1_E2, s.physics);
  return cell;
}

Cell BuildCell(const Scenario& s) {
  Cell cell;
  static_cast<CellModels&>(cell) = DescribeCell(s);
  cell.sim = std::make_unique<PairSimulator>(cell.mjcf, s.coupler.T_E1_E2);
  for (int i = 0; i < 2; ++i) {
    // The controller: nominal kinematics and inertias, its configured payload, gravity in its
    // base frame.
    const double payload = s.coupler.mass_kg[i] + s.robots[i].payload_error_kg;
    SceneRobot c = MakeSceneRobot(s, i, cell.nominal[i], std::max(0.0, payload));
    const Eigen::Vector3d g_M =
        s.robots[i].T_W_M.rotation().transpose() * Eigen::Vector3d(0, 0, -s.physics.gravity_m_s2);
    cell.controllers[i] = std::make_unique<GravityController>(BuildControllerMjcf(c, g_M));
  }
  cell.grip_E1 = Eigen::Vector3d(0, 0, s.coupler.part_length_m[0]);
  // Home: both arms from their seeds, robot 2 closing the chain through the true coupler.
  const PlanningCell planning = MakePlanningCell(cell, s);
  cell.home.T_W_E1 = s.op.T_W_E1_home;
  if (!SolvePair(planning, s.op.T_W_E1_home, s.robots[0].q_seed, s.robots[1].q_seed, &cell.home.q1,
                 &cell.home.q2)) {
    throw InputError(s.source, 0, "operator.home",
                     "operator.home is not reachable by both robots from their q_seed_deg");
  }
  cell.sim->Reset(cell.home.q1, cell.home.q2);
  return cell;
}

bool RunSession(Cell& cell, const Scenario& s, const std::vector<PlannedTarget>& targets,
                const std::string& name, const SimulateOptions& options, SessionResult* out,
                std::string* message) {
  PairSimulator& sim = *cell.sim;
  const OperatorSpec& op = s.op;
  out->name = name;
  out->targets = targets;
  sim.Reset(cell.home.q1, cell.home.q2);
  const double dt = sim.timestep();
  std::array<EncoderStream, 2> streams{
      EncoderStream(s.robots[0].sampling, sim.dof(0), Rng(s.seed, "sampling/" + name + "/robot1")),
      EncoderStream(s.robots[1].sampling, sim.dof(1), Rng(s.seed, "sampling/" + name + "/robot2"))};
  std::array<Eigen::VectorXd, 2> q_prev{cell.home.q1, cell.home.q2};
  std::array<Eigen::VectorXd, 2> q_now = q_prev;
  for (int r = 0; r < 2; ++r) sim.SetJointTorques(r, cell.controllers[r]->Torque(q_now[r]));
  const long traj_every = std::max(1L, std::lround(1.0 / (options.trajectory_rate_hz * dt)));
  const bool frames = options.on_frame && options.frame_rate_hz > 0.0;
  const long frame_every = frames ? std::max(1L, std::lround(1.0 / (options.frame_rate_hz * dt))) : 0;
  int current_target = 0;
  auto notify = [&](const SessionObserver& observer, int pose) {
    const Eigen::VectorXd q1 = sim.q(0), q2 = sim.q(1);
    observer(SessionState{&name, pose, sim.time(), &q1, &q2});
  };
  if (frames) notify(options.on_frame, current_target);

  auto fail = [&](const std::string& what) {
    std::ostringstream msg;
    msg << name << " session, t = " << sim.time() << " s: " << what;
    *message = msg.str();
    return false;
  };

  // One physics step with controllers, sampling and bookkeeping. moving: closure counts as
  // "while guiding"; at_rest: counts as "at rest".
  auto advance = [&](bool moving, bool at_rest) -> bool {
    const double t_end = sim.time() + dt;
    const bool due = streams[0].next_sample_time() <= t_end + kTimeEps ||
                     streams[1].next_sample_time() <= t_end + kTimeEps;
    if (due) {
      q_prev[0] = sim.q(0);
      q_prev[1] = sim.q(1);
    }
    const double t0 = sim.time();
    const StepStatus st = sim.Step();
    if (!st.ok) return fail(st.message);
    const ClosureError c = sim.Closure();
    if (moving) {
      out->max_closure_moving_m = std::max(out->max_closure_moving_m, c.translation_m);
      out->max_closure_moving_rad = std::max(out->max_closure_moving_rad, c.rotation_rad);
    }
    if (at_rest) {
      out->max_closure_rest_m = std::max(out->max_closure_rest_m, c.translation_m);
      out->max_closure_rest_rad = std::max(out->max_closure_rest_rad, c.rotation_rad);
    }
    if (c.translation_m > s.physics.max_closure_error_m ||
        c.rotation_rad > s.physics.max_closure_error_rad) {
      std::ostringstream what;
      what << "closure error " << c.translation_m * 1e3 << " mm / " << c.rotation_rad * 1e3
           << " mrad exceeds the bound (" << s.physics.max_closure_error_m * 1e3 << " mm / "
           << s.physics.max_closure_error_rad * 1e3 << " mrad)";
      return fail(what.str());
    }
    if (due) {
      for (int r = 0; r < 2; ++r) {
        q_now[r] = sim.q(r);
        while (streams[r].next_sample_time() <= sim.time() + kTimeEps) {
          const double alpha = std::clamp((streams[r].next_sample_time() - t0) / dt, 0.0, 1.0);
          const Eigen::VectorXd q = q_prev[r] + alpha * (q_now[r] - q_prev[r]);
          streams[r].Sample(q);
          // The controller updates its gravity torque on the same tick (zero-order hold).
          sim.SetJointTorques(r, cell.controllers[r]->Torque(q));
        }
      }
    }
    if (options.record_trajectory && sim.steps() % traj_every == 0) {
      out->trajectory.push_back({sim.time(), sim.q(0), sim.q(1)});
    }
    if (frames && sim.steps() % frame_every == 0) notify(options.on_frame, current_target);
    return true;
  };

  const long move_steps = std::lround((op.move_s + op.hold_s) / dt);
  const long dwell_steps = std::lround(op.dwell_s / dt);
  for (std::size_t n = 0; n < targets.size(); ++n) {
    current_target = static_cast<int>(n);
    const Pose T_start = sim.T_W_E(0);
    const PosePath path(T_start, targets[n].T_W_E1, op.move_s);
    const double t_move = sim.time();
    for (long k = 0; k < move_steps; ++k) {
      Eigen::Vector3d v_des, w_des, v, w;
      const Frame desired = path.FrameAt(sim.time() - t_move, cell.grip_E1, &v_des, &w_des);
      Frame now;
      sim.FlangeFrame(0, &now.R, &now.p);
      const Eigen::Vector3d p_grip = now.R * cell.grip_E1 + now.p;
      sim.FlangeVelocity(p_grip, &v, &w);
      const HandWrench h = ComputeHandWrench(op, desired, v_des, w_des, now, v, w, cell.grip_E1);
      out->max_hand_force_n = std::max(out->max_hand_force_n, h.force_W.norm());
      sim.SetHandWrench(h.force_W, h.torque_W, p_grip);
      if (!advance(true, false)) return false;
    }
    sim.ClearHandWrench();
    StationaryInterval interval{static_cast<int>(n), -1.0, 0.0};
    for (long k = 0; k < dwell_steps; ++k) {
      const bool at_rest = interval.start_s >= 0.0;
      if (!advance(false, at_rest)) return false;
      if (!at_rest && sim.qvel(0).cwiseAbs().maxCoeff() < kRestSpeed_rad_s &&
          sim.qvel(1).cwiseAbs().maxCoeff() < kRestSpeed_rad_s) {
        interval.start_s = sim.time();
      }
    }
    interval.end_s = sim.time();
    if (interval.start_s >= 0.0) {
      out->stationary.push_back(interval);
      if (options.on_stationary) notify(options.on_stationary, current_target);
    }
  }
  for (int r = 0; r < 2; ++r) {
    out->packets[r] = streams[r].packets();
    out->stream_stats[r] = streams[r].stats();
  }
  out->sim_time_s = sim.time();
  out->steps = sim.steps();
  return true;
}

PlanResult PlanScenarioSession(const Cell& cell, const Scenario& scenario,
                               const std::string& session) {
  const SessionSpec* spec = session == "calibration"  ? &scenario.op.calibration
                            : session == "evaluation" ? &scenario.op.evaluation
                                                      : nullptr;
  if (spec == nullptr) {
    throw std::invalid_argument("unknown session '" + session +
                                "' (use calibration or evaluation)");
  }
  Rng rng(scenario.seed, "targets/" + session);
  return PlanSession(MakePlanningCell(cell, scenario), scenario.op, *spec, cell.home, rng);
}

SimulationResult Simulate(const Scenario& scenario, const SimulateOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  SimulationResult result;
  result.scenario = scenario;
  Cell cell = BuildCell(scenario);
  result.true_deltas = cell.true_deltas;
  result.mjcf = cell.mjcf;
  result.T_M1_M2 = scenario.robots[0].T_W_M.inverse() * scenario.robots[1].T_W_M;
  result.T_E1_E2 = scenario.coupler.T_E1_E2;
  struct Job {
    const char* name;
    SessionResult* out;
  };
  const Job jobs[2] = {{"calibration", &result.calibration}, {"evaluation", &result.evaluation}};
  for (const Job& job : jobs) {
    const auto plan_start = std::chrono::steady_clock::now();
    const PlanResult plan = PlanScenarioSession(cell, scenario, job.name);
    const auto run_start = std::chrono::steady_clock::now();
    result.planning_wall_s += std::chrono::duration<double>(run_start - plan_start).count();
    if (!plan.ok) {
      result.status = SimStatus::kPlanningFailed;
      result.message = std::string(job.name) + " session: " + plan.message;
      return result;
    }
    std::string message;
    if (!RunSession(cell, scenario, plan.targets, job.name, options, job.out, &message)) {
      result.status = SimStatus::kDiverged;
      result.message = message;
      return result;
    }
    result.stepping_wall_s +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();
    result.steps += job.out->steps;
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.cpu_time_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  return result;
}

}  // namespace kinecal::sim
