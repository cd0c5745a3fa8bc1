#include "kinecal/sim/reach.h"

#include <Eigen/SVD>

namespace kinecal::sim {

bool WithinLimits(const RobotModel& model, const Eigen::VectorXd& q, double margin_rad) {
  for (int i = 0; i < model.dof(); ++i) {
    const JointInfo& j = model.joints()[i];
    if (q[i] < j.lower + margin_rad || q[i] > j.upper - margin_rad) return false;
  }
  return true;
}

double MinSingularValue(const RobotModel& model, const Eigen::VectorXd& q) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(model.Jacobian(q)).singularValues().minCoeff();
}

}  // namespace kinecal::sim
