#include "kinecal/sim/gravity_controller.h"

#include <gtest/gtest.h>

#include "kinecal/sim/random.h"
#include "kinecal/sim/simulate.h"
#include "sim_testing.h"

namespace kinecal::sim {
namespace {

// With exact kinematics and the exact payload, the controller's torque equals the generalized
// gravity force of the simulated cell (qfrc_bias at zero velocity) joint by joint.
TEST(GravityController, MatchesCellBiasAtZeroVelocity) {
  const Scenario s = testing::ShortScenario("ideal");
  Cell cell = BuildCell(s);
  Rng rng(9, "gravity_test");
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q1 = testing::RandomJoints(rng, 3.0);
    const Eigen::VectorXd q2 = testing::RandomJoints(rng, 3.0);
    for (int r = 0; r < 2; ++r) {
      const Eigen::VectorXd bias = cell.sim->GravityBias(r, q1, q2);
      const Eigen::VectorXd tau = cell.controllers[r]->Torque(r == 0 ? q1 : q2);
      EXPECT_LT((bias - tau).cwiseAbs().maxCoeff(), 1e-9) << "robot " << r << "\n"
                                                          << bias.transpose() << "\n"
                                                          << tau.transpose();
    }
  }
}

// A payload configured 1 kg heavy adds m g times the flange's horizontal lever at the shoulder.
TEST(GravityController, PayloadErrorShowsAtTheShoulder) {
  Scenario s = testing::ShortScenario("ideal");
  Cell exact = BuildCell(s);
  s.robots[0].payload_error_kg = 1.0;
  Cell heavy = BuildCell(s);
  const Eigen::VectorXd& q = exact.home.q1;
  const Eigen::VectorXd d = heavy.controllers[0]->Torque(q) - exact.controllers[0]->Torque(q);
  // Shoulder-lift axis is horizontal; the coupler's centre is ~0.6 m out horizontally.
  const Pose T_M_E = exact.truth[0].Fk(q);
  const Pose T_M_L1 = exact.truth[0].FkAll(q)[1];
  const Eigen::Vector3d com = T_M_E * Eigen::Vector3d(0, 0, 0.5 * s.coupler.part_length_m[0]);
  const Eigen::Vector3d axis = T_M_L1.rotation().col(2);
  const Eigen::Vector3d f(0, 0, -9.81);
  const double expected = -axis.dot((com - T_M_L1.translation()).cross(f));
  EXPECT_NEAR(d[1], expected, 1e-9);
  EXPECT_GT(std::abs(d[1]), 3.0);
}

}  // namespace
}  // namespace kinecal::sim
