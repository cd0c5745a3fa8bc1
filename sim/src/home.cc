#include "kinecal/sim/home.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/LU>

#include "kinecal/sim/random.h"

namespace kinecal::sim {
namespace {

// Limits wider than this are drawn within [-pi, pi] (continuous joints, and UR's +-2 pi).
constexpr double kDrawHalfRange = M_PI;

// q_i moved by whole turns into [-pi, pi] when that stays within its limits (the same pose).
double Wrapped(double q, const JointInfo& j) {
  const double w = std::remainder(q, 2.0 * M_PI);
  return w >= j.lower && w <= j.upper ? w : q;
}

double Manipulability(const RobotModel& model, const Eigen::VectorXd& q) {
  const Eigen::MatrixXd J = model.Jacobian(q);
  return std::sqrt(std::max(0.0, (J * J.transpose()).determinant()));
}

}  // namespace

HomeSearchResult FindHomeConfiguration(const RobotModel& model, const Pose& T_root_tip,
                                       const HomeSearchOptions& options) {
  HomeSearchResult best;
  Rng rng(options.seed, "home search");
  const int dof = model.dof();
  for (int n = 0; n < options.seeds; ++n) {
    Eigen::VectorXd seed(dof);
    for (int i = 0; i < dof; ++i) {
      const JointInfo& j = model.joints()[i];
      seed[i] = rng.Uniform(std::max(j.lower, -kDrawHalfRange), std::min(j.upper, kDrawHalfRange));
    }
    const IkResult ik = SolveIk(model, T_root_tip, seed);
    if (!ik.converged) continue;
    ++best.converged;
    Eigen::VectorXd q = ik.q;
    for (int i = 0; i < dof; ++i) q[i] = Wrapped(q[i], model.joints()[i]);
    if (!WithinLimits(model, q, options.limit_margin_rad)) continue;
    ++best.within_limits;
    const double sigma = MinSingularValue(model, q);
    if (sigma < options.min_singular_value) continue;
    ++best.regular;
    const double w = Manipulability(model, q);
    if (!best.ok || w > best.manipulability) {
      best.ok = true;
      best.q = q;
      best.manipulability = w;
      best.min_singular_value = sigma;
    }
  }
  if (best.ok) return best;
  std::ostringstream m;
  m << "of " << options.seeds << " IK starts ";
  if (best.converged == 0) {
    m << "none reached the flange pose (" << T_root_tip.translation().norm()
      << " m from the base): out of reach, or the orientation cannot be had there";
  } else if (best.within_limits == 0) {
    m << best.converged << " reached the flange pose, none within the joint limits with a margin of "
      << options.limit_margin_rad << " rad";
  } else {
    m << best.within_limits << " reached it within the joint limits, all near a singular "
      << "configuration (smallest singular value below " << options.min_singular_value << ")";
  }
  best.message = m.str();
  return best;
}

}  // namespace kinecal::sim
