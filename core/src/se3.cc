#include "kinecal/se3.h"

#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace kinecal {

Eigen::Matrix3d Hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d W;
  W << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return W;
}

Eigen::Vector3d Vee(const Eigen::Matrix3d& W) {
  return 0.5 * Eigen::Vector3d(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
}

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const double theta = std::sqrt(theta2);
  const Eigen::Matrix3d W = Hat(w);
  double a, b;  // R = I + a W + b W^2
  if (theta < kSmallAngle) {
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  return Eigen::Matrix3d::Identity() + a * W + b * W * W;
}

double RotationAngle(const Eigen::Matrix3d& R) {
  // atan2 of (|sin|, cos) is accurate near 0 and near pi, unlike acos of the trace.
  const double s = Vee(R).norm();
  const double c = 0.5 * (R.trace() - 1.0);
  return std::atan2(s, c);
}

Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d v = Vee(R);  // = sin(theta) * axis
  const double s = v.norm();
  const double c = 0.5 * (R.trace() - 1.0);
  const double theta = std::atan2(s, c);
  if (theta < kSmallAngle) {
    // theta / sin(theta) = 1 + theta^2/6 + ...
    return (1.0 + theta * theta / 6.0) * v;
  }
  if (M_PI - theta > kNearPi) {
    return (theta / s) * v;
  }
  // Near pi: sin(theta) -> 0 loses the axis; use the symmetric part
  // R + R^T = 2 cos(theta) I + 2 (1 - cos(theta)) n n^T, take the best-conditioned column.
  const Eigen::Matrix3d B = 0.5 * (R + R.transpose()) - c * Eigen::Matrix3d::Identity();
  int k = 0;
  B.diagonal().maxCoeff(&k);
  Eigen::Vector3d n = B.col(k) / std::sqrt(std::max(B(k, k) * (1.0 - c), 1e-300));
  n.normalize();
  // Fix the sign of the axis with the antisymmetric part (if it carries any information).
  if (n.dot(v) < 0.0) n = -n;
  return theta * n;
}

Eigen::Matrix3d ProjectToSO3(const Eigen::Matrix3d& M) {
  if (!M.allFinite()) return Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) D(2, 2) = -1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

Eigen::Matrix3d ChordalMean(const std::vector<Eigen::Matrix3d>& rotations) {
  if (rotations.empty()) throw std::invalid_argument("ChordalMean: empty list of rotations");
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const auto& R : rotations) sum += R;
  return ProjectToSO3(sum);
}

Pose::Pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) : R_(R), t_(t) {
  const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  // Written so that NaN fails: entries near 1e200 overflow R^T R and det(R) to inf - inf.
  if (!R.allFinite() || !t.allFinite() || !(orth <= kRotationTolerance) ||
      !(std::abs(R.determinant() - 1.0) <= kRotationTolerance)) {
    throw std::invalid_argument("Pose: rotation block is not a rotation (|R^T R - I| = " +
                                std::to_string(orth) +
                                ", det = " + std::to_string(R.determinant()) + ")");
  }
  R_ = ProjectToSO3(R);
}

Pose Pose::FromMatrix(const Eigen::Matrix4d& T) {
  if (!T.allFinite()) throw std::invalid_argument("Pose: matrix has non-finite entries");
  if ((T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > kRotationTolerance) {
    throw std::invalid_argument("Pose: last row of a homogeneous matrix must be [0 0 0 1]");
  }
  return Pose(T.topLeftCorner<3, 3>(), T.topRightCorner<3, 1>());
}

Pose Pose::FromMatrixKeepingRotation(const Eigen::Matrix4d& T) {
  Pose pose = FromMatrix(T);  // every check; the projection
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() <= 1e-12) pose.R_ = R;
  return pose;
}

Pose Pose::FromQuaternion(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) {
  const double n = q.norm();
  if (!std::isfinite(n) || std::abs(n - 1.0) > 1e-3) {
    throw std::invalid_argument("Pose: quaternion norm " + std::to_string(n) + " is not 1");
  }
  return Pose(q.normalized().toRotationMatrix(), t);
}

Pose Pose::FromProjected(const Eigen::Matrix3d& M, const Eigen::Vector3d& t) {
  return Pose(ProjectToSO3(M), t, kTrusted);
}

Pose Pose::AngleAxis(double angle, const Eigen::Vector3d& axis) {
  return Pose(Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(),
              Eigen::Vector3d::Zero(), kTrusted);
}

Pose Pose::RotX(double angle) {
  return Pose(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()).toRotationMatrix(),
              Eigen::Vector3d::Zero(), kTrusted);
}
Pose Pose::RotZ(double angle) {
  return Pose(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
              Eigen::Vector3d::Zero(), kTrusted);
}

Eigen::Matrix4d Pose::matrix() const {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R_;
  T.topRightCorner<3, 1>() = t_;
  return T;
}

namespace {
// Left Jacobian of SO(3): V in t = V v (Sophus names it leftJacobian).
Eigen::Matrix3d LeftJacobianSO3(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const double theta = std::sqrt(theta2);
  const Eigen::Matrix3d W = Hat(w);
  double b, c;  // V = I + b W + c W^2
  if (theta < kSmallAngle) {
    b = 0.5 - theta2 / 24.0;
    c = 1.0 / 6.0 - theta2 / 120.0;
  } else {
    b = (1.0 - std::cos(theta)) / theta2;
    c = (theta - std::sin(theta)) / (theta2 * theta);
  }
  return Eigen::Matrix3d::Identity() + b * W + c * W * W;
}
}  // namespace

Pose ExpSE3(const Vector6d& xi) {
  const Eigen::Vector3d v = xi.head<3>();
  const Eigen::Vector3d w = xi.tail<3>();
  return Pose::FromProjected(ExpSO3(w), LeftJacobianSO3(w) * v);
}

Vector6d LogSE3(const Pose& T) {
  const Eigen::Vector3d w = LogSO3(T.rotation());
  Vector6d xi;
  xi.head<3>() = LeftJacobianSO3(w).inverse() * T.translation();
  xi.tail<3>() = w;
  return xi;
}

Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R) {
  // R = Rz(y) Ry(p) Rx(r)
  const double p = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
  double r, y;
  if (std::hypot(R(0, 0), R(1, 0)) < 1e-12) {  // gimbal lock: put everything in yaw
    r = 0.0;
    y = std::atan2(-R(0, 1), R(1, 1));
  } else {
    // Roll from Rz(y)^T R = Ry(p) Rx(r), whose row 1 is [0, cos r, -sin r]: near gimbal lock y
    // and r are each ill-determined (atan2 of values ~cos p), and this r makes up for y's error,
    // so that the angles give R back to rounding (atan2(R(2,1), R(2,2)) lost 1e-8 rad at
    // p = pi/2 - 1e-9).
    y = std::atan2(R(1, 0), R(0, 0));
    const double cy = std::cos(y), sy = std::sin(y);
    r = std::atan2(sy * R(0, 2) - cy * R(1, 2), cy * R(1, 1) - sy * R(0, 1));
  }
  return Eigen::Vector3d(r, p, y);
}

Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

PoseError PoseDistance(const Pose& a, const Pose& b) {
  const Pose d = a.inverse() * b;
  return {RotationAngle(d.rotation()), d.translation().norm()};
}

Eigen::Matrix<double, 6, 6> Adjoint(const Pose& T) {
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  A.topLeftCorner<3, 3>() = T.rotation();
  A.topRightCorner<3, 3>() = Hat(T.translation()) * T.rotation();
  A.bottomRightCorner<3, 3>() = T.rotation();
  return A;
}

}  // namespace kinecal
