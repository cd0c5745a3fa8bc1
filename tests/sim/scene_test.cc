#include "kinecal/sim/scene.h"

#include <gtest/gtest.h>

#include "kinecal/sim/gravity_controller.h"
#include "kinecal/sim/pair_simulator.h"
#include "kinecal/sim/random.h"
#include "kinecal/sim/sim_error.h"
#include "kinecal/sim/simulate.h"
#include "sim_testing.h"

namespace kinecal::sim {
namespace {

using kinecal::testing::PoseNear;

// The generated scene reproduces core's FK of the TRUE robots (with DH deviations) exactly: the
// bodies are built from the same joint origins.
TEST(Scene, MujocoFlangesMatchCoreFkOfTrueModels) {
  const Scenario s = testing::ShortScenario("kinematic_errors");
  Cell cell = BuildCell(s);
  ASSERT_FALSE(cell.true_deltas[0].empty());
  Rng rng(1, "scene_test");
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q1 = testing::RandomJoints(rng, 3.0);
    const Eigen::VectorXd q2 = testing::RandomJoints(rng, 3.0);
    cell.sim->Reset(q1, q2);
    EXPECT_TRUE(PoseNear(cell.sim->T_W_E(0), s.robots[0].T_W_M * cell.truth[0].Fk(q1), 1e-12, 1e-12));
    EXPECT_TRUE(PoseNear(cell.sim->T_W_E(1), s.robots[1].T_W_M * cell.truth[1].Fk(q2), 1e-12, 1e-12));
    // ... and differs from the nominal FK by the deviations (sub-mm, but not zero).
    const PoseError e = PoseDistance(cell.sim->T_W_E(0), s.robots[0].T_W_M * cell.nominal[0].Fk(q1));
    EXPECT_GT(e.translation_m, 1e-5);
    EXPECT_LT(e.translation_m, 2e-2);
  }
}

// Stepping (contacts off) has at most the weld's 6 constraint rows, one friction-loss row per
// joint and one per joint at a limit; the scene's njmax leaves room for twice that (a row beyond
// it would be a MuJoCo warning, reported as a simulation error).
TEST(Scene, ConstraintBufferHoldsTwiceTheRowsSteppingCanHave) {
  const Scenario s = testing::ShortScenario("paper_ur10_pair");
  const CellModels cell = DescribeCell(s);
  const std::string key = "njmax=\"";
  const std::size_t at = cell.mjcf.find(key);
  ASSERT_NE(at, std::string::npos);
  const int njmax = std::stoi(cell.mjcf.substr(at + key.size()));
  const int nv = cell.truth[0].dof() + cell.truth[1].dof();
  EXPECT_GE(njmax, 2 * (6 + 2 * nv));
}

// The weld's explicit relpose is T_E1_E2: at the home configuration (IK-closed) the closure error
// is zero, not the pose at qpos0.
TEST(Scene, WeldTargetIsTheScenarioCoupler) {
  const Scenario s = testing::ShortScenario("paper_ur10_pair");
  Cell cell = BuildCell(s);
  const ClosureError c = cell.sim->Closure();
  // Core's IK converges to 1e-10 m / 1e-10 rad.
  EXPECT_LT(c.translation_m, 3e-10);
  EXPECT_LT(c.rotation_rad, 3e-10);
  const std::string& mjcf = cell.mjcf;
  EXPECT_NE(mjcf.find("relpose=\""), std::string::npos);
  EXPECT_NE(mjcf.find("body1=\"r1_tool0\" body2=\"r2_tool0\""), std::string::npos);
  EXPECT_NE(mjcf.find("name=\"r2_wrist_3_joint\""), std::string::npos);
}

TEST(Scene, ControllerModelLoads) {
  const Scenario s = testing::ShortScenario("ideal");
  const RobotModel model = RobotModel::FromUrdfFile(s.robots[0].urdf_path);
  SceneRobot r{"r1_", model, s.robots[0].urdf_path, Pose(), s.robots[0].damping,
               s.robots[0].frictionloss, s.robots[0].armature, 0.2, 0.0129, 0.032, {}, {}, {}};
  const std::string mjcf = BuildControllerMjcf(r, Eigen::Vector3d(0, 0, -9.81));
  EXPECT_NE(mjcf.find("gravity=\"0 0 -9.8100000000000005\""), std::string::npos);
  EXPECT_EQ(mjcf.find("weld"), std::string::npos);
  // MuJoCo loads it, and its gravity torques are those of an arm: none about the vertical first
  // axis, the shoulder holding the outstretched arm (the UR-10's links: well over 50 N m), and
  // none at all in zero gravity.
  GravityController controller(mjcf);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);  // UR zero: the arm stretched out horizontally
  const Eigen::VectorXd tau = controller.Torque(q);
  ASSERT_EQ(tau.size(), 6);
  EXPECT_NEAR(tau[0], 0.0, 1e-9);
  EXPECT_GT(std::abs(tau[1]), 50.0);
  GravityController zero_g(BuildControllerMjcf(r, Eigen::Vector3d::Zero()));
  EXPECT_NEAR(zero_g.Torque(q).norm(), 0.0, 1e-12);
}

// A compliant joint: the motor hinge on a rotor body, the link on a spring hinge with the given
// stiffness; the two links of a compliant joint (no longer parent and child) excluded from
// contact; the controller's model stays rigid.
TEST(Scene, CompliantJointsAreMotorAndSpringHinges) {
  const Scenario s = LoadScenario(testing::ScenarioPath("paper_ur10_compliant"));
  const CellModels cell = DescribeCell(s);
  for (const char* text : {"<joint name=\"r1_shoulder_lift_joint\"",
                           "<joint name=\"r1_flex_shoulder_lift_joint\" type=\"hinge\"",
                           "stiffness=\"100000\"", "r1_upper_arm_link_rotor",
                           "<exclude body1=\"r1_shoulder_link\" body2=\"r1_upper_arm_link\"/>"}) {
    EXPECT_NE(cell.mjcf.find(text), std::string::npos) << text;
  }
  const GearMode wrist = ResolveGearMode(15000, 0.05, 0.001, 0.3);
  ASSERT_TRUE(wrist.ok);
  EXPECT_NEAR(std::sqrt(15000 / wrist.effective_inertia) * 0.001, kMaxGearOmegaDt, 1e-12);
  // I_eff = a_m I_l / (a_m + I_l) with the link side's armature alone.
  EXPECT_NEAR(0.05 * wrist.link_armature / (0.05 + wrist.link_armature), wrist.effective_inertia,
              1e-12);
  EXPECT_FALSE(ResolveGearMode(1e6, 0.05, 0.001, 0.3).ok);
  SceneRobot controller{"c_", cell.nominal[0], s.robots[0].urdf_path, Pose::Identity(),
                        s.robots[0].damping, s.robots[0].frictionloss, s.robots[0].armature,
                        0.2, 0.0129, 0.032, s.robots[0].joint_stiffness, {}, {}};
  EXPECT_EQ(BuildControllerMjcf(controller, Eigen::Vector3d(0, 0, -9.81)).find("flex_"),
            std::string::npos);
}

TEST(Scene, MujocoRejectionIsATypedError) {
  EXPECT_THROW(PairSimulator("<mujoco><worldbody><body name=\"x\"><geom type=\"nonsense\"/></body></worldbody></mujoco>"),
               SimError);
}

}  // namespace
}  // namespace kinecal::sim
