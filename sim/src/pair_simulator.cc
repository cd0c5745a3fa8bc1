#include "kinecal/sim/pair_simulator.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "kinecal/sim/sim_error.h"
#include "mj_convert.h"

namespace kinecal::sim {
namespace {

constexpr int kRobots = 2;
const char* const kPrefixes[kRobots] = {"r1_", "r2_"};

const char* WarningName(int i) {
  switch (i) {
    case mjWARN_INERTIA: return "singular inertia matrix";
    case mjWARN_CONTACTFULL: return "contact buffer full";
    case mjWARN_CNSTRFULL: return "constraint buffer full";
    case mjWARN_VGEOMFULL: return "visual geom buffer full";
    case mjWARN_BADQPOS: return "bad number in qpos (simulation diverged)";
    case mjWARN_BADQVEL: return "bad number in qvel (simulation diverged)";
    case mjWARN_BADQACC: return "bad number in qacc (simulation diverged)";
    case mjWARN_BADCTRL: return "bad number in ctrl";
    default: return "MuJoCo warning";
  }
}

int BodyId(const mjModel* m, const std::string& name) {
  const int id = mj_name2id(m, mjOBJ_BODY, name.c_str());
  if (id < 0) throw SimError("generated scene has no body '" + name + "'");
  return id;
}

// The relative pose a weld equality holds (body2 in body1), as MuJoCo compiled it: eq_data is
// anchor (3), relpose position (3) and quaternion (4, w first), torquescale.
Pose WeldRelativePose(const mjModel* m, const char* name) {
  const int id = mj_name2id(m, mjOBJ_EQUALITY, name);
  if (id < 0 || m->eq_type[id] != mjEQ_WELD) {
    throw SimError(std::string("generated scene has no weld '") + name + "'");
  }
  const mjtNum* data = m->eq_data + static_cast<std::ptrdiff_t>(id) * mjNEQDATA;
  const Eigen::Quaterniond q(data[6], data[7], data[8], data[9]);
  return Pose::FromQuaternion(q.normalized(), Eigen::Vector3d(data[3], data[4], data[5]));
}

}  // namespace

struct PairSimulator::Impl {
  MjModelPtr m;           // stepped, with contacts off
  MjModelPtr planning_m;  // Collisions(): a copy of m with contacts on; never stepped or changed
  MjDataPtr d;
  MjDataPtr scratch;  // planning and bias queries; never stepped
  Pose T_E1_E2;
  int flange_body[kRobots] = {-1, -1};
  int hand_body = -1;  // the body the operator holds (robot 1's coupler half)
  // Per robot and joint: the motor-side dof (what q() reads and SetJointTorques drives) and the
  // link-side dof of a compliant joint (-1 when the joint is rigid). Every joint is a hinge, so
  // a dof index is also its qpos index.
  std::vector<int> motor_dof[kRobots], flex_dof[kRobots];
  int dofs[kRobots] = {0, 0};
  /// qpos of both robots' motor sides = (q1, q2), link sides at rest (no deflection).
  void SetConfiguration(mjData* data, const Eigen::VectorXd& q1, const Eigen::VectorXd& q2) const {
    const Eigen::VectorXd* qs[kRobots] = {&q1, &q2};
    for (int r = 0; r < kRobots; ++r) {
      for (int i = 0; i < dofs[r]; ++i) data->qpos[motor_dof[r][i]] = (*qs[r])[i];
    }
  }
  int warnings_seen[mjNWARNING] = {};
  long steps = 0;
};

PairSimulator::PairSimulator(const std::string& mjcf) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.m = LoadMjcfFromString(mjcf, "pair");
  s.d = MjDataPtr(mj_makeData(s.m.get()));
  s.scratch = MjDataPtr(mj_makeData(s.m.get()));
  mjModel* m = s.m.get();
  s.T_E1_E2 = WeldRelativePose(m, "coupler_weld");
  if (m->nq != m->nv) throw SimError("generated scene has non-hinge joints");
  for (int r = 0; r < kRobots; ++r) {
    s.flange_body[r] = BodyId(m, std::string(kPrefixes[r]) + "tool0");
    const std::string prefix = kPrefixes[r], flex = prefix + "flex_";
    for (int j = 0; j < m->njnt; ++j) {
      const char* name = mj_id2name(m, mjOBJ_JOINT, j);
      if (!name || std::string(name).rfind(prefix, 0) != 0 || std::string(name).rfind(flex, 0) == 0) {
        continue;
      }
      s.motor_dof[r].push_back(m->jnt_dofadr[j]);
      const int f = mj_name2id(m, mjOBJ_JOINT, (flex + (name + prefix.size())).c_str());
      s.flex_dof[r].push_back(f >= 0 ? m->jnt_dofadr[f] : -1);
    }
    s.dofs[r] = static_cast<int>(s.motor_dof[r].size());
  }
  const int coupler = mj_name2id(m, mjOBJ_BODY, "r1_coupler");
  s.hand_body = coupler >= 0 ? coupler : s.flange_body[0];
  // Contacts only matter for planning queries; stepping without them is faster and the arms are
  // kept apart by planning. The flags of each model are set here, once: the const queries below
  // never write a model.
  s.planning_m = MjModelPtr(mj_copyModel(nullptr, m));
  if (!s.planning_m) throw SimError("MuJoCo could not copy the generated scene");
  s.planning_m->opt.disableflags &= ~mjDSBL_CONTACT;
  m->opt.disableflags |= mjDSBL_CONTACT;
  mj_forward(m, s.d.get());
}

PairSimulator::~PairSimulator() = default;

int PairSimulator::dof(int robot) const { return impl_->dofs[robot]; }
const Pose& PairSimulator::T_E1_E2() const { return impl_->T_E1_E2; }
double PairSimulator::time() const { return impl_->d->time; }
double PairSimulator::timestep() const { return impl_->m->opt.timestep; }
long PairSimulator::steps() const { return impl_->steps; }

void PairSimulator::Reset(const Eigen::VectorXd& q1, const Eigen::VectorXd& q2) {
  Impl& s = *impl_;
  mj_resetData(s.m.get(), s.d.get());
  s.SetConfiguration(s.d.get(), q1, q2);
  mj_forward(s.m.get(), s.d.get());
  for (int i = 0; i < mjNWARNING; ++i) s.warnings_seen[i] = s.d->warning[i].number;
  s.steps = 0;
}

namespace {

Eigen::VectorXd Gather(const mjtNum* x, const std::vector<int>& dofs) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(dofs.size()));
  for (std::size_t i = 0; i < dofs.size(); ++i) v[static_cast<Eigen::Index>(i)] = x[dofs[i]];
  return v;
}

}  // namespace

Eigen::VectorXd PairSimulator::q(int robot) const {
  return Gather(impl_->d->qpos, impl_->motor_dof[robot]);
}

Eigen::VectorXd PairSimulator::qvel(int robot) const {
  return Gather(impl_->d->qvel, impl_->motor_dof[robot]);
}

Eigen::VectorXd PairSimulator::deflection(int robot) const {
  const Impl& s = *impl_;
  Eigen::VectorXd v = Eigen::VectorXd::Zero(s.dofs[robot]);
  for (int i = 0; i < s.dofs[robot]; ++i) {
    if (s.flex_dof[robot][i] >= 0) v[i] = s.d->qpos[s.flex_dof[robot][i]];
  }
  return v;
}

Pose PairSimulator::T_W_E(int robot) const {
  return BodyPoseFromMj(impl_->d.get(), impl_->flange_body[robot]);
}

void PairSimulator::FlangeFrame(int robot, Eigen::Matrix3d* R_W_E, Eigen::Vector3d* p_W_E) const {
  const int b = impl_->flange_body[robot];
  *R_W_E = MatFromMj(impl_->d->xmat + 9 * b);
  *p_W_E = VecFromMj(impl_->d->xpos + 3 * b);
}

void PairSimulator::FlangeVelocity(const Eigen::Vector3d& p_W, Eigen::Vector3d* v_W,
                                   Eigen::Vector3d* w_W) const {
  const Impl& s = *impl_;
  mjtNum rot_lin[6];  // MuJoCo order: [angular; linear] at the body frame origin, world axes
  mj_objectVelocity(s.m.get(), s.d.get(), mjOBJ_XBODY, s.flange_body[0], rot_lin, 0);
  *w_W = VecFromMj(rot_lin);
  const Eigen::Vector3d o_W = VecFromMj(s.d->xpos + 3 * s.flange_body[0]);
  *v_W = VecFromMj(rot_lin + 3) + w_W->cross(p_W - o_W);
}

void PairSimulator::SetJointTorques(int robot, const Eigen::VectorXd& tau) {
  Impl& s = *impl_;
  for (int i = 0; i < s.dofs[robot]; ++i) s.d->qfrc_applied[s.motor_dof[robot][i]] = tau[i];
}

void PairSimulator::SetHandWrench(const Eigen::Vector3d& f_W, const Eigen::Vector3d& tau_W,
                                  const Eigen::Vector3d& p_W) {
  Impl& s = *impl_;
  // xfrc_applied is [force; torque] at the body's centre of mass, world axes.
  mjtNum* x = s.d->xfrc_applied + 6 * s.hand_body;
  const Eigen::Vector3d com_W = VecFromMj(s.d->xipos + 3 * s.hand_body);
  const Eigen::Vector3d torque_com = tau_W + (p_W - com_W).cross(f_W);
  for (int i = 0; i < 3; ++i) {
    x[i] = f_W[i];
    x[3 + i] = torque_com[i];
  }
}

void PairSimulator::ClearHandWrench() {
  mjtNum* x = impl_->d->xfrc_applied + 6 * impl_->hand_body;
  for (int i = 0; i < 6; ++i) x[i] = 0.0;
}

StepStatus PairSimulator::Step() {
  Impl& s = *impl_;
  const double t = s.d->time;
  mj_step(s.m.get(), s.d.get());
  ++s.steps;
  StepStatus status;
  for (int i = 0; i < mjNWARNING; ++i) {
    if (s.d->warning[i].number != s.warnings_seen[i]) {
      s.warnings_seen[i] = s.d->warning[i].number;
      std::ostringstream msg;
      msg << "MuJoCo warning at t = " << t << " s: " << WarningName(i) << " (info "
          << s.d->warning[i].lastinfo << ")";
      status.ok = false;
      status.message = msg.str();
      return status;
    }
  }
  for (int i = 0; i < s.m->nq; ++i) {
    if (!std::isfinite(s.d->qpos[i]) || !std::isfinite(s.d->qvel[i])) {
      std::ostringstream msg;
      msg << "non-finite state at t = " << t << " s (dof " << i << ")";
      status.ok = false;
      status.message = msg.str();
      return status;
    }
  }
  return status;
}

ClosureError PairSimulator::Closure() const {
  Eigen::Matrix3d R_W_E1, R_W_E2;
  Eigen::Vector3d p_W_E1, p_W_E2;
  FlangeFrame(0, &R_W_E1, &p_W_E1);
  FlangeFrame(1, &R_W_E2, &p_W_E2);
  const Pose& T_E1_E2 = impl_->T_E1_E2;
  // inverse(T_E1_E2) * inverse(T_W_E1) * T_W_E2, in plain matrices.
  const Eigen::Matrix3d R_err = T_E1_E2.rotation().transpose() * R_W_E1.transpose() * R_W_E2;
  const Eigen::Vector3d p_E1_E2 = R_W_E1.transpose() * (p_W_E2 - p_W_E1);
  return {(p_E1_E2 - T_E1_E2.translation()).norm(), RotationAngle(R_err)};
}

Eigen::VectorXd PairSimulator::GravityBias(int robot, const Eigen::VectorXd& q1,
                                           const Eigen::VectorXd& q2) const {
  const Impl& s = *impl_;
  mjData* d = s.scratch.get();
  mj_resetData(s.m.get(), d);
  s.SetConfiguration(d, q1, q2);
  mj_kinematics(s.m.get(), d);
  mj_comPos(s.m.get(), d);
  mj_rne(s.m.get(), d, 0, d->qfrc_bias);
  return Gather(d->qfrc_bias, s.motor_dof[robot]);
}

CollisionReport PairSimulator::Collisions(const Eigen::VectorXd& q1,
                                          const Eigen::VectorXd& q2) const {
  const Impl& s = *impl_;
  const mjModel* m = s.planning_m.get();
  mjData* d = s.scratch.get();  // made from s.m, of which planning_m is a copy: the same sizes
  mj_resetData(m, d);
  s.SetConfiguration(d, q1, q2);
  mj_kinematics(m, d);
  mj_collision(m, d);
  CollisionReport report;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.dist >= 0.0) continue;
    if (report.contacts++ == 0) {
      const char* b1 = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[c.geom1]);
      const char* b2 = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[c.geom2]);
      report.first_pair = std::string(b1 ? b1 : "?") + " / " + (b2 ? b2 : "?");
    }
  }
  return report;
}

}  // namespace kinecal::sim
