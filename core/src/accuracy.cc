#include "kinecal/accuracy.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "kinecal/kinematic_calibration.h"

namespace kinecal {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// The q-th quantile by the nearest-rank rule on a copy.
double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
  return v[std::min(i, v.size() - 1)];
}

Pose Relative(const CellModel& m, const Eigen::VectorXd& q1, const Eigen::VectorXd& q2) {
  return m.robot1.Fk(q1).inverse() * m.T_M1_M2 * m.robot2.Fk(q2);
}

}  // namespace

std::vector<JointPair> UncoupledConfigurations(const std::vector<PoseSubset>& around, int count,
                                               double spread_rad, std::uint64_t seed) {
  std::vector<JointPair> out;
  if (around.empty()) return out;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, around.size() - 1);
  std::uniform_real_distribution<double> u(-spread_rad, spread_rad);
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd q1 = around[pick(rng)].q1, q2 = around[pick(rng)].q2;
    for (int i = 0; i < q1.size(); ++i) q1[i] += u(rng);
    for (int i = 0; i < q2.size(); ++i) q2[i] += u(rng);
    out.push_back({q1, q2});
  }
  return out;
}

AccuracyReport MeasureAccuracy(const CellModel& model, const CellModel& truth,
                               const std::vector<PoseSubset>& coupled,
                               const std::vector<JointPair>& uncoupled) {
  if (uncoupled.empty()) throw std::invalid_argument("MeasureAccuracy: no configurations");
  AccuracyReport a;
  a.coupled_poses = static_cast<int>(coupled.size());
  a.configurations = static_cast<int>(uncoupled.size());
  double sum_t = 0, sum_r = 0;
  for (const PoseSubset& s : coupled) {
    const PoseError e = PoseDistance(model.T_E1_E2, Relative(model, s.q1, s.q2));
    sum_t += e.translation_m * e.translation_m;
    sum_r += e.rotation_rad * e.rotation_rad;
  }
  if (!coupled.empty()) {
    a.consistency_rms_mm = std::sqrt(sum_t / static_cast<double>(coupled.size())) * 1e3;
    a.consistency_rms_deg = std::sqrt(sum_r / static_cast<double>(coupled.size())) * kRadToDeg;
  }
  std::vector<Pose> predicted, actual;
  std::vector<double> raw_t, raw_r, fk_t[2], fk_r[2];
  for (const JointPair& c : uncoupled) {
    predicted.push_back(Relative(model, c.q1, c.q2));
    actual.push_back(Relative(truth, c.q1, c.q2));
    const PoseError e = PoseDistance(actual.back(), predicted.back());
    raw_t.push_back(e.translation_m * 1e3);
    raw_r.push_back(e.rotation_rad * kRadToDeg);
    for (int robot = 0; robot < 2; ++robot) {
      const RobotModel& m = robot == 0 ? model.robot1 : model.robot2;
      const RobotModel& t = robot == 0 ? truth.robot1 : truth.robot2;
      const Eigen::VectorXd& q = robot == 0 ? c.q1 : c.q2;
      const PoseError f = PoseDistance(t.Fk(q), m.Fk(q));
      fk_t[robot].push_back(f.translation_m * 1e3);
      fk_r[robot].push_back(f.rotation_rad * kRadToDeg);
    }
  }
  a.raw_median_mm = Quantile(raw_t, 0.5);
  a.raw_p90_mm = Quantile(raw_t, 0.9);
  a.raw_median_deg = Quantile(raw_r, 0.5);
  const FlangeAlignment aligned = AlignFlangeOffsets(predicted, actual);
  std::vector<double> al_t, al_r;
  for (size_t k = 0; k < aligned.translation_m.size(); ++k) {
    al_t.push_back(aligned.translation_m[k] * 1e3);
    al_r.push_back(aligned.rotation_rad[k] * kRadToDeg);
  }
  a.aligned_median_mm = Quantile(al_t, 0.5);
  a.aligned_p90_mm = Quantile(al_t, 0.9);
  a.aligned_median_deg = Quantile(al_r, 0.5);
  const PoseError ex = PoseDistance(truth.T_M1_M2, model.T_M1_M2);
  const PoseError ey = PoseDistance(truth.T_E1_E2, model.T_E1_E2);
  a.T_M1_M2_mm = ex.translation_m * 1e3;
  a.T_M1_M2_deg = ex.rotation_rad * kRadToDeg;
  a.T_E1_E2_mm = ey.translation_m * 1e3;
  a.T_E1_E2_deg = ey.rotation_rad * kRadToDeg;
  for (int robot = 0; robot < 2; ++robot) {
    a.fk_median_mm[robot] = Quantile(fk_t[robot], 0.5);
    a.fk_median_deg[robot] = Quantile(fk_r[robot], 0.5);
  }
  return a;
}

nlohmann::json ToJson(const AccuracyReport& a) {
  return {{"coupled_poses", a.coupled_poses},
          {"configurations", a.configurations},
          {"consistency_rms_mm", a.consistency_rms_mm},
          {"consistency_rms_deg", a.consistency_rms_deg},
          {"relative_pose_raw", {{"median_mm", a.raw_median_mm}, {"p90_mm", a.raw_p90_mm},
                                 {"median_deg", a.raw_median_deg}}},
          {"relative_pose_aligned", {{"median_mm", a.aligned_median_mm},
                                     {"p90_mm", a.aligned_p90_mm},
                                     {"median_deg", a.aligned_median_deg}}},
          {"T_M1_M2", {{"translation_mm", a.T_M1_M2_mm}, {"rotation_deg", a.T_M1_M2_deg}}},
          {"T_E1_E2", {{"translation_mm", a.T_E1_E2_mm}, {"rotation_deg", a.T_E1_E2_deg}}},
          {"fk_robot1", {{"median_mm", a.fk_median_mm[0]}, {"median_deg", a.fk_median_deg[0]}}},
          {"fk_robot2", {{"median_mm", a.fk_median_mm[1]}, {"median_deg", a.fk_median_deg[1]}}}};
}

}  // namespace kinecal
