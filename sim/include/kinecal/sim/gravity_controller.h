// Gravity compensation as a UR controller does it in freedrive: with its own (nominal) model and
// its configured payload, which may differ from the real arm and coupler.
#pragma once

#include <memory>
#include <string>

#include <Eigen/Core>

namespace kinecal::sim {

/// A robot controller's gravity model: a single-robot MuJoCo model (BuildControllerMjcf) whose
/// qfrc_bias at zero velocity is the torque the controller applies.
class GravityController {
 public:
  explicit GravityController(const std::string& mjcf);
  ~GravityController();
  GravityController(const GravityController&) = delete;
  GravityController& operator=(const GravityController&) = delete;
  /// Torques compensating gravity at q [N m].
  const Eigen::VectorXd& Torque(const Eigen::VectorXd& q);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kinecal::sim
