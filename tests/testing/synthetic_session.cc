#include "synthetic_session.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace kinecal::testing {
namespace {

// Configurations with a smaller Jacobian singular value are too close to a singularity.
constexpr double kMinSingularValue = 0.05;
constexpr int kMaxPoseAttempts = 100;
// Robot 2's closure at the end of a move must land on the dwell configuration within this [rad].
constexpr double kBranchTolerance = 1e-6;
constexpr int kTextPrecision = 12;

// Inverse kinematics from `seed`; false if it does not converge.
bool Closure(const RobotModel& robot, const Pose& T_base_flange, const Vector6d& seed,
             Vector6d* q) {
  const IkResult ik = SolveIk(robot, T_base_flange, seed);
  if (!ik.converged) return false;
  *q = ik.q;
  return true;
}

double MinimumJerk(double tau) { return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau)); }

// Robot 1's flange centre: this fraction of the way to robot 2's base, at this height [m].
constexpr double kCentreFraction = 0.45;
constexpr double kCentreHeight = 0.45;
// The RTDE target_q columns hold the measured angles rounded to this [rad].
constexpr double kCommandResolution = 1e-4;

// A centre pose for robot 1's flange: part of the way to robot 2, pointing at it.
Pose CentreFlangePose(const CoupledTruth& truth) {
  const Eigen::Vector3d towards = truth.T_M1_M2.translation();
  const Eigen::Vector3d z = Eigen::Vector3d(towards.x(), towards.y(), 0.0).normalized();
  const Eigen::Vector3d y = Eigen::Vector3d::UnitZ().cross(z);
  Eigen::Matrix3d R;
  R << y.cross(z), y, z;
  return Pose(R, Eigen::Vector3d(kCentreFraction * towards.x(), kCentreFraction * towards.y(),
                              kCentreHeight));
}

}  // namespace

SyntheticSession MakeSession(const RobotModel& r1, const RobotModel& r2, const CoupledTruth& truth,
                             const SessionSpec& spec) {
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Pose T_M1_E1_centre = CentreFlangePose(truth);
  const Pose T_M2_M1 = truth.T_M1_M2.inverse();

  // Seeds: elbow-up configurations found from a rough guess.
  Vector6d guess;
  guess << 0.0, -1.2, 1.8, -2.2, -1.57, 0.0;
  Vector6d seed1, seed2;
  if (!Closure(r1, T_M1_E1_centre, guess, &seed1) ||
      !Closure(r2, T_M2_M1 * T_M1_E1_centre * truth.T_E1_E2, guess, &seed2)) {
    throw std::runtime_error("MakeSession: the centre pose is not reachable");
  }

  SyntheticSession session;
  for (int k = 0; k < spec.distinct_poses; ++k) {
    bool found = false;
    for (int attempt = 0; attempt < kMaxPoseAttempts && !found; ++attempt) {
      const Eigen::Vector3d dp(unit(rng), unit(rng), unit(rng));
      Eigen::Vector3d dr(unit(rng), unit(rng), unit(rng));
      if (!spec.rotation_axis.isZero()) dr = spec.rotation_axis * dr.x();
      const Pose T_M1_E1 =
          Pose(T_M1_E1_centre.rotation() * ExpSO3(dr * spec.pose_spread_rad),
               T_M1_E1_centre.translation() + dp * spec.pose_spread_m);
      Vector6d q1, q2;
      if (!Closure(r1, T_M1_E1, seed1, &q1) ||
          !Closure(r2, T_M2_M1 * T_M1_E1 * truth.T_E1_E2, seed2, &q2)) {
        continue;
      }
      const Eigen::VectorXd s1 = r1.Jacobian(q1).jacobiSvd().singularValues();
      const Eigen::VectorXd s2 = r2.Jacobian(q2).jacobiSvd().singularValues();
      if (s1.minCoeff() < kMinSingularValue || s2.minCoeff() < kMinSingularValue) continue;
      session.dwell_q1.push_back(q1);
      session.dwell_q2.push_back(q2);
      found = true;
    }
    if (!found) throw std::runtime_error("MakeSession: no reachable pose found");
  }
  // Returns: after every distinct_poses / (returns + 1) poses, revisit pose r exactly.
  std::vector<std::size_t> order;
  const int stride = spec.distinct_poses / (spec.returns + 1);
  for (int k = 0, r = 0; k < spec.distinct_poses; ++k) {
    order.push_back(static_cast<std::size_t>(k));
    if (r < spec.returns && k + 1 == (r + 1) * stride) order.push_back(static_cast<std::size_t>(r++));
  }
  std::vector<Vector6d> distinct_q1 = session.dwell_q1, distinct_q2 = session.dwell_q2;
  session.dwell_q1.clear();
  session.dwell_q2.clear();
  for (std::size_t k : order) {
    session.dwell_q1.push_back(distinct_q1[k]);
    session.dwell_q2.push_back(distinct_q2[k]);
  }

  // Robot 2 during each move: closure solved at knots, warm-started along the move.
  const std::size_t dwells = session.dwell_q1.size();
  const int knots = std::max(2, static_cast<int>(std::ceil(spec.move_s / spec.knot_dt_s)) + 1);
  std::vector<std::vector<Vector6d>> move_q2(dwells > 0 ? dwells - 1 : 0);
  for (std::size_t m = 0; m + 1 < dwells; ++m) {
    Vector6d q2 = session.dwell_q2[m];
    for (int k = 0; k < knots; ++k) {
      const double s = MinimumJerk(static_cast<double>(k) / (knots - 1));
      const Vector6d q1 = session.dwell_q1[m] + s * (session.dwell_q1[m + 1] - session.dwell_q1[m]);
      if (!Closure(r2, T_M2_M1 * r1.Fk(q1) * truth.T_E1_E2, q2, &q2)) {
        throw std::runtime_error("MakeSession: closure failed during a move");
      }
      move_q2[m].push_back(q2);
    }
    if ((q2 - session.dwell_q2[m + 1]).norm() > kBranchTolerance) {
      throw std::runtime_error("MakeSession: robot 2 changed IK branch during a move");
    }
  }

  const double period = spec.dwell_s + spec.move_s;
  session.duration_s = static_cast<double>(dwells) * spec.dwell_s +
                       static_cast<double>(dwells - 1) * spec.move_s;
  // The true configurations at time t (clamped to the session).
  auto state = [&](double t, Vector6d* q1, Vector6d* q2) {
    t = std::clamp(t, 0.0, session.duration_s);
    const std::size_t m = std::min(dwells - 1, static_cast<std::size_t>(t / period));
    const double local = t - static_cast<double>(m) * period;
    if (local <= spec.dwell_s || m + 1 == dwells) {
      *q1 = session.dwell_q1[m];
      *q2 = session.dwell_q2[m];
      return;
    }
    const double tau = (local - spec.dwell_s) / spec.move_s;
    *q1 = session.dwell_q1[m] + MinimumJerk(tau) * (session.dwell_q1[m + 1] - session.dwell_q1[m]);
    const double x = tau * (knots - 1);
    const int k = std::min(knots - 2, static_cast<int>(x));
    const double f = x - k;
    *q2 = (1.0 - f) * move_q2[m][k] + f * move_q2[m][k + 1];
  };

  std::normal_distribution<double> noise(0.0, spec.noise_rad);
  std::uniform_real_distribution<double> chance(0.0, 1.0);
  auto sample = [&](double rate, double phase, double lag, bool robot1, JointLog* log) {
    for (long n = 0;; ++n) {
      const double t = phase + static_cast<double>(n) / rate;
      if (t > session.duration_s) break;
      if (chance(rng) < spec.drop_probability) continue;
      Vector6d q1, q2;
      state(t - lag, &q1, &q2);
      Vector6d q = robot1 ? q1 : q2;
      for (int j = 0; j < kLogJoints; ++j) q[j] += noise(rng);
      log->t.push_back(t);
      log->q.push_back(q);
    }
  };
  sample(spec.rate1_hz, spec.phase1_s, 0.0, true, &session.log1);
  sample(spec.rate2_hz, spec.phase2_s, spec.lag2_s, false, &session.log2);
  return session;
}

namespace {
void AppendNumber(std::string* out, double v) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof(buf), "%.*g", kTextPrecision, v);
  out->append(buf, static_cast<std::size_t>(n));
}
void AppendColumns(std::string* out, const std::string& prefix, const char* sep) {
  for (int j = 0; j < kLogJoints; ++j) *out += sep + prefix + std::to_string(j);
}
}  // namespace

std::string ToRtdeText(const JointLog& log, bool comma_separated) {
  const char* sep = comma_separated ? "," : " ";
  std::string out = "timestamp";
  AppendColumns(&out, "target_q_", sep);
  AppendColumns(&out, "actual_q_", sep);
  AppendColumns(&out, "actual_qd_", sep);
  out += "\n";
  for (std::size_t i = 0; i < log.size(); ++i) {
    AppendNumber(&out, log.t[i]);
    for (int j = 0; j < kLogJoints; ++j) {
      out += sep;
      AppendNumber(&out, std::round(log.q[i][j] / kCommandResolution) * kCommandResolution);
    }
    for (int j = 0; j < kLogJoints; ++j) {
      out += sep;
      AppendNumber(&out, log.q[i][j]);
    }
    for (int j = 0; j < kLogJoints; ++j) out += comma_separated ? ",0" : " 0";
    out += "\n";
  }
  return out;
}

std::string ToMergedText(const MergedLog& log) {
  std::string out = "# merged A_Raw log (Gaspar et al. 2018, Eq. 12)\nt";
  AppendColumns(&out, "q1_", " ");
  AppendColumns(&out, "q2_", " ");
  out += "\n";
  for (std::size_t i = 0; i < log.size(); ++i) {
    AppendNumber(&out, log.t[i]);
    for (int j = 0; j < kLogJoints; ++j) {
      out += " ";
      AppendNumber(&out, log.q1[i][j]);
    }
    for (int j = 0; j < kLogJoints; ++j) {
      out += " ";
      AppendNumber(&out, log.q2[i][j]);
    }
    out += "\n";
  }
  return out;
}

}  // namespace kinecal::testing
