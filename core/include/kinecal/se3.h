// SE(3) / SO(3) math for kinecal.
//
// Frame convention (used in every name in the project): T_a_b is the pose of frame b expressed in
// frame a, so p_a = T_a_b * p_b and T_a_c = T_a_b * T_b_c (inner letters match). Twists are
// ordered [v; omega]. Quaternions are Eigen's (stored x, y, z, w); conversions to other orders live
// at the boundaries (CSV readers, sim/).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace kinecal {

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Rotation angles below this use Taylor expansions in exp/log [rad].
constexpr double kSmallAngle = 1e-8;
/// Rotation angles within this of pi use the symmetric-part branch in log [rad].
constexpr double kNearPi = 1e-4;
/// Tolerance for accepting a 3x3 matrix as a rotation (orthonormality and det = +1).
constexpr double kRotationTolerance = 1e-6;

/// The skew-symmetric matrix [w] with [w] v = w x v.
Eigen::Matrix3d Hat(const Eigen::Vector3d& w);
/// The vector of a (near) skew-symmetric matrix; uses the antisymmetric part.
Eigen::Vector3d Vee(const Eigen::Matrix3d& W);

/// Exponential map so(3) -> SO(3) (Rodrigues), with a Taylor branch for |w| < kSmallAngle.
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& w);
/// Logarithm SO(3) -> so(3), returning the rotation vector (axis * angle, angle in [0, pi]).
/// Handles the small-angle and near-pi cases explicitly. R must be a rotation.
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R);
/// Rotation angle of R in [0, pi] [rad], accurate at both ends of the range.
double RotationAngle(const Eigen::Matrix3d& R);

/// Nearest rotation (Frobenius norm) to M, by SVD with det(R) = +1 enforced. A matrix with a NaN
/// or infinite entry has no nearest rotation: the result is all NaN (an SVD would return
/// arbitrary numbers), so that finiteness checks downstream see it.
Eigen::Matrix3d ProjectToSO3(const Eigen::Matrix3d& M);
/// Chordal L2 mean of rotations: the projection of their arithmetic mean onto SO(3).
/// Requires a non-empty list.
Eigen::Matrix3d ChordalMean(const std::vector<Eigen::Matrix3d>& rotations);

/// A rigid transform T_a_b = [R t; 0 1]. The constructor checks that R is a rotation
/// (throws std::invalid_argument otherwise), so a Pose is always valid.
class Pose {
 public:
  Pose() : R_(Eigen::Matrix3d::Identity()), t_(Eigen::Vector3d::Zero()) {}
  Pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t);
  static Pose Identity() { return Pose(); }
  /// From a 4x4 homogeneous matrix; throws std::invalid_argument if the rotation block is not a
  /// rotation within kRotationTolerance or the last row is not [0 0 0 1]. The rotation is
  /// re-orthonormalised.
  static Pose FromMatrix(const Eigen::Matrix4d& T);
  /// The same, but a rotation block that is orthonormal to round-off (|R^T R - I| <= 1e-12, as
  /// a Pose's own matrix() read back from Python or a file of 17-digit values) is kept bit for
  /// bit instead of projected again, so that a pose handed out and back is the same pose.
  static Pose FromMatrixKeepingRotation(const Eigen::Matrix4d& T);
  /// From a unit quaternion (normalised here; throws if its norm is far from 1) and translation.
  static Pose FromQuaternion(const Eigen::Quaterniond& q, const Eigen::Vector3d& t);
  /// Projects an arbitrary 3x3 block onto SO(3) (for solver output); never throws.
  static Pose FromProjected(const Eigen::Matrix3d& M, const Eigen::Vector3d& t);
  static Pose Translation(const Eigen::Vector3d& t) { return Pose(Eigen::Matrix3d::Identity(), t); }
  static Pose Rotation(const Eigen::Matrix3d& R) { return Pose(R, Eigen::Vector3d::Zero()); }
  /// Rotation by `angle` about the unit vector `axis` (normalised here).
  static Pose AngleAxis(double angle, const Eigen::Vector3d& axis);
  static Pose RotX(double angle);
  static Pose RotZ(double angle);

  const Eigen::Matrix3d& rotation() const { return R_; }
  const Eigen::Vector3d& translation() const { return t_; }
  Eigen::Quaterniond quaternion() const { return Eigen::Quaterniond(R_).normalized(); }
  Eigen::Matrix4d matrix() const;
  Pose inverse() const { return Pose(R_.transpose(), -(R_.transpose() * t_), kTrusted); }

  Pose operator*(const Pose& other) const {
    return Pose(R_ * other.R_, R_ * other.t_ + t_, kTrusted);
  }
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return R_ * p + t_; }

 private:
  struct Trusted {};
  static constexpr Trusted kTrusted{};
  Pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, Trusted) : R_(R), t_(t) {}
  Eigen::Matrix3d R_;
  Eigen::Vector3d t_;
};

/// Exponential map se(3) -> SE(3) of twist xi = [v; omega].
Pose ExpSE3(const Vector6d& xi);
/// Logarithm SE(3) -> se(3), returning xi = [v; omega].
Vector6d LogSE3(const Pose& T);
/// The adjoint of T on twists [v; omega]: Ad(T) = [R, [t] R; 0, R], so that
/// T Exp(xi) = Exp(Ad(T) xi) T.
Eigen::Matrix<double, 6, 6> Adjoint(const Pose& T);

/// Fixed-axis (extrinsic) x-y-z angles: R = Rz(rz) * Ry(ry) * Rx(rx), i.e. URDF rpy. [rad]
Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R);
Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy);

/// Rotation angle [rad] and translation distance [m] between two poses: of inverse(a) * b.
struct PoseError {
  double rotation_rad;
  double translation_m;
};
PoseError PoseDistance(const Pose& a, const Pose& b);

}  // namespace kinecal
