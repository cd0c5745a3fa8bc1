#include "kinecal/evaluation.h"

#include <cmath>
#include <stdexcept>

namespace kinecal {
namespace {

constexpr double kMetresToMm = 1000.0;
constexpr double kRadToDeg = 180.0 / M_PI;
// Statistics need at least this many evaluation poses for a standard deviation.
constexpr int kMinEvaluationPoses = 2;

// Wraps an angle into (-pi, pi].
double WrapPi(double a) {
  const double w = std::remainder(a, 2.0 * M_PI);  // in [-pi, pi]
  return w <= -M_PI ? w + 2.0 * M_PI : w;
}

void MeanStd(const std::vector<double>& v, double* mean, double* std_dev) {
  double sum = 0.0;
  for (double x : v) sum += x;
  *mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - *mean) * (x - *mean);
  *std_dev = v.size() < 2 ? 0.0 : std::sqrt(ss / static_cast<double>(v.size() - 1));
}

}  // namespace

void CircularMeanStd(const std::vector<double>& angles_rad, double* mean_rad, double* std_rad) {
  if (angles_rad.empty()) throw std::invalid_argument("CircularMeanStd: empty list of angles");
  double s = 0.0, c = 0.0;
  for (double a : angles_rad) {
    s += std::sin(a);
    c += std::cos(a);
  }
  const double circular_mean = std::atan2(s, c);
  std::vector<double> unwrapped;
  unwrapped.reserve(angles_rad.size());
  for (double a : angles_rad) unwrapped.push_back(circular_mean + WrapPi(a - circular_mean));
  double mean = 0.0;
  MeanStd(unwrapped, &mean, std_rad);
  *mean_rad = WrapPi(mean);
}

CouplerStats EvaluateCoupler(const std::vector<PosePair>& eval_pairs, const Pose& T_M1_M2) {
  CouplerStats stats;
  stats.samples = static_cast<int>(eval_pairs.size());
  std::vector<double> x, y, z, rx, ry, rz;
  for (const PosePair& p : eval_pairs) {
    const Pose T_E1_E2 = p.T_M1_E1.inverse() * T_M1_M2 * p.T_M2_E2;
    const Eigen::Vector3d rpy = RpyFromRotation(T_E1_E2.rotation());
    const Eigen::Vector3d t = T_E1_E2.translation();
    x.push_back(t.x() * kMetresToMm);
    y.push_back(t.y() * kMetresToMm);
    z.push_back(t.z() * kMetresToMm);
    rx.push_back(rpy.x());
    ry.push_back(rpy.y());
    rz.push_back(rpy.z());
    stats.per_sample.push_back({x.back(), y.back(), z.back(), rx.back() * kRadToDeg,
                                ry.back() * kRadToDeg, rz.back() * kRadToDeg});
  }
  if (stats.samples < kMinEvaluationPoses) {
    stats.message = "the evaluation session gave " + std::to_string(stats.samples) +
                    " poses; at least " + std::to_string(kMinEvaluationPoses) +
                    " are needed for a standard deviation";
    if (stats.samples == 0) return stats;
  }
  CouplerComponents& m = stats.mean;
  CouplerComponents& s = stats.std;
  MeanStd(x, &m.x_mm, &s.x_mm);
  MeanStd(y, &m.y_mm, &s.y_mm);
  MeanStd(z, &m.z_mm, &s.z_mm);
  CircularMeanStd(rx, &m.rx_deg, &s.rx_deg);
  CircularMeanStd(ry, &m.ry_deg, &s.ry_deg);
  CircularMeanStd(rz, &m.rz_deg, &s.rz_deg);
  for (double* angle : {&m.rx_deg, &s.rx_deg, &m.ry_deg, &s.ry_deg, &m.rz_deg, &s.rz_deg}) {
    *angle *= kRadToDeg;
  }
  return stats;
}

}  // namespace kinecal
