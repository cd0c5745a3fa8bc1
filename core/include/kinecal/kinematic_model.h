// The kinematic corrections kinecal identifies for one robot, and forward kinematics with their
// derivatives.
//
// A chain in DH form (every moving joint revolute about its +z, as the shipped UR models are)
// is corrected in UR's calibration.conf form: four numbers per joint, Δθ, Δa, Δd, Δα, applied as
// RobotModel::WithDhDeltas applies them (24 parameters for a 6-joint arm). Any other chain gets
// six corrections of each joint's origin and of the fixed tip offset, origin' = origin *
// Tx(x) Ty(y) Tz(z) Rx(rx) Ry(ry) Rz(rz) (6 (n + 1) parameters).
//
// Every correction is one elementary motion (a translation along or a rotation about a unit
// axis) at a known place in the chain, so the derivative of the tip pose along it is exact: a
// unit twist carried to the tip. Derivatives are in the tip's body frame, the convention of
// kinecal's right perturbations: T(p + dp) = T(p) Exp(J dp) to first order, twists [v; omega].
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "kinecal/robot_model.h"
#include "kinecal/se3.h"

namespace kinecal {

struct KinematicParameter {
  std::string name;   ///< e.g. "delta_theta[2]" (DH form) or "shoulder_lift_joint.origin.rx"
  bool is_length;     ///< a length [m], else an angle [rad]
  int joint;          ///< the moving joint it belongs to (0-based); dof() for the tip offset
};

/// How a robot's kinematics are corrected, and the corrected forward kinematics.
class KinematicModel {
 public:
  /// The corrections of `nominal`: UR's form when the chain is in DH form, origin corrections
  /// otherwise (KinematicModel::dh_form() says which).
  explicit KinematicModel(const RobotModel& nominal);

  const RobotModel& nominal() const { return nominal_; }
  bool dh_form() const { return dh_form_; }
  int size() const { return static_cast<int>(parameters_.size()); }
  const std::vector<KinematicParameter>& parameters() const { return parameters_; }

  /// The model with corrections p applied (p.size() == size(), std::invalid_argument otherwise).
  RobotModel Apply(const Eigen::VectorXd& p) const;
  /// DH form only: p as UR's four arrays (for calibration.conf), and back.
  DhDeltas ToDhDeltas(const Eigen::VectorXd& p) const;
  Eigen::VectorXd FromDhDeltas(const DhDeltas& deltas) const;

  /// T_root_tip(p, q). When J_p / J_q are given they receive the body-frame Jacobians of the
  /// tip pose (6 x size() and 6 x dof()): T(p + dp, q + dq) = T Exp(J_p dp + J_q dq) to first
  /// order.
  Pose Fk(const Eigen::VectorXd& p, const Eigen::VectorXd& q, Eigen::MatrixXd* J_p = nullptr,
          Eigen::MatrixXd* J_q = nullptr) const;

 private:
  // One factor of the chain: a fixed pose, joint motion `index`, or elementary correction
  // `index` along `axis` (0..2 translation x, y, z; 3..5 rotation about x, y, z).
  struct Factor {
    enum class Type { kFixed, kJoint, kCorrection } type;
    Pose fixed;
    int index = -1;
    int axis = 0;
  };
  RobotModel nominal_;
  bool dh_form_ = false;
  std::vector<KinematicParameter> parameters_;
  std::vector<Factor> chain_;
};

}  // namespace kinecal
