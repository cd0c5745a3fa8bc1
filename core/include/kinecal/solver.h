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
/// Every method's CLI name, in AllMethods() order, joined by ", " (for messages).
std::string MethodNames();
/// Parses a CLI name; throws InputError(source, 0, "", "unknown method 'x' (one of …)") if
/// unknown (`source` names where it came from: "--method", a Python argument).
Method MethodFromName(const std::string& name, const std::string& source);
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
  /// A solution whose T_M1_M2 or T_E1_E2 translates farther than this [m] is implausible (no
  /// cell is a thousand kilometres wide; overflowing inputs end here) and is not reported ok.
  double max_translation_m = 1e6;

  // kRefined: Levenberg-Marquardt (kinecal/levenberg_marquardt.h). The parameters are the
  // twists of right perturbations of T_M1_M2 and T_E1_E2 [m, rad]; the cost is half the sum of
  // squared closure residuals [m^2 + rad^2].

  /// Iterations (Jacobian evaluations) before giving up with kMaxIterations.
  int max_iterations = 50;
  /// Converged when an accepted step is shorter than this [m, rad]: far below any calibration's
  /// accuracy (1e-12 m is a hundredth of an atom) and above round-off of poses of ~1 m.
  double step_tolerance = 1e-12;
  /// Converged when an accepted step lowers the cost by no more than this fraction of it: 1e-16
  /// is below double's epsilon (2.2e-16), so such a decrease is round-off.
  double function_tolerance = 1e-16;
  /// Damping of the first iteration. The diagonal of J^T J is scaled by (1 + lambda) (Marquardt
  /// 1963), so lambda is unitless; 1e-6 starts as nearly Gauss-Newton, which converges in a few
  /// steps from the closed-form start.
  double initial_damping = 1e-6;
  /// An accepted step divides lambda by damping_factor, a rejected one multiplies it.
  double damping_factor = 10.0;
  /// Lambda never falls below this, so that after a run of accepted steps a rejected one needs
  /// only a few increases to take effect.
  double min_damping = 1e-12;
  /// Damping increases tried in one iteration: 20 raise lambda by damping_factor^20 = 1e20,
  /// which shrinks the step to round-off; if none of them lowers the cost the loop stops.
  int max_damping_tries = 20;
  /// When no damped step lowers the cost, the point counts as a minimum (kConverged) if the
  /// decrease the Gauss-Newton model predicts, g^T (J^T J)^-1 g with g = J^T r, is at most this
  /// fraction of r^T r (at a true minimum only the Jacobian's round-off, ~1e-16, is left), or if
  /// r^T r is round-off itself (below). Otherwise the loop made no progress (kNoProgress).
  double max_predicted_decrease = 1e-10;
  /// Closure residuals of a cell-sized problem (poses of ~1 m, products of a few of them) carry
  /// round-off of ~1e-15 [m, rad]; a cost no larger than that of residuals this size in every
  /// entry is zero within round-off.
  double residual_roundoff = 1e-14;
};

/// kNotConverged: kRefined stopped away from a minimum (summary.termination says why:
/// kMaxIterations or kNoProgress); its poses are the last iterate, not an answer.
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

/// Why a solve ended (Ceres' TerminationType, for this problem).
enum class Termination {
  kNotSolved,      ///< Solve was not called (e.g. the pipeline found too few poses).
  kDegenerate,     ///< the data, a system built from them, or the answer are degenerate
                   ///< (status kDegenerate): nothing usable was computed.
  kClosedForm,     ///< a linear method's answer (no iterations).
  kConverged,      ///< kRefined: the step or the relative cost decrease fell below tolerance,
                   ///< or no damped step lowered the cost at a minimum (gradient ~0).
  kNoProgress,     ///< kRefined: no damped step lowered the cost, and the point is no minimum
                   ///< (status kNotConverged).
  kMaxIterations,  ///< kRefined: max_iterations reached (status kNotConverged).
};
std::string TerminationName(Termination t);

/// What a solve did (Ceres' Solver::Summary). Costs are half the sum of squared closure
/// residuals, translation in m and rotation in rad (the cost kRefined minimises).
struct SolveSummary {
  Method method = Method::kParkMartin;
  Termination termination = Termination::kNotSolved;
  /// Why it stopped, e.g. "step 3.1e-14 below step_tolerance 1e-12".
  std::string termination_message = "Solve was not called";
  int iterations = 0;  ///< Levenberg-Marquardt iterations; 0 for the closed forms.
  /// The cost at the start (kRefined: Shah's answer) and at the answer (equal for the closed
  /// forms); -1 when there is no answer (kNotSolved, kDegenerate), as in Ceres.
  double initial_cost = -1, final_cost = -1;
  /// kRefined: max-norm of the gradient J^T r at the last Jacobian evaluated (the start of the
  /// last iteration); -1 for the closed forms and when there is no answer.
  double gradient_max_norm = -1;
  /// Linear methods that project a 3x3 block onto SO(3) (andreff, shah, li, refined's start):
  /// the largest Frobenius distance |M - R| between the block, scaled to det M = 1, and the
  /// rotation R it was projected onto. ~1e-15 for consistent data; a large value (say > 0.1)
  /// means the linear solution was far from a rotation: the data do not fit the model. 0 for
  /// methods that build rotations directly.
  double so3_projection_distance = 0;
  double wall_time_s = 0;  ///< Solve's wall time (std::chrono::steady_clock) [s]
  /// One line, like Ceres' BriefReport: method, termination, iterations, costs, time.
  std::string BriefReport() const;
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
  SolveSummary summary;
  bool ok() const { return status == SolveStatus::kOk; }
};

/// Solves for T_M1_M2 and T_E1_E2. Never returns a silent identity or NaN: degenerate data gives
/// status kDegenerate with a message saying what is missing, and so does an answer that fails
/// ImplausibleSolutionReason (whatever the method). result.summary says how the solve ended.
/// All-pairs methods take O(n^2) time and O(n) memory.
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
