// How well a calibration is determined, in the units an operator thinks in, and whether that is
// enough: the predicted std of T_M1_M2 and of the relative flange pose from a calibration's
// covariance (kinecal/kinematic_calibration.h), for the notifier of `kinecal calibrate --follow`
// and the pose advice of kinecal/next_pose.h.
//
// Every std here is along the worst direction: sqrt of the largest eigenvalue of the 3 x 3
// translation (or rotation) block of a covariance, in mm (deg).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "kinecal/accuracy.h"
#include "kinecal/kinematic_calibration.h"
#include "kinecal/pose_clustering.h"

namespace kinecal {

/// The default target of "enough data" (docs/enough-data.md): the error bound (see
/// kErrorBoundFactor) 0.1 mm and 0.01 deg.
struct UncertaintyTarget {
  double mm = 0.1, deg = 0.01;
};

struct PredictedUncertainty {
  /// T_M1_M2's predicted std [mm], [deg] (the full covariance: for the kinematic model this
  /// includes what only the prior decides, e.g. robot 1's base corrections).
  double T_M1_M2_mm = 0, T_M1_M2_deg = 0;
  /// The largest predicted std of the relative flange pose FK1(q1)^-1 T_M1_M2 FK2(q2) over the
  /// given configurations [mm], [deg], with the directions the data cannot observe (information
  /// below 1% of the prior's: the flange offsets, the common scale, ...) removed: what the data
  /// determine. For the rigid model there are none to remove when T_M1_M2 is determined.
  double relative_mm = 0, relative_deg = 0;
  /// The largest predicted std of the relative flange pose at uncoupled configurations around
  /// the poses, after removing the two constant flange offsets (what kinecal::MeasureAccuracy's
  /// aligned figures measure against a truth), from the full covariance: what the prior
  /// decides counts. The kinematic model's target quantity.
  double aligned_mm = 0, aligned_deg = 0;
  bool ok = false;  ///< false: the estimate has no covariance (not solved, degenerate)
  /// The estimate's a-posteriori variance factor (chi^2 / dof of the whitened residuals; 1 for a
  /// prediction). Above kMaxVarianceFactor the residuals are more than twice what the noise
  /// model says: the model does not fit (e.g. the rigid model on arms with kinematic
  /// deviations, whose error does not average out), and the std above is not a bound on the
  /// error, so no target counts as met.
  double variance_factor = 1;
  bool model_fits() const;
};

/// See PredictedUncertainty::variance_factor.
constexpr double kMaxVarianceFactor = 4.0;

/// From the estimate's covariance (T_M1_M2) and its information at the estimate (the relative
/// pose), over `poses` (the relative pose is evaluated at their joint angles).
PredictedUncertainty SummarizeUncertainty(const KinematicCalibrationResult& estimate,
                                          const std::vector<PoseSubset>& poses,
                                          const KinematicCalibrationOptions& options = {});

/// Where the relative pose is predicted: the Jacobians (RelativePoseJacobian) at the coupled
/// poses, and, for the flange-aligned figures, the stacked Jacobians at uncoupled
/// configurations with the two constant flange offsets projected out (the offsets
/// AlignFlangeOffsets removes: C1^-1 T C2 moves T by [-Ad(T^-1) c1 + c2]).
struct PredictionGeometry {
  std::vector<Eigen::MatrixXd> relative;  ///< 6 x n per coupled pose
  Eigen::MatrixXd aligned;                ///< 6m x n: (I - P_offsets) J over m configurations
};
/// The geometry at `poses`, and at kAlignedConfigurations uncoupled configurations around them
/// (UncoupledConfigurations with spread 0.3 rad, seed 1: the accuracy figures' kind).
PredictionGeometry MakePredictionGeometry(const KinematicCalibrationResult& estimate,
                                          const std::vector<PoseSubset>& poses);
constexpr int kAlignedConfigurations = 30;

/// The same from an information matrix of the data (n x n, the covariance's order) and the
/// prior's diagonal information: covariance = variance_scale (F_data + diag(prior))^-1; the
/// relative poses through `geometry`. For "what if this pose were added" (F_data + rows^T rows)
/// without re-solving.
PredictedUncertainty SummarizeInformation(const KinematicCalibrationResult& estimate,
                                          const Eigen::MatrixXd& F_data,
                                          const Eigen::VectorXd& prior_information,
                                          double variance_scale, const PredictionGeometry& geometry,
                                          const KinematicCalibrationOptions& options = {});

/// The data's information at the estimate over `poses` (sum of ClosureInformationRows^T rows).
Eigen::MatrixXd DataInformation(const KinematicCalibrationResult& estimate,
                                const std::vector<PoseSubset>& poses,
                                const KinematicCalibrationOptions& options = {});

/// The target is a bound on the error, not on the std: met when kErrorBoundFactor x the
/// worst-direction std is at or below it. sqrt(chi^2_3(0.95)) = 2.7955: an error vector with that
/// covariance lies within the bound with probability >= 95% (exactly 95% when isotropic), so
/// that a "met" is right in at least 95% of the cases when the covariance is right.
constexpr double kErrorBoundFactor = 2.7955;

/// What `enough` means for a model (and never when !u.model_fits()): the rigid model's target
/// is T_M1_M2 (the paper's answer);
/// the kinematic model's is the flange-aligned relative pose at uncoupled configurations
/// (T_M1_M2 alone is only as good as the base prior). Both translation and rotation bounds must be at or below the target.
bool MeetsTarget(const PredictedUncertainty& u, CalibrationModel model, double target_mm,
                 double target_deg);
/// kErrorBoundFactor x the std over the target, the larger of translation and rotation (<= 1:
/// met; infinity when u is not ok).
double TargetRatio(const PredictedUncertainty& u, CalibrationModel model, double target_mm,
                   double target_deg);

/// "" when u.model_fits(); else " (the model does not fit: variance factor 3.1e+04 > 4; try
/// --model kinematic)", the reason no target will be met.
std::string MisfitNote(const PredictedUncertainty& u);

/// "T_M1_M2 0.0812 mm, 0.00731 deg; relative flange pose 0.0104 mm, 0.00122 deg; aligned
/// 0.0210 mm, 0.00190 deg".
std::string DescribeUncertainty(const PredictedUncertainty& u);

}  // namespace kinecal
