// Levenberg-Marquardt over a parameter block of fixed size N on a manifold, the loop behind
// Method::kRefined (there: right perturbations X Exp(dx), Y Exp(dy) of T_M1_M2 and T_E1_E2,
// N = 12). Generic so that its stopping rules can be tested on small problems.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "kinecal/solver.h"

namespace kinecal {

/// What one Levenberg-Marquardt run did. Costs are (1/2) r^T r.
struct LevenbergMarquardtReport {
  /// kConverged, kNoProgress, kMaxIterations, or kDegenerate (a step that is not finite: the
  /// damped normal matrix is singular).
  Termination termination = Termination::kMaxIterations;
  std::string message;  ///< why it stopped, with the numbers that decided it
  int iterations = 0;   ///< Jacobian evaluations
  double initial_cost = 0, final_cost = 0;
  double gradient_max_norm = 0;  ///< |J^T r|_inf at the last Jacobian
};

/// Minimises (1/2) |residual(state)|^2 from *state, which holds the best point found on return.
/// `residual(state) -> Eigen::VectorXd`, `jacobian(state) -> Eigen::MatrixXd` (rows as residual,
/// N columns, derivatives along delta), `plus(state, delta) -> State` (delta an N-vector). Uses
/// options' max_iterations, step_tolerance, function_tolerance, initial_damping,
/// damping_factor, min_damping, max_damping_tries, max_predicted_decrease and
/// residual_roundoff (kinecal/solver.h says what each is for).
template <int N, typename State, typename Residual, typename Jacobian, typename Plus>
LevenbergMarquardtReport LevenbergMarquardt(const Residual& residual, const Jacobian& jacobian,
                                            const Plus& plus, const SolveOptions& options,
                                            State* state) {
  // Keeps the relative decrease test free of 0 * x when the cost reaches exactly zero.
  constexpr double kTinyCost = 1e-300;
  using MatrixN = Eigen::Matrix<double, N, N>;
  using VectorN = Eigen::Matrix<double, N, 1>;
  LevenbergMarquardtReport report;
  Eigen::VectorXd r = residual(*state);
  double cost = r.squaredNorm();  // 2 x the reported cost: the loop compares r^T r
  report.initial_cost = report.final_cost = 0.5 * cost;
  double lambda = options.initial_damping;
  std::ostringstream why;
  for (int it = 0; it < options.max_iterations; ++it) {
    report.iterations = it + 1;
    const Eigen::MatrixXd J = jacobian(*state);
    const MatrixN H = J.transpose() * J;
    const VectorN g = J.transpose() * r;
    report.gradient_max_norm = g.cwiseAbs().maxCoeff();
    bool improved = false;
    for (int tries = 0; tries < options.max_damping_tries && !improved; ++tries) {
      MatrixN Hd = H;
      Hd.diagonal() *= (1.0 + lambda);
      const VectorN step = -Hd.ldlt().solve(g);
      if (!step.allFinite()) {
        report.termination = Termination::kDegenerate;
        report.message = "Levenberg-Marquardt normal matrix is singular";
        return report;
      }
      const State next = plus(*state, step);
      const Eigen::VectorXd rn = residual(next);
      const double cost_new = rn.squaredNorm();
      if (cost_new <= cost) {
        improved = true;
        *state = next;
        const double decrease = cost - cost_new;
        r = rn;
        cost = cost_new;
        report.final_cost = 0.5 * cost;
        lambda = std::max(lambda / options.damping_factor, options.min_damping);
        if (step.norm() < options.step_tolerance) {
          report.termination = Termination::kConverged;
          why << "step " << step.norm() << " below step_tolerance " << options.step_tolerance;
          report.message = why.str();
          return report;
        }
        if (decrease <= options.function_tolerance * std::max(cost, kTinyCost)) {
          report.termination = Termination::kConverged;
          why << "cost decrease " << decrease / std::max(cost, kTinyCost)
              << " (relative) below function_tolerance " << options.function_tolerance;
          report.message = why.str();
          return report;
        }
      } else {
        lambda *= options.damping_factor;
      }
    }
    if (!improved) {
      // Every damped step raised the cost. At a minimum that is round-off: the Gauss-Newton
      // model then predicts no decrease worth having (g^T H^-1 g = |J (J^T J)^-1 J^T r|^2, the
      // part of r that a step could remove), or the cost is round-off itself.
      const double predicted = g.dot(H.ldlt().solve(g));
      const double roundoff_cost =
          static_cast<double>(r.size()) * options.residual_roundoff * options.residual_roundoff;
      const bool at_minimum = std::isfinite(predicted) &&
                              (predicted <= options.max_predicted_decrease * cost ||
                               cost <= roundoff_cost);
      why << "no damped step of " << options.max_damping_tries
          << " lowered the cost; the Gauss-Newton model predicts a decrease of " << predicted
          << " in r^T r = " << cost;
      if (at_minimum) {
        report.termination = Termination::kConverged;
        why << ": at a minimum";
      } else {
        report.termination = Termination::kNoProgress;
        why << " (more than max_predicted_decrease " << options.max_predicted_decrease
            << " of it): not at a minimum";
      }
      report.message = why.str();
      return report;
    }
  }
  report.termination = Termination::kMaxIterations;
  why << "max_iterations " << options.max_iterations << " reached";
  report.message = why.str();
  return report;
}

}  // namespace kinecal
