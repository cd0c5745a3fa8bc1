#include "kinecal/sim/gravity_controller.h"

#include "mj_convert.h"

namespace kinecal::sim {

struct GravityController::Impl {
  MjModelPtr m;
  MjDataPtr d;
  Eigen::VectorXd tau;
};

GravityController::GravityController(const std::string& mjcf) : impl_(std::make_unique<Impl>()) {
  impl_->m = LoadMjcfFromString(mjcf, "controller");
  impl_->d = MjDataPtr(mj_makeData(impl_->m.get()));
  impl_->tau = Eigen::VectorXd::Zero(impl_->m->nv);
}

GravityController::~GravityController() = default;

const Eigen::VectorXd& GravityController::Torque(const Eigen::VectorXd& q) {
  const mjModel* m = impl_->m.get();
  mjData* d = impl_->d.get();
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = q[i];
  // qvel stays 0 (mj_makeData zeroes it), so the recursive Newton-Euler bias is gravity only.
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_rne(m, d, 0, d->qfrc_bias);
  for (int i = 0; i < m->nv; ++i) impl_->tau[i] = d->qfrc_bias[i];
  return impl_->tau;
}

}  // namespace kinecal::sim
