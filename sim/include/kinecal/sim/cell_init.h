// `kinecal init`: a complete, commented scenario for a user's own cell from two URDFs and a
// placement — the home where both arms reach the coupled flanges comfortably (sim/home.h), the
// operator's ranges around it, and the defaults that agree (operator dwell vs the pipeline's
// minimum dwell), so that `kinecal run` accepts the file as it is.
#pragma once

#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "kinecal/se3.h"
#include "kinecal/sim/operator.h"

namespace kinecal::sim {

struct CellPlacement {
  std::string name = "cell";
  std::array<std::string, 2> urdf;            ///< each robot's URDF (as the file should name it)
  std::array<std::string, 2> urdf_resolved;   ///< the same, readable from here
  std::array<Pose, 2> T_W_M;                  ///< the bases in the world
  std::string coupler_file;                   ///< models/couplers/*.yaml (as the file names it)
  std::string coupler_file_resolved;
  /// Flange 2 in flange 1; empty: the coupler's two halves end to end along +z of E1, flange 2
  /// facing flange 1 (Rx(pi)).
  std::optional<Pose> T_E1_E2;
  int poses = 37;  ///< calibration poses (the evaluation session gets 21/37 of them, at least 4)
};

/// What InitScenario chose, and the scenario text.
struct CellInit {
  std::string yaml;
  Pose T_W_E1_home;
  Pose T_E1_E2;
  std::array<Eigen::VectorXd, 2> q_home;
  /// The operator's ranges written, as a fraction of the shipped scenarios' (35 deg, 0.12 m), and
  /// how the targets drawn with them around home fared (SurveyTargets).
  double range_scale = 1.0;
  TargetSurvey survey;
};

/// The operator's home: flange 1 between the bases, at a reachable height (tried from 0.5 m above
/// the bases' mean height, then lower and higher), its z axis pointing horizontally at robot 2's
/// base, rolled about that axis in quarter turns until both arms reach it (robot 2 through the
/// coupler) within their limits, away from singularities and without collisions between the
/// arms, the coupler and the floor. At each such home, targets are drawn as the operator would
/// (SurveyTargets) with the shipped scenarios' ranges, then 3/4 and 1/2 of them, and the first
/// ranges of which at least 60 % of the targets are reachable are written (failing that, the home
/// and ranges with the most reachable targets). Throws InputError("--base2", ...)
/// when no such pose exists, saying why for each arm (out of reach, joint limits, singular), and
/// InputError naming the file for an unreadable URDF or coupler.
CellInit InitScenario(const CellPlacement& placement);

}  // namespace kinecal::sim
