#include "kinecal/kinematic_model.h"

#include <stdexcept>

namespace kinecal {
namespace {

constexpr const char* kAxisNames[6] = {"x", "y", "z", "rx", "ry", "rz"};

// Elementary motion along `axis` (0..2 translation, 3..5 rotation) by `value`.
Pose Elementary(int axis, double value) {
  if (axis < 3) {
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    t[axis] = value;
    return Pose::Translation(t);
  }
  return Pose::AngleAxis(value, Eigen::Vector3d::Unit(axis - 3));
}

Vector6d UnitTwist(int axis) {
  Vector6d xi = Vector6d::Zero();
  xi[axis] = 1.0;
  return xi;
}

bool InDhForm(const RobotModel& m) {
  for (const JointInfo& j : m.joints()) {
    if (j.type != JointInfo::Type::kRevolute || (j.axis - Eigen::Vector3d::UnitZ()).norm() > 1e-9) {
      return false;
    }
  }
  return m.dof() > 0;
}

}  // namespace

KinematicModel::KinematicModel(const RobotModel& nominal)
    : nominal_(nominal), dh_form_(InDhForm(nominal)) {
  const int n = nominal.dof();
  auto add_correction = [&](int axis, const std::string& name, int joint) {
    chain_.push_back({Factor::Type::kCorrection, Pose(), size(), axis});
    parameters_.push_back({name, axis < 3, joint});
  };
  if (dh_form_) {
    // Parameters in UR's order: delta_theta[0..n), delta_a, delta_d, delta_alpha; the chain
    // is built joint by joint, so the factors refer to the parameters by index.
    for (const char* kind : {"delta_theta", "delta_a", "delta_d", "delta_alpha"}) {
      const bool length = std::string(kind) == "delta_a" || std::string(kind) == "delta_d";
      for (int i = 0; i < n; ++i) {
        parameters_.push_back({std::string(kind) + "[" + std::to_string(i) + "]", length, i});
      }
    }
    auto theta = [](int i) { return i; };
    auto a = [n](int i) { return n + i; };
    auto d = [n](int i) { return 2 * n + i; };
    auto alpha = [n](int i) { return 3 * n + i; };
    for (int i = 0; i < n; ++i) {
      if (i > 0) {
        chain_.push_back({Factor::Type::kCorrection, Pose(), a(i - 1), 0});
        chain_.push_back({Factor::Type::kCorrection, Pose(), alpha(i - 1), 3});
      }
      chain_.push_back({Factor::Type::kFixed, nominal.joints()[i].T_parent_joint, -1, 0});
      chain_.push_back({Factor::Type::kCorrection, Pose(), d(i), 2});
      chain_.push_back({Factor::Type::kCorrection, Pose(), theta(i), 5});
      chain_.push_back({Factor::Type::kJoint, Pose(), i, 0});
    }
    chain_.push_back({Factor::Type::kCorrection, Pose(), a(n - 1), 0});
    chain_.push_back({Factor::Type::kCorrection, Pose(), alpha(n - 1), 3});
    chain_.push_back({Factor::Type::kFixed, nominal.T_last_tip(), -1, 0});
  } else {
    for (int i = 0; i < n; ++i) {
      chain_.push_back({Factor::Type::kFixed, nominal.joints()[i].T_parent_joint, -1, 0});
      for (int axis = 0; axis < 6; ++axis) {
        add_correction(axis, nominal.joints()[i].name + ".origin." + kAxisNames[axis], i);
      }
      chain_.push_back({Factor::Type::kJoint, Pose(), i, 0});
    }
    chain_.push_back({Factor::Type::kFixed, nominal.T_last_tip(), -1, 0});
    for (int axis = 0; axis < 6; ++axis) {
      add_correction(axis, nominal.tip_link() + ".origin." + kAxisNames[axis], n);
    }
  }
}

RobotModel KinematicModel::Apply(const Eigen::VectorXd& p) const {
  if (p.size() != size()) {
    throw std::invalid_argument("KinematicModel::Apply: " + std::to_string(p.size()) +
                                " corrections for a model with " + std::to_string(size()));
  }
  if (dh_form_) return nominal_.WithDhDeltas(ToDhDeltas(p));
  const int n = nominal_.dof();
  std::vector<Pose> origins;
  for (int i = 0; i < n; ++i) {
    Pose T = nominal_.joints()[i].T_parent_joint;
    for (int axis = 0; axis < 6; ++axis) T = T * Elementary(axis, p[6 * i + axis]);
    origins.push_back(T);
  }
  Pose tip = nominal_.T_last_tip();
  for (int axis = 0; axis < 6; ++axis) tip = tip * Elementary(axis, p[6 * n + axis]);
  return nominal_.WithJointOrigins(origins, tip);
}

DhDeltas KinematicModel::ToDhDeltas(const Eigen::VectorXd& p) const {
  if (!dh_form_) {
    throw std::invalid_argument("KinematicModel::ToDhDeltas: model '" + nominal_.name() +
                                "' is not in DH form");
  }
  if (p.size() != size()) throw std::invalid_argument("KinematicModel::ToDhDeltas: wrong size");
  const int n = nominal_.dof();
  DhDeltas d;
  for (int i = 0; i < n; ++i) {
    d.delta_theta.push_back(p[i]);
    d.delta_a.push_back(p[n + i]);
    d.delta_d.push_back(p[2 * n + i]);
    d.delta_alpha.push_back(p[3 * n + i]);
  }
  return d;
}

Eigen::VectorXd KinematicModel::FromDhDeltas(const DhDeltas& deltas) const {
  const size_t n = static_cast<size_t>(nominal_.dof());
  if (!dh_form_ || deltas.delta_theta.size() != n || deltas.delta_a.size() != n ||
      deltas.delta_d.size() != n || deltas.delta_alpha.size() != n) {
    throw std::invalid_argument("KinematicModel::FromDhDeltas: model '" + nominal_.name() +
                                "' is not in DH form or the deltas have the wrong size");
  }
  Eigen::VectorXd p(size());
  for (size_t i = 0; i < n; ++i) {
    p[i] = deltas.delta_theta[i];
    p[n + i] = deltas.delta_a[i];
    p[2 * n + i] = deltas.delta_d[i];
    p[3 * n + i] = deltas.delta_alpha[i];
  }
  return p;
}

Pose KinematicModel::Fk(const Eigen::VectorXd& p, const Eigen::VectorXd& q, Eigen::MatrixXd* J_p,
                        Eigen::MatrixXd* J_q) const {
  if (p.size() != size() || q.size() != nominal_.dof()) {
    throw std::invalid_argument("KinematicModel::Fk: model '" + nominal_.name() + "' takes " +
                                std::to_string(size()) + " corrections and " +
                                std::to_string(nominal_.dof()) + " joint values");
  }
  const bool derivatives = J_p != nullptr || J_q != nullptr;
  // Forward pass; after each correction or joint factor, remember the pose reached so far.
  std::vector<Pose> after;
  if (derivatives) after.reserve(chain_.size());
  Pose T = Pose::Identity();
  for (const Factor& f : chain_) {
    switch (f.type) {
      case Factor::Type::kFixed:
        T = T * f.fixed;
        break;
      case Factor::Type::kCorrection:
        T = T * Elementary(f.axis, p[f.index]);
        break;
      case Factor::Type::kJoint: {
        const JointInfo& j = nominal_.joints()[f.index];
        T = T * (j.type == JointInfo::Type::kPrismatic ? Pose::Translation(j.axis * q[f.index])
                                                        : Pose::AngleAxis(q[f.index], j.axis));
        break;
      }
    }
    if (derivatives) after.push_back(T);
  }
  if (!derivatives) return T;
  if (J_p) J_p->setZero(6, size());
  if (J_q) J_q->setZero(6, nominal_.dof());
  const Pose T_tip_root = T.inverse();
  for (size_t k = 0; k < chain_.size(); ++k) {
    const Factor& f = chain_[k];
    if (f.type == Factor::Type::kFixed) continue;
    // A unit motion right after factor k, carried to the tip: Ad(T_tip_k) xi.
    const Eigen::Matrix<double, 6, 6> Ad = Adjoint(T_tip_root * after[k]);
    if (f.type == Factor::Type::kCorrection && J_p) {
      J_p->col(f.index) = Ad * UnitTwist(f.axis);
    } else if (f.type == Factor::Type::kJoint && J_q) {
      const JointInfo& j = nominal_.joints()[f.index];
      Vector6d xi = Vector6d::Zero();
      if (j.type == JointInfo::Type::kPrismatic) {
        xi.head<3>() = j.axis;
      } else {
        xi.tail<3>() = j.axis;
      }
      J_q->col(f.index) = Ad * xi;
    }
  }
  return T;
}

}  // namespace kinecal
