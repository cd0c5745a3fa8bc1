#include "mj_convert.h"

#include <cstdio>
#include <cstring>

#include "kinecal/sim/sim_error.h"

namespace kinecal::sim {
namespace {

constexpr int kErrorBufferSize = 1024;

// MuJoCo's default warning handler appends to MUJOCO_LOG.TXT in the working directory; a
// simulation must not write files it was not asked to. Warnings are read from d->warning[].
void QuietWarning(const char* /*msg*/) {}

struct InstallHandlers {
  InstallHandlers() { mju_user_warning = QuietWarning; }
};

}  // namespace

MjModelPtr LoadMjcfFromString(const std::string& mjcf, const std::string& name) {
  static const InstallHandlers handlers;
  (void)handlers;
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  const std::string filename = name + ".xml";
  if (mj_makeEmptyFileVFS(&vfs, filename.c_str(), static_cast<int>(mjcf.size())) != 0) {
    mj_deleteVFS(&vfs);
    throw SimError("MuJoCo VFS: cannot create file '" + filename + "'");
  }
  const int index = mj_findFileVFS(&vfs, filename.c_str());
  std::memcpy(vfs.filedata[index], mjcf.data(), mjcf.size());
  char error[kErrorBufferSize] = "";
  mjModel* m = mj_loadXML(filename.c_str(), &vfs, error, kErrorBufferSize);
  mj_deleteVFS(&vfs);
  if (!m) throw SimError("MuJoCo rejected the generated scene '" + name + "': " + error);
  return MjModelPtr(m);
}

Eigen::Quaterniond QuatFromMj(const mjtNum* wxyz) {
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
}

Eigen::Matrix3d MatFromMj(const mjtNum* m) {
  Eigen::Matrix3d R;
  R << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  return R;
}

Eigen::Vector3d VecFromMj(const mjtNum* v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

Pose BodyPoseFromMj(const mjData* d, int body_id) {
  return Pose::FromProjected(MatFromMj(d->xmat + 9 * body_id), VecFromMj(d->xpos + 3 * body_id));
}

void QuatToMj(const Eigen::Quaterniond& q, mjtNum* wxyz) {
  wxyz[0] = q.w();
  wxyz[1] = q.x();
  wxyz[2] = q.y();
  wxyz[3] = q.z();
}

std::string MjcfNumber(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", x == 0.0 ? 0.0 : x);
  return buf;
}

std::string MjcfVec(const Eigen::Vector3d& v) {
  return MjcfNumber(v.x()) + " " + MjcfNumber(v.y()) + " " + MjcfNumber(v.z());
}

std::string MjcfQuat(const Eigen::Quaterniond& q_in) {
  const Eigen::Quaterniond q = q_in.normalized();
  return MjcfNumber(q.w()) + " " + MjcfNumber(q.x()) + " " + MjcfNumber(q.y()) + " " +
         MjcfNumber(q.z());
}

std::string MjcfFullInertia(const Eigen::Matrix3d& I) {
  return MjcfNumber(I(0, 0)) + " " + MjcfNumber(I(1, 1)) + " " + MjcfNumber(I(2, 2)) + " " +
         MjcfNumber(I(0, 1)) + " " + MjcfNumber(I(0, 2)) + " " + MjcfNumber(I(1, 2));
}

}  // namespace kinecal::sim
