#include "kinecal/sim/pair_simulator.h"

#include <gtest/gtest.h>

#include <limits>

#include "kinecal/sim/sim_error.h"
#include "kinecal/sim/simulate.h"
#include "sim_testing.h"

namespace kinecal::sim {
namespace {

constexpr int kControlEvery = 8;  // 125 Hz controllers at dt = 1 ms

// Runs the released pair (no hand) with both controllers compensating gravity at 125 Hz.
// Returns the largest flange-1 displacement from the start [m]; fails the test on any warning.
double RunReleased(Cell& cell, int steps, ClosureError* worst_closure) {
  PairSimulator& sim = *cell.sim;
  const Eigen::Vector3d p0 = sim.T_W_E(0).translation();
  double max_disp = 0.0;
  for (int k = 0; k < steps; ++k) {
    if (k % kControlEvery == 0) {
      for (int r = 0; r < 2; ++r) sim.SetJointTorques(r, cell.controllers[r]->Torque(sim.q(r)));
    }
    const StepStatus st = sim.Step();
    EXPECT_TRUE(st.ok) << st.message;
    if (!st.ok) break;
    max_disp = std::max(max_disp, (sim.T_W_E(0).translation() - p0).norm());
    const ClosureError c = sim.Closure();
    worst_closure->translation_m = std::max(worst_closure->translation_m, c.translation_m);
    worst_closure->rotation_rad = std::max(worst_closure->rotation_rad, c.rotation_rad);
  }
  return max_disp;
}

// Freedrive with friction: a released pair stays where it was left, even though each controller
// compensates gravity with its nominal model of a deviating arm.
TEST(PairSimulator, ReleasedPairStaysPutFor10s) {
  const Scenario s = testing::ShortScenario("paper_ur10_pair");
  Cell cell = BuildCell(s);
  ClosureError closure;
  const double disp = RunReleased(cell, 10000, &closure);
  EXPECT_LT(disp, 1e-4) << "released pair moved " << disp * 1e3 << " mm in 10 s";
  EXPECT_LT(closure.translation_m, 1e-6);
  EXPECT_LT(closure.rotation_rad, 1e-5);
  RecordProperty("drift_um", std::to_string(disp * 1e6));
  RecordProperty("closure_rest_um", std::to_string(closure.translation_m * 1e6));
}

// Joint compliance: released, the links settle turned against the motor side by about the load
// they carry over the gear stiffness (the shoulder holds the arm: tens of N m), which the motor
// side (q(), the encoder's) does not show; the flange is where the true model puts it at the
// link angles q + deflection, not at q.
TEST(PairSimulator, CompliantJointsDeflectUnderLoadUnseenByTheMotorSide) {
  const Scenario s = testing::ShortScenario("paper_ur10_compliant");
  ASSERT_TRUE(s.robots[0].compliant());
  Cell cell = BuildCell(s);
  ClosureError closure;
  RunReleased(cell, 2000, &closure);
  PairSimulator& sim = *cell.sim;
  EXPECT_LT(closure.translation_m, 1e-5);
  const Eigen::VectorXd q = sim.q(0), deflection = sim.deflection(0);
  const double k_shoulder = s.robots[0].joint_stiffness[1];
  // The shoulder carries the arm against gravity: 20-300 N m for a UR-10 with a coupler.
  EXPECT_GT(std::abs(deflection[1]) * k_shoulder, 20.0) << deflection.transpose();
  EXPECT_LT(std::abs(deflection[1]) * k_shoulder, 300.0) << deflection.transpose();
  // The gravity torque the controller applies on the motor side is what the spring carries.
  const Eigen::VectorXd tau = cell.controllers[0]->Torque(q);
  EXPECT_NEAR(-deflection[1] * k_shoulder, tau[1], 0.15 * std::abs(tau[1]) + 2.0)
      << "deflection " << deflection.transpose() << " torque " << tau.transpose();
  const Pose T_W_E1 = sim.T_W_E(0);
  const Pose at_links = s.robots[0].T_W_M * cell.truth[0].Fk(q + deflection);
  const Pose at_motor = s.robots[0].T_W_M * cell.truth[0].Fk(q);
  const double err_links = (at_links.translation() - T_W_E1.translation()).norm();
  const double err_motor = (at_motor.translation() - T_W_E1.translation()).norm();
  EXPECT_LT(err_links, 1e-5);
  EXPECT_GT(err_motor, 2e-4) << "the deflection must be visible at the flange";
  // A rigid scenario has no deflection.
  Cell rigid = BuildCell(testing::ShortScenario("paper_ur10_pair"));
  EXPECT_EQ(rigid.sim->deflection(0).norm(), 0.0);
}

// Without friction and with the payload configured 2 kg light, the released pair sags: the
// friction above is what holds it, not a lucky balance.
TEST(PairSimulator, WrongPayloadWithoutFrictionSags) {
  Scenario s = testing::ShortScenario("ideal");
  for (RobotSpec& r : s.robots) {
    std::fill(r.frictionloss.begin(), r.frictionloss.end(), 0.0);
    r.payload_error_kg = -2.0;
  }
  Cell cell = BuildCell(s);
  ClosureError closure;
  const double disp = RunReleased(cell, 1000, &closure);
  EXPECT_GT(disp, 1e-3);
}

TEST(PairSimulator, NonFiniteTorqueStopsWithAMessage) {
  const Scenario s = testing::ShortScenario("ideal");
  Cell cell = BuildCell(s);
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(6);
  tau[1] = std::numeric_limits<double>::quiet_NaN();
  cell.sim->SetJointTorques(0, tau);
  const StepStatus st = cell.sim->Step();
  EXPECT_FALSE(st.ok);
  EXPECT_NE(st.message.find("t = 0"), std::string::npos) << st.message;
}

TEST(PairSimulator, CollisionQueryFindsFoldedArm) {
  const Scenario s = testing::ShortScenario("ideal");
  Cell cell = BuildCell(s);
  EXPECT_EQ(cell.sim->Collisions(cell.home.q1, cell.home.q2).contacts, 0);
  Eigen::VectorXd folded = cell.home.q1;
  folded[2] = 3.0;  // elbow folded back onto the upper arm
  const CollisionReport c = cell.sim->Collisions(folded, cell.home.q2);
  EXPECT_GT(c.contacts, 0);
  EXPECT_FALSE(c.first_pair.empty());
  // The query leaves the simulation state alone.
  EXPECT_LT((cell.sim->q(0) - cell.home.q1).norm(), 1e-15);
}

// The coupled pose has one source inside the simulation: the loaded model's weld, which is the
// scenario's coupler (through the generated MJCF's relpose) and what Closure() measures against.
TEST(PairSimulator, TheCouplerIsTheLoadedWeldsPose) {
  const Scenario s = testing::ShortScenario("mixed_ur5e_ur10");
  Cell cell = BuildCell(s);
  const Pose& weld = cell.sim->T_E1_E2();
  EXPECT_LT((weld.translation() - s.coupler.T_E1_E2.translation()).norm(), 1e-15);
  EXPECT_LT(RotationAngle(weld.rotation().transpose() * s.coupler.T_E1_E2.rotation()), 1e-12);
  // At home the pair is closed: the closure against the weld is at the weld's softness only.
  cell.sim->Reset(cell.home.q1, cell.home.q2);
  EXPECT_LT(cell.sim->Closure().translation_m, 1e-6);

  std::string no_weld = cell.mjcf;
  const std::size_t begin = no_weld.find("<equality>");
  const std::size_t end = no_weld.find("</equality>");
  ASSERT_NE(begin, std::string::npos);
  no_weld.erase(begin, end + std::string("</equality>").size() - begin);
  try {
    PairSimulator unwelded(no_weld);
    ADD_FAILURE() << "a scene without the coupler weld was accepted";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("no weld 'coupler_weld'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kinecal::sim
