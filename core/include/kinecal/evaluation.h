// Evaluation of a calibration on a held-out session (Gaspar et al. 2018, §3.2, Table 1): the
// coupler T_E1_E2 = inverse(T_M1_E1) * T_M1_M2 * T_M2_E2 computed for every evaluation pose, and
// the mean and standard deviation of its components.
#pragma once

#include <string>
#include <vector>

#include "kinecal/se3.h"
#include "kinecal/solver.h"

namespace kinecal {

/// The components of T_E1_E2 in the layout of the paper's Table 1: translation [mm] and
/// fixed-axis x-y-z rotation angles (R = Rz(rz) Ry(ry) Rx(rx), see RpyFromRotation) [deg].
struct CouplerComponents {
  double x_mm = 0, y_mm = 0, z_mm = 0;
  double rx_deg = 0, ry_deg = 0, rz_deg = 0;
};

struct CouplerStats {
  int samples = 0;
  /// Means; angles are circular means in (-180, 180].
  CouplerComponents mean;
  /// Sample standard deviations (divisor samples - 1); each angle is first unwrapped about its
  /// circular mean so that -179.95 and 179.95 deg count as 0.1 deg apart. Zero if samples < 2.
  CouplerComponents std;
  /// T_E1_E2 of each evaluation pose.
  std::vector<CouplerComponents> per_sample;
  /// Empty when samples >= 2; otherwise says why the statistics are not meaningful.
  std::string message;
  bool ok() const { return message.empty(); }
};

/// Computes T_E1_E2 = inverse(T_M1_E1) * T_M1_M2 * T_M2_E2 for every pair and its statistics.
CouplerStats EvaluateCoupler(const std::vector<PosePair>& eval_pairs, const Pose& T_M1_M2);

/// Mean and sample standard deviation of angles [rad], unwrapped about their circular mean.
/// The mean is returned in (-pi, pi]. Requires a non-empty list.
void CircularMeanStd(const std::vector<double>& angles_rad, double* mean_rad, double* std_rad);

}  // namespace kinecal
