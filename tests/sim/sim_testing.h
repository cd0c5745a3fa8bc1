// Helpers for the sim tests: shipped scenarios, shortened for speed.
#pragma once

#include <string>

#include "kinecal/sim/random.h"
#include "kinecal/sim/scenario.h"
#include "kinecal_testing.h"

namespace kinecal::sim::testing {

inline std::string ScenarioPath(const std::string& name) {
  return kinecal::testing::SourcePath("scenarios/" + name + ".yaml");
}

/// A shipped scenario with fewer poses and shorter moves, so a test runs in a second or two.
inline Scenario ShortScenario(const std::string& name, int calib_poses = 5, int eval_poses = 4) {
  Scenario s = LoadScenario(ScenarioPath(name));
  s.op.calibration.poses = calib_poses;
  s.op.evaluation.poses = eval_poses;
  s.op.calibration.targets.clear();
  s.op.evaluation.targets.clear();
  s.op.move_s = 0.8;
  s.op.hold_s = 0.15;
  s.op.dwell_s = 0.5;
  return s;
}

/// Joint values uniform in [-range, range] per joint.
inline Eigen::VectorXd RandomJoints(Rng& rng, double range, int dof = 6) {
  Eigen::VectorXd q(dof);
  for (int i = 0; i < dof; ++i) q[i] = rng.Uniform(-range, range);
  return q;
}

}  // namespace kinecal::sim::testing
