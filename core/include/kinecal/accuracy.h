// How well a calibrated model predicts the truth (a simulator's, or an independent generator's):
// the figures the kinematic model is judged by (docs/kinematic-calibration.md).
//
// - consistency: on held-out coupled poses, how far FK1(q1)^-1 T_M1_M2 FK2(q2) is from the
//   model's own coupler T_E1_E2 (what Table 1's spread sees, and more);
// - accuracy: the relative flange pose FK1(q1)^-1 T_M1_M2 FK2(q2) over uncoupled configurations
//   against the true one, raw and after removing the two constant flange offsets that joint data
//   cannot observe (AlignFlangeOffsets);
// - the T_M1_M2 and T_E1_E2 errors, and each robot's forward kinematics against its truth.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "kinecal/pose_clustering.h"
#include "kinecal/robot_model.h"
#include "kinecal/se3.h"

namespace kinecal {

/// A cell: two robots' kinematics, robot 2's base in robot 1's, and the coupler.
struct CellModel {
  RobotModel robot1, robot2;
  Pose T_M1_M2, T_E1_E2;
};

struct JointPair {
  Eigen::VectorXd q1, q2;
};

struct AccuracyReport {
  int coupled_poses = 0, configurations = 0;
  double consistency_rms_mm = 0, consistency_rms_deg = 0;
  double raw_median_mm = 0, raw_p90_mm = 0, raw_median_deg = 0;
  double aligned_median_mm = 0, aligned_p90_mm = 0, aligned_median_deg = 0;
  double T_M1_M2_mm = 0, T_M1_M2_deg = 0, T_E1_E2_mm = 0, T_E1_E2_deg = 0;
  double fk_median_mm[2] = {0, 0}, fk_median_deg[2] = {0, 0};
};

/// `count` uncoupled configurations around the given poses: each robot's joints of a pose
/// picked at random, each moved by a uniform draw in [-spread, spread] rad, independently for
/// the two robots (seeded).
std::vector<JointPair> UncoupledConfigurations(const std::vector<PoseSubset>& around, int count,
                                               double spread_rad, std::uint64_t seed);

/// The model's figures against the truth. `coupled` are held-out coupled poses (their joint
/// angles as logged), `uncoupled` the configurations of the accuracy figures. Throws
/// std::invalid_argument if `uncoupled` is empty.
AccuracyReport MeasureAccuracy(const CellModel& model, const CellModel& truth,
                               const std::vector<PoseSubset>& coupled,
                               const std::vector<JointPair>& uncoupled);

nlohmann::json ToJson(const AccuracyReport& a);

}  // namespace kinecal
