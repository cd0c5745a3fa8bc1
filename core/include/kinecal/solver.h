// Solvers for the coupled-robot calibration problem
//
//   T_M1_E1[n] * T_E1_E2 = T_M1_M2 * T_M2_E2[n],   n = 0 .. N-1
//
// with both X = T_M1_M2 (base of robot 2 in base of robot 1) and Y = T_E1_E2 (the coupler:
// flange 2 in flange 1) unknown. AX=XB methods solve X from relative motions
// A = T_M1_E1[j] inverse(T_M1_E1[i]), B = T_M2_E2[j] inverse(T_M2_E2[i]) and then recover Y by
// averaging; AX=YB methods use the absolute poses directly.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "kinecal/se3.h"

namespace kinecal {

/// One synchronous sample: both flanges in their own robot's base frame.
struct PosePair {
  Pose T_M1_E1;
  Pose T_M2_E2;
};

enum class Method {
  kParkMartin,       ///< Gašpar et al. 2018, Eqs. 5-11: motions relative to sample 0
  kParkMartinPairs,  ///< Park & Martin 1994 closed form over all i<j motions
  kTsaiLenz,         ///< Tsai & Lenz 1989, all i<j motions
  kHoraud,           ///< Horaud & Dornaika 1995 (quaternion, linear), all i<j motions
  kAndreff,          ///< Andreff et al. 2001 (Kronecker, linear), all i<j motions
  kDaniilidis,       ///< Daniilidis 1999 (dual quaternion SVD), all i<j motions
  kShah,             ///< Shah 2013, AX=YB on absolute poses (Kronecker SVD)
  kLi,               ///< Li, Wang & Wu 2010, AX=YB on absolute poses (joint linear LSQ)
  kRefined,          ///< Shah initialisation + Levenberg-Marquardt on SE(3) over absolute poses
};

/// All methods, in a fixed order (for parameterised tests and the benchmark).
const std::vector<Method>& AllMethods();
/// The CLI name ("park-martin", ...).
std::string MethodName(Method m);
/// Parses a CLI name; returns false if unknown.
bool ParseMethod(const std::string& name, Method* m);
/// The default method: the most accurate one in tests/core/solver_test.cc.
Method DefaultMethod();

struct SolveOptions {
  /// Minimum number of samples.
  int min_samples = 3;
  /// Data are degenerate when the second-largest singular value of the (angle-weighted) rotation
  /// axes, relative to the largest, is below this (all rotations about one axis).
  double min_axis_spread = 1e-3;
  /// Largest relative rotation between samples must exceed this [rad] (too little rotation).
  double min_rotation_rad = 1e-3;
  /// kRefined: Levenberg-Marquardt iterations and convergence threshold on the step norm.
  int max_iterations = 50;
  double step_tolerance = 1e-12;
  /// A solution whose T_M1_M2 or T_E1_E2 translates farther than this [m] is implausible (no
  /// cell is a thousand kilometres wide; overflowing inputs end here) and is not reported ok.
  double max_translation_m = 1e6;
};

enum class SolveStatus { kOk, kDegenerate, kNotConverged };
std::string StatusName(SolveStatus s);

/// Residual of one sample: the closure error inverse(T_M1_E1 Y) * (X T_M2_E2).
struct SampleResidual {
  double rotation_deg;
  double translation_mm;
};

struct Residuals {
  std::vector<SampleResidual> samples;
  double rotation_rms_deg = 0, rotation_max_deg = 0;
  double translation_rms_mm = 0, translation_max_mm = 0;
};

struct SolveResult {
  Method method = Method::kParkMartin;
  SolveStatus status = SolveStatus::kDegenerate;
  std::string message;
  Pose T_M1_M2;  ///< X. Meaningful only when status == kOk.
  Pose T_E1_E2;  ///< Y. Meaningful only when status == kOk.
  Residuals residuals;
  /// Relative motions (AX=XB: n - 1 for park-martin, n(n-1)/2 for the all-pairs methods, which
  /// accumulate them one by one and never hold them) or samples (AX=YB) that entered the solve.
  std::int64_t motions_used = 0;
  bool ok() const { return status == SolveStatus::kOk; }
};

/// Solves for T_M1_M2 and T_E1_E2. Never returns a silent identity or NaN: degenerate data gives
/// status kDegenerate with a message saying what is missing, and so does an answer that fails
/// ImplausibleSolutionReason (whatever the method). All-pairs methods take O(n^2) time and O(n)
/// memory.
SolveResult Solve(const std::vector<PosePair>& pairs, Method method,
                  const SolveOptions& options = {});

/// Closure residuals of given X, Y on the pairs.
Residuals ComputeResiduals(const std::vector<PosePair>& pairs, const Pose& T_M1_M2,
                           const Pose& T_E1_E2);

/// Checks the data for degeneracy (a NaN or infinite coordinate, named by sample; too few
/// samples, too little rotation, all rotation axes parallel). Returns an empty string if the data
/// are usable, else the reason.
std::string DegeneracyReason(const std::vector<PosePair>& pairs, const SolveOptions& options);

/// Why a solution must not be reported ok: a NaN or infinite entry in T_M1_M2 or T_E1_E2, a
/// translation beyond options.max_translation_m, or closure residuals that are not finite. Empty
/// if it is plausible. Solve applies it to every method's answer.
std::string ImplausibleSolutionReason(const Pose& T_M1_M2, const Pose& T_E1_E2,
                                      const Residuals& residuals, const SolveOptions& options);

}  // namespace kinecal
