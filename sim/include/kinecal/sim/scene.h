// MJCF text for the simulated cell, generated from the URDF-derived robot models (one source of
// truth for kinematics: core's RobotModel; mass and geometry: the same URDF files).
//
// Body names: "<prefix><link>" for every link of the chain, "<prefix>tool0" for the flange frame
// E_i, "<prefix>coupler" for the coupler half on that flange. Joint names: "<prefix><joint>".
// The weld "coupler_weld" ties r1 tool0 (E1) to r2 tool0 (E2) with relpose = T_E1_E2.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "kinecal/robot_model.h"
#include "kinecal/se3.h"
#include "kinecal/sim/scenario.h"

namespace kinecal::sim {

/// One robot as the scene builder sees it.
struct SceneRobot {
  std::string prefix;              ///< "r1_", "r2_"
  RobotModel model;                ///< kinematics of the bodies (the TRUE robot in the cell)
  std::string urdf_path;           ///< inertials and collision shapes
  Pose T_W_M;                      ///< base in the world
  std::vector<double> damping, frictionloss, armature;  ///< per joint
  double coupler_mass_kg = 0.0;    ///< the coupler half on this flange (0: none)
  double coupler_length_m = 0.0;   ///< along +z of the flange
  double coupler_radius_m = 0.0;
};

/// The two-robot cell: both arms, the coupler halves and the weld. Contacts are enabled in the
/// text (the simulator disables them for stepping and uses them for planning queries).
std::string BuildPairMjcf(const std::array<SceneRobot, 2>& robots, const Pose& T_E1_E2,
                          const PhysicsSpec& physics);

/// One robot alone with its base at the world origin and gravity expressed in its base frame:
/// the model a controller uses for gravity compensation. `robot.model` is then the controller's
/// (nominal) kinematics and coupler_mass_kg its configured payload.
std::string BuildControllerMjcf(const SceneRobot& robot, const Eigen::Vector3d& gravity_M);

}  // namespace kinecal::sim
