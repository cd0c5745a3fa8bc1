// The one place where MuJoCo's conventions meet kinecal's: MuJoCo quaternions are (w, x, y, z)
// arrays, Eigen's are stored (x, y, z, w); MuJoCo matrices are row-major mjtNum[9], Eigen's
// default is column-major. Everything else in sim/ goes through these functions.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

#include "kinecal/se3.h"

namespace kinecal::sim {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

/// Loads MJCF text from memory through a MuJoCo VFS. Throws SimError with MuJoCo's message.
MjModelPtr LoadMjcfFromString(const std::string& mjcf, const std::string& name);

/// A MuJoCo (w, x, y, z) quaternion as Eigen.
Eigen::Quaterniond QuatFromMj(const mjtNum* wxyz);
/// A row-major 3x3 MuJoCo matrix as Eigen.
Eigen::Matrix3d MatFromMj(const mjtNum* row_major);
Eigen::Vector3d VecFromMj(const mjtNum* xyz);
/// Pose of a body from d->xpos / d->xmat (world frame).
Pose BodyPoseFromMj(const mjData* d, int body_id);
/// Writes an Eigen quaternion as MuJoCo (w, x, y, z).
void QuatToMj(const Eigen::Quaterniond& q, mjtNum* wxyz);

/// MJCF attribute text: "x y z" and "w x y z" at full precision.
std::string MjcfVec(const Eigen::Vector3d& v);
std::string MjcfQuat(const Eigen::Quaterniond& q);
/// fullinertia="Ixx Iyy Izz Ixy Ixz Iyz" of a symmetric tensor.
std::string MjcfFullInertia(const Eigen::Matrix3d& I);
std::string MjcfNumber(double x);

}  // namespace kinecal::sim
