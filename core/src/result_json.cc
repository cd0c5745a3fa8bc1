#include "kinecal/result_json.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "kinecal/input_error.h"

namespace kinecal {
namespace {

// Values that print as zero at `decimals` digits, printed without a sign ("0.000", not "-0.000").
Eigen::Vector3d WithoutNegativeZeros(Eigen::Vector3d v, int decimals) {
  const double half_step = 0.5 * std::pow(10.0, -decimals);
  for (int k = 0; k < 3; ++k) {
    if (std::abs(v[k]) < half_step) v[k] = 0.0;
  }
  return v;
}

}  // namespace

nlohmann::json PoseToJson(const Pose& T) {
  const Eigen::Matrix4d M = T.matrix();
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < 4; ++c) row.push_back(M(r, c));
    rows.push_back(row);
  }
  return rows;
}

Pose PoseFromJson(const nlohmann::json& j, const std::string& source, const std::string& field) {
  Eigen::Matrix4d M;
  if (!j.is_array() || j.size() != 4) throw InputError(source, 0, field, "must be a 4x4 list");
  for (int r = 0; r < 4; ++r) {
    if (!j[r].is_array() || j[r].size() != 4) throw InputError(source, 0, field, "must be a 4x4 list");
    for (int c = 0; c < 4; ++c) {
      if (!j[r][c].is_number()) throw InputError(source, 0, field, "entries must be numbers");
      M(r, c) = j[r][c].get<double>();
    }
  }
  try {
    return Pose::FromMatrix(M);
  } catch (const std::invalid_argument& e) {
    throw InputError(source, 0, field, e.what());
  }
}

nlohmann::json SolveResultToJson(const SolveResult& r) {
  nlohmann::json j;
  j["method"] = MethodName(r.method);
  j["status"] = r.ok() ? "ok" : StatusName(r.status);
  j["message"] = r.message;
  if (r.status != SolveStatus::kDegenerate) {
    j["T_M1_M2"] = PoseToJson(r.T_M1_M2);
    j["T_E1_E2"] = PoseToJson(r.T_E1_E2);
  } else {
    j["T_M1_M2"] = nullptr;
    j["T_E1_E2"] = nullptr;
  }
  nlohmann::json res;
  res["rotation_rms_deg"] = r.residuals.rotation_rms_deg;
  res["rotation_max_deg"] = r.residuals.rotation_max_deg;
  res["translation_rms_mm"] = r.residuals.translation_rms_mm;
  res["translation_max_mm"] = r.residuals.translation_max_mm;
  nlohmann::json samples = nlohmann::json::array();
  for (const auto& s : r.residuals.samples) {
    samples.push_back({{"rotation_deg", s.rotation_deg}, {"translation_mm", s.translation_mm}});
  }
  res["samples"] = samples;
  j["residuals"] = res;
  j["motions_used"] = r.motions_used;
  return j;
}

std::string DescribePose(const std::string& name, const Pose& T) {
  const Eigen::Vector3d t = WithoutNegativeZeros(T.translation() * 1e3, 4);
  const Eigen::Vector3d rpy = WithoutNegativeZeros(RpyFromRotation(T.rotation()) * 180.0 / M_PI, 5);
  const Eigen::Quaterniond q = T.quaternion();
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s:\n  xyz [mm]      %12.4f %12.4f %12.4f\n  rpy [deg]     %12.5f %12.5f %12.5f\n"
                "  quat (x,y,z,w) %11.8f %11.8f %11.8f %11.8f\n",
                name.c_str(), t.x(), t.y(), t.z(), rpy.x(), rpy.y(), rpy.z(), q.x(), q.y(), q.z(),
                q.w());
  return buf;
}

std::string UrdfOrigin(const Pose& T, int decimals) {
  const Eigen::Vector3d t = WithoutNegativeZeros(T.translation(), decimals);
  const Eigen::Vector3d rpy = WithoutNegativeZeros(RpyFromRotation(T.rotation()), decimals);
  const int d = decimals;
  std::string buf(64, '\0');
  for (;;) {  // twice at most: a translation of 1e300 m prints 300 digits
    const int n = std::snprintf(buf.data(), buf.size() + 1,
                                "<origin xyz=\"%.*f %.*f %.*f\" rpy=\"%.*f %.*f %.*f\"/>", d, t.x(), d,
                                t.y(), d, t.z(), d, rpy.x(), d, rpy.y(), d, rpy.z());
    if (static_cast<std::size_t>(n) <= buf.size()) {
      buf.resize(static_cast<std::size_t>(n));
      return buf;
    }
    buf.resize(static_cast<std::size_t>(n));
  }
}

std::string DescribeSolveResult(const SolveResult& r) {
  std::ostringstream out;
  out << "method: " << MethodName(r.method) << "\nstatus: " << (r.ok() ? "ok" : StatusName(r.status))
      << "\nmessage: " << r.message << "\n";
  if (r.status == SolveStatus::kDegenerate) return out.str();
  out << DescribePose("T_M1_M2 (base of robot 2 in base of robot 1)", r.T_M1_M2);
  out << DescribePose("T_E1_E2 (flange 2 in flange 1: the coupler)", r.T_E1_E2);
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "residuals over %zu samples: rotation rms %.4f deg (max %.4f), translation rms "
                "%.4f mm (max %.4f)\n",
                r.residuals.samples.size(), r.residuals.rotation_rms_deg,
                r.residuals.rotation_max_deg, r.residuals.translation_rms_mm,
                r.residuals.translation_max_mm);
  out << buf;
  out << "robot 2 base in robot 1 base, for a URDF joint:\n  " << UrdfOrigin(r.T_M1_M2) << "\n";
  return out.str();
}

}  // namespace kinecal
