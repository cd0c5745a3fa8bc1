// Which pose to visit next: the candidate that most reduces a calibration's predicted
// uncertainty (kinecal/uncertainty.h), for `kinecal advise`, `kinecal calibrate --follow` and the
// simulated operator's `operator.strategy: advised`.
//
// The criterion is E-optimal on what the target is about: the candidate minimising, after it is
// added, the larger of (worst-direction std / target) for translation and rotation of T_M1_M2
// (rigid model) or of the observable relative flange pose (kinematic model). The information a
// candidate adds is its whitened closure Jacobian at the current estimate: no re-solve.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "kinecal/kinematic_calibration.h"
#include "kinecal/pose_clustering.h"
#include "kinecal/uncertainty.h"

namespace kinecal {

/// The best of given candidates (each a PoseSubset: joint angles and the samples it will be
/// averaged over). `estimate` is the linearisation point (an ok calibration, or a
/// PredictCalibration that may still be degenerate: while the poses so far do not determine
/// T_M1_M2, a weak prior of 1e-6 of the correction prior's information on T_M1_M2 and T_E1_E2
/// makes the scores finite).
struct CandidateChoice {
  int index = -1;                 ///< into candidates; -1 when there are none
  PredictedUncertainty before;    ///< with the poses so far
  PredictedUncertainty after;     ///< with the chosen candidate added
  std::vector<double> ratios;     ///< every candidate's TargetRatio after adding it
};
CandidateChoice ChooseNextPose(const KinematicCalibrationResult& estimate,
                               const std::vector<PoseSubset>& poses,
                               const std::vector<PoseSubset>& candidates,
                               const KinematicCalibrationOptions& options,
                               const UncertaintyTarget& target);

struct NextPoseOptions {
  int candidates = 300;             ///< candidate coupler poses drawn
  std::uint64_t seed = 1;           ///< their draws
  /// Candidates: the coupler (flange 1) rotated by up to this about a random axis and moved by
  /// up to max_translation_m per axis from a pose already visited (chosen at random), so they
  /// stay in the region the operator has shown to be free and reachable.
  double max_rotation_rad = 0.6;
  double max_translation_m = 0.12;
  double joint_limit_margin_rad = 0.15;  ///< every joint this far inside its limits
  /// Smallest singular value of each arm's geometric Jacobian (m per rad and 1 mixed, as
  /// sim::MinSingularValue): keeps away from singular configurations.
  double min_singular_value = 0.05;
  /// Largest change of any joint from the last visited pose [rad]: no wrist flips on the way.
  double max_joint_step_rad = 1.5;
  int expected_samples = 100;       ///< samples the new pose will be averaged over
  UncertaintyTarget target;
  /// Optional extra check of a candidate (q1, q2), e.g. a collision test; true: allowed.
  std::function<bool(const Eigen::VectorXd&, const Eigen::VectorXd&)> feasible;
};

struct NextPoseAdvice {
  bool ok = false;
  std::string message;   ///< why there is no advice, or a note
  Pose T_M1_E1;          ///< the advised coupler (flange 1) pose in robot 1's base
  Eigen::VectorXd q1, q2;  ///< both robots' joint targets [rad]
  Pose T_M1_E1_from;     ///< the last visited pose, which the words start from
  PredictedUncertainty before, after;
  bool target_met_before = false, target_met_after = false;
  int candidates_drawn = 0, candidates_feasible = 0;
  std::string instruction;  ///< in an operator's words (DescribeMove)
};

/// The median of the poses' sample counts (what a next pose will likely be averaged over); 1
/// for no poses.
int MedianSamples(const std::vector<PoseSubset>& poses);

/// For estimate.model's target. Draws candidates around the visited poses, keeps the reachable ones (both arms' IK through
/// estimate's models and coupler, limits, singularity, step, options.feasible) and chooses one.
/// Collisions are only checked by options.feasible (core has no collision geometry).
NextPoseAdvice AdviseNextPose(const KinematicCalibrationResult& estimate,
                              const std::vector<PoseSubset>& poses,
                              const KinematicCalibrationOptions& kinematic,
                              const NextPoseOptions& options);

/// A move of the coupler from one flange-1 pose to another, in words an operator can follow:
/// the rotation about the coupler's own axes (the largest components, to the nearest degree or
/// 5 degrees), and the translation towards / away from robot 2 (horizontal direction from base
/// 1 to base 2), up / down (base 1's z), left / right (facing robot 2), to the nearest cm.
std::string DescribeMove(const Pose& T_M1_E1_from, const Pose& T_M1_E1_to, const Pose& T_M1_M2);

/// {ok, message, candidates {drawn, feasible}, and when ok: instruction, T_M1_E1, T_M1_E1_from,
/// q1_deg, q2_deg, before, after (each {ok, T_M1_M2_mm, T_M1_M2_deg, relative_mm,
/// relative_deg}), target_met_before, target_met_after}.
nlohmann::json ToJson(const NextPoseAdvice& advice);
nlohmann::json ToJson(const PredictedUncertainty& u);

}  // namespace kinecal
