// JSON forms of kinecal results, shared by `solve`, `calibrate` and `run`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "kinecal/solver.h"

namespace kinecal {

/// A pose as a 4x4 row-major nested list [m].
nlohmann::json PoseToJson(const Pose& T);
/// Parses a 4x4 row-major nested list; throws InputError naming `source` and `field`.
Pose PoseFromJson(const nlohmann::json& j, const std::string& source, const std::string& field);

/// Keys: method, status, message, T_M1_M2, T_E1_E2, residuals {rotation_rms_deg,
/// rotation_max_deg, translation_rms_mm, translation_max_mm, samples: [{rotation_deg,
/// translation_mm}]}, motions_used.
nlohmann::json SolveResultToJson(const SolveResult& r);

/// A readable summary of a transform: xyz [mm], rpy [deg], quaternion (x, y, z, w).
std::string DescribePose(const std::string& name, const Pose& T);
/// The URDF line `<origin xyz="..." rpy="..."/>` for a pose (m, rad), with `decimals` digits
/// after the point (6: 1 um, 1 urad; ros_output.h prints 10, so that the line reads back to 1e-9).
std::string UrdfOrigin(const Pose& T, int decimals = 6);
/// Multi-line human summary of a solve result.
std::string DescribeSolveResult(const SolveResult& r);

}  // namespace kinecal
