// The stopping rules of the Levenberg-Marquardt loop (kinecal/levenberg_marquardt.h) on small
// problems whose answer is known; its use for kRefined is tested in solver_test.cc.
#include "kinecal/levenberg_marquardt.h"

#include <gtest/gtest.h>

#include <limits>

namespace kinecal {
namespace {

using Vector2 = Eigen::Matrix<double, 2, 1>;

Vector2 Plus(const Vector2& x, const Vector2& delta) { return x + delta; }

// Rosenbrock as least squares: r = (10 (x1 - x0^2), 1 - x0), minimum 0 at (1, 1).
Eigen::VectorXd Rosenbrock(const Vector2& x) {
  Eigen::VectorXd r(2);
  r << 10.0 * (x(1) - x(0) * x(0)), 1.0 - x(0);
  return r;
}
Eigen::MatrixXd RosenbrockJacobian(const Vector2& x) {
  Eigen::MatrixXd J(2, 2);
  J << -20.0 * x(0), 10.0, -1.0, 0.0;
  return J;
}

TEST(LevenbergMarquardtTest, ConvergesOnRosenbrockAndReportsTheRun) {
  Vector2 x(-1.2, 1.0);
  const LevenbergMarquardtReport report =
      LevenbergMarquardt<2>(Rosenbrock, RosenbrockJacobian, Plus, SolveOptions{}, &x);
  EXPECT_EQ(report.termination, Termination::kConverged) << report.message;
  EXPECT_NEAR(x(0), 1.0, 1e-9);
  EXPECT_NEAR(x(1), 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(report.initial_cost, 0.5 * Rosenbrock(Vector2(-1.2, 1.0)).squaredNorm());
  EXPECT_LT(report.final_cost, 1e-20);
  EXPECT_GT(report.iterations, 1);
  EXPECT_LT(report.iterations, SolveOptions{}.max_iterations);
  EXPECT_FALSE(report.message.empty());
}

TEST(LevenbergMarquardtTest, MaxIterationsIsReported) {
  SolveOptions options;
  options.max_iterations = 2;
  Vector2 x(-1.2, 1.0);
  const LevenbergMarquardtReport report =
      LevenbergMarquardt<2>(Rosenbrock, RosenbrockJacobian, Plus, options, &x);
  EXPECT_EQ(report.termination, Termination::kMaxIterations) << report.message;
  EXPECT_EQ(report.iterations, 2);
  EXPECT_LE(report.final_cost, report.initial_cost);
}

// A Jacobian of the wrong sign: every damped step climbs, however small. The loop must stop
// and say it made no progress away from a minimum, not that it converged.
TEST(LevenbergMarquardtTest, NoDampedStepLoweringTheCostAwayFromAMinimumIsNoProgress) {
  auto wrong_jacobian = [](const Vector2& x) -> Eigen::MatrixXd {
    return -RosenbrockJacobian(x);
  };
  Vector2 x(-1.2, 1.0);
  const LevenbergMarquardtReport report =
      LevenbergMarquardt<2>(Rosenbrock, wrong_jacobian, Plus, SolveOptions{}, &x);
  EXPECT_EQ(report.termination, Termination::kNoProgress) << report.message;
  EXPECT_NE(report.message.find("not at a minimum"), std::string::npos) << report.message;
  EXPECT_EQ(report.iterations, 1);
  EXPECT_EQ(x, Vector2(-1.2, 1.0));  // no step was taken
  EXPECT_EQ(report.final_cost, report.initial_cost);
  EXPECT_GT(report.gradient_max_norm, 1.0);
}

// At a minimum with a residual floor (r = (x0 - 1, x1 - 2, 0.5)), evaluations after the first
// carry a jitter of 1e-9 on the constant entry, as round-off would: no step can lower the cost,
// but the model predicts no decrease worth having, so this is convergence.
TEST(LevenbergMarquardtTest, NoDampedStepLoweringTheCostAtAMinimumIsConvergence) {
  int evaluations = 0;
  auto jittered = [&evaluations](const Vector2& x) {
    Eigen::VectorXd r(3);
    r << x(0) - 1.0, x(1) - 2.0, 0.5 + (evaluations++ > 0 ? 1e-9 : 0.0);
    return r;
  };
  auto jacobian = [](const Vector2&) -> Eigen::MatrixXd {
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, 2);
    J(0, 0) = J(1, 1) = 1.0;
    return J;
  };
  Vector2 x(1.0 + 1e-9, 2.0);  // a step of 1e-9 would be kept (above step_tolerance)
  const LevenbergMarquardtReport report =
      LevenbergMarquardt<2>(jittered, jacobian, Plus, SolveOptions{}, &x);
  EXPECT_EQ(report.termination, Termination::kConverged) << report.message;
  EXPECT_NE(report.message.find("at a minimum"), std::string::npos) << report.message;
  EXPECT_EQ(report.message.find("not at a minimum"), std::string::npos) << report.message;
  EXPECT_EQ(report.iterations, 1);

  // The same stall far from the minimum is no progress.
  evaluations = 0;
  Vector2 far(3.0, -1.0);
  const LevenbergMarquardtReport stalled =
      LevenbergMarquardt<2>(jittered, [](const Vector2&) -> Eigen::MatrixXd {
        Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, 2);
        J(0, 0) = J(1, 1) = -1.0;  // wrong sign: every step climbs
        return J;
      }, Plus, SolveOptions{}, &far);
  EXPECT_EQ(stalled.termination, Termination::kNoProgress) << stalled.message;
}

// LDLT zeroes the inverse of zero pivots, so only a Jacobian that is not finite (a residual
// that overflowed) gives a step that is not finite.
TEST(LevenbergMarquardtTest, StepThatIsNotFiniteIsDegenerate) {
  auto nan_jacobian = [](const Vector2&) -> Eigen::MatrixXd {
    return Eigen::MatrixXd::Constant(2, 2, std::numeric_limits<double>::quiet_NaN());
  };
  Vector2 x(-1.2, 1.0);
  const LevenbergMarquardtReport report =
      LevenbergMarquardt<2>(Rosenbrock, nan_jacobian, Plus, SolveOptions{}, &x);
  EXPECT_EQ(report.termination, Termination::kDegenerate) << report.message;
  EXPECT_EQ(x, Vector2(-1.2, 1.0));
}

}  // namespace
}  // namespace kinecal
