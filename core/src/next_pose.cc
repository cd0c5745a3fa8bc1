#include "kinecal/next_pose.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include "kinecal/result_json.h"

namespace kinecal {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kWeakPrior = 1e-6;

// Weak information on T_M1_M2 and T_E1_E2 (a fraction of the corrections' prior) so that a
// session's first poses get finite scores.
Eigen::VectorXd ScoringPrior(const KinematicCalibrationResult& r, const KinematicCalibrationOptions& o) {
  Eigen::VectorXd prior = PriorInformation(r, o);
  for (int i = 0; i < 12; ++i) {
    const double sigma = (i % 6) < 3 ? o.prior_sigma_length_m : o.prior_sigma_angle_rad;
    prior[i] += kWeakPrior / (sigma * sigma);
  }
  return prior;
}

// "12" or "25": to the nearest degree below 10, to 5 degrees above.
std::string RoundDegrees(double deg) {
  const double a = std::abs(deg);
  const long v = a < 10 ? std::lround(a) : 5 * std::lround(a / 5);
  return std::to_string(v);
}

}  // namespace

int MedianSamples(const std::vector<PoseSubset>& poses) {
  if (poses.empty()) return 1;
  std::vector<int> samples;
  for (const PoseSubset& s : poses) samples.push_back(s.samples);
  std::nth_element(samples.begin(), samples.begin() + samples.size() / 2, samples.end());
  return std::max(1, samples[samples.size() / 2]);
}

CandidateChoice ChooseNextPose(const KinematicCalibrationResult& estimate,
                               const std::vector<PoseSubset>& poses,
                               const std::vector<PoseSubset>& candidates,
                               const KinematicCalibrationOptions& options,
                               const UncertaintyTarget& target) {
  CandidateChoice out;
  const double scale = estimate.ok() && options.scale_covariance
                           ? std::max(1.0, estimate.variance_factor)
                           : 1.0;
  const Eigen::MatrixXd F = DataInformation(estimate, poses, options);
  const Eigen::VectorXd prior = ScoringPrior(estimate, options);
  PredictionGeometry geometry = MakePredictionGeometry(estimate, poses);
  out.before = SummarizeInformation(estimate, F, prior, scale, geometry, options);
  double best = std::numeric_limits<double>::infinity();
  geometry.relative.emplace_back();
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const Eigen::MatrixXd rows = ClosureInformationRows(estimate, candidates[c], options);
    RelativePoseJacobian(estimate, candidates[c].q1, candidates[c].q2, &geometry.relative.back());
    const PredictedUncertainty u = SummarizeInformation(
        estimate, F + rows.transpose() * rows, prior, scale, geometry, options);
    const double ratio = TargetRatio(u, estimate.model, target.mm, target.deg);
    out.ratios.push_back(ratio);
    if (ratio < best) {
      best = ratio;
      out.index = static_cast<int>(c);
      out.after = u;
    }
  }
  return out;
}

NextPoseAdvice AdviseNextPose(const KinematicCalibrationResult& estimate,
                              const std::vector<PoseSubset>& poses,
                              const KinematicCalibrationOptions& kinematic,
                              const NextPoseOptions& options) {
  NextPoseAdvice advice;
  if (poses.empty()) {
    advice.message = "no poses yet: move the coupled pair to a first pose and hold it still";
    return advice;
  }
  const RobotModel& r1 = estimate.robot1;
  const RobotModel& r2 = estimate.robot2;
  const PoseSubset& last = poses.back();
  advice.T_M1_E1_from = r1.Fk(last.q1);
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<std::size_t> pick(0, poses.size() - 1);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<PoseSubset> candidates;
  std::vector<Pose> flange;
  for (int c = 0; c < options.candidates; ++c) {
    const PoseSubset& base = poses[pick(rng)];
    Eigen::Vector3d axis(normal(rng), normal(rng), normal(rng));
    if (axis.norm() < 1e-9) axis = Eigen::Vector3d::UnitZ();
    const double angle = options.max_rotation_rad * std::cbrt(std::abs(unit(rng)));
    const Eigen::Vector3d dt(unit(rng), unit(rng), unit(rng));
    const Pose F1 = r1.Fk(base.q1);
    const Pose target(F1.rotation() * ExpSO3(angle * axis.normalized()),
                      F1.translation() + options.max_translation_m * dt);
    ++advice.candidates_drawn;
    const IkResult ik1 = SolveIk(r1, target, last.q1);
    if (!ik1.converged) continue;
    const IkResult ik2 = SolveIk(r2, estimate.T_M1_M2.inverse() * target * estimate.T_E1_E2, last.q2);
    if (!ik2.converged) continue;
    const double step = std::max((ik1.q - last.q1).cwiseAbs().maxCoeff(),
                                 (ik2.q - last.q2).cwiseAbs().maxCoeff());
    if (step > options.max_joint_step_rad) continue;
    if (!WithinLimits(r1, ik1.q, options.joint_limit_margin_rad) ||
        !WithinLimits(r2, ik2.q, options.joint_limit_margin_rad)) {
      continue;
    }
    if (MinSingularValue(r1, ik1.q) < options.min_singular_value ||
        MinSingularValue(r2, ik2.q) < options.min_singular_value) {
      continue;
    }
    if (options.feasible && !options.feasible(ik1.q, ik2.q)) continue;
    PoseSubset s;
    s.q1 = ik1.q;
    s.q2 = ik2.q;
    s.samples = options.expected_samples;
    candidates.push_back(s);
    flange.push_back(target);
  }
  advice.candidates_feasible = static_cast<int>(candidates.size());
  if (candidates.empty()) {
    advice.message = "none of " + std::to_string(advice.candidates_drawn) +
                     " candidate poses near the visited ones is reachable by both arms within "
                     "the joint limits and away from singularities";
    return advice;
  }
  const CandidateChoice choice =
      ChooseNextPose(estimate, poses, candidates, kinematic, options.target);
  const PoseSubset& best = candidates[choice.index];
  advice.ok = true;
  advice.T_M1_E1 = flange[choice.index];
  advice.q1 = best.q1;
  advice.q2 = best.q2;
  advice.before = estimate.ok() ? SummarizeUncertainty(estimate, poses, kinematic) : choice.before;
  advice.after = choice.after;
  advice.target_met_before =
      MeetsTarget(advice.before, estimate.model, options.target.mm, options.target.deg);
  advice.target_met_after =
      MeetsTarget(advice.after, estimate.model, options.target.mm, options.target.deg);
  advice.instruction = DescribeMove(advice.T_M1_E1_from, advice.T_M1_E1, estimate.T_M1_M2);
  if (advice.target_met_before) advice.message = "the target is already met; this pose would still help";
  return advice;
}

std::string DescribeMove(const Pose& from, const Pose& to, const Pose& T_M1_M2) {
  std::vector<std::string> parts;
  // Rotation about the coupler's own (flange 1) axes.
  const Eigen::Vector3d phi = LogSO3(from.rotation().transpose() * to.rotation()) * 180.0 / kPi;
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int a, int b) { return std::abs(phi[a]) > std::abs(phi[b]); });
  const char* axis_name[3] = {"x", "y", "z"};
  std::string rotation;
  for (int k = 0; k < 3; ++k) {
    const int a = order[k];
    if (std::abs(phi[a]) < 3.0 || (k > 0 && std::abs(phi[a]) < 0.25 * std::abs(phi[order[0]]))) break;
    rotation += std::string(rotation.empty() ? "rotate the coupler about its " : ", then its ") +
                (phi[a] < 0 ? "-" : "+") + axis_name[a] + " axis by about " + RoundDegrees(phi[a]) + "°";
  }
  if (!rotation.empty()) parts.push_back(rotation);
  // Translation in robot 1's base, in the cell's directions.
  const Eigen::Vector3d d = to.translation() - from.translation();
  Eigen::Vector3d toward = T_M1_M2.translation();
  toward.z() = 0;
  toward = toward.norm() > 1e-6 ? toward.normalized() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d left = up.cross(toward);
  auto cm = [](double m) { return std::to_string(std::lround(std::abs(m) * 100)); };
  const double components[3] = {d.dot(toward), d.dot(up), d.dot(left)};
  const char* positive[3] = {"towards robot 2", "up", "to the left (facing robot 2)"};
  const char* negative[3] = {"away from robot 2", "down", "to the right (facing robot 2)"};
  std::string move;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(components[k]) < 0.01) continue;
    move += (move.empty() ? "move " : ", ") + cm(components[k]) + " cm " +
            (components[k] > 0 ? positive[k] : negative[k]);
  }
  if (!move.empty()) parts.push_back(move);
  if (parts.empty()) return "stay where you are (the advised pose is within 1 cm and 3° of this one)";
  std::string out = parts[0];
  for (std::size_t k = 1; k < parts.size(); ++k) out += "; " + parts[k];
  return out;
}

nlohmann::json ToJson(const PredictedUncertainty& u) {
  return {{"ok", u.ok},
          {"T_M1_M2_mm", u.T_M1_M2_mm},
          {"T_M1_M2_deg", u.T_M1_M2_deg},
          {"relative_mm", u.relative_mm},
          {"relative_deg", u.relative_deg},
          {"aligned_mm", u.aligned_mm},
          {"aligned_deg", u.aligned_deg}};
}

nlohmann::json ToJson(const NextPoseAdvice& a) {
  nlohmann::json j = {{"ok", a.ok}, {"message", a.message}};
  j["candidates"] = {{"drawn", a.candidates_drawn}, {"feasible", a.candidates_feasible}};
  if (!a.ok) return j;
  auto degrees = [](const Eigen::VectorXd& q) {
    std::vector<double> v(q.size());
    for (int i = 0; i < q.size(); ++i) v[i] = q[i] * 180.0 / kPi;
    return v;
  };
  j["instruction"] = a.instruction;
  j["T_M1_E1"] = PoseToJson(a.T_M1_E1);
  j["T_M1_E1_from"] = PoseToJson(a.T_M1_E1_from);
  j["q1_deg"] = degrees(a.q1);
  j["q2_deg"] = degrees(a.q2);
  j["before"] = ToJson(a.before);
  j["after"] = ToJson(a.after);
  j["target_met_before"] = a.target_met_before;
  j["target_met_after"] = a.target_met_after;
  return j;
}

}  // namespace kinecal
