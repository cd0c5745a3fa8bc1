#include "kinecal/sim/cell_init.h"

#include <gtest/gtest.h>

#include "kinecal/input_error.h"
#include "kinecal/robot_model.h"
#include "kinecal/sim/random.h"
#include "kinecal/sim/scenario.h"
#include "kinecal/sim/simulate.h"
#include "sim_testing.h"

namespace kinecal::sim {
namespace {

using kinecal::testing::PoseNear;
using kinecal::testing::SourcePath;

CellPlacement Placement(const Pose& T_W_M2) {
  CellPlacement p;
  p.name = "facing";
  for (int i = 0; i < 2; ++i) {
    p.urdf[i] = p.urdf_resolved[i] = SourcePath("models/ur10/ur10.urdf");
  }
  p.T_W_M = {Pose::Identity(), T_W_M2};
  p.coupler_file = p.coupler_file_resolved = SourcePath("models/couplers/destaco_tp30.yaml");
  p.poses = 10;
  return p;
}

Pose Base(double x, double y, double yaw_deg) {
  return Pose::Translation(Eigen::Vector3d(x, y, 0)) * Pose::RotZ(yaw_deg * M_PI / 180);
}

// Facing, side by side and at 90 degrees: the scenario loads, its home is reached by both arms
// (robot 2 through the coupler) from the seeds it writes, and the coupler is the halves end to
// end with flange 2 facing flange 1.
TEST(CellInit, WritesALoadableScenarioWhoseHomeBothArmsReach) {
  for (const Pose& base2 : {Base(1.4, 0, 180), Base(0, 1.2, 0), Base(1.0, 1.0, -90)}) {
    SCOPED_TRACE(base2.translation().transpose());
    const CellInit cell = InitScenario(Placement(base2));
    const Scenario s = ParseScenario(cell.yaml, "init.yaml", ".");
    EXPECT_EQ(s.name, "facing");
    EXPECT_EQ(s.op.calibration.poses, 10);
    EXPECT_EQ(s.op.evaluation.poses, 6);
    EXPECT_FALSE(s.has_pipeline);
    EXPECT_NEAR(s.coupler.T_E1_E2.translation().z(), 0.0258, 1e-12);
    EXPECT_TRUE(PoseNear(s.op.T_W_E1_home, cell.T_W_E1_home, 1e-9, 1e-9));
    for (int i = 0; i < 2; ++i) {
      const RobotModel model = RobotModel::FromUrdfFile(s.robots[i].urdf_path);
      const Pose T_W_E = i == 0 ? s.op.T_W_E1_home : s.op.T_W_E1_home * s.coupler.T_E1_E2;
      EXPECT_TRUE(PoseNear(s.robots[i].T_W_M * model.Fk(s.robots[i].q_seed), T_W_E, 1e-5, 1e-5));
    }
    // The ranges written are those surveyed, and the survey holds for the file as loaded: the
    // same draws from the same stream are reachable in the cell the simulation builds from it.
    EXPECT_EQ(cell.survey.draws, 100);
    EXPECT_GE(cell.survey.fraction(), 0.6) << cell.survey.commonest_failure;
    EXPECT_NEAR(s.op.max_translation_m, 0.12 * cell.range_scale, 1e-12);
    EXPECT_NEAR(s.op.max_rotation_rad, 35 * M_PI / 180 * cell.range_scale, 1e-12);
    EXPECT_NE(cell.yaml.find(std::to_string(cell.survey.valid) + " are reachable from home"),
              std::string::npos);
    const Cell built = BuildCell(s);
    EXPECT_EQ(built.sim->Collisions(built.home.q1, built.home.q2).contacts, 0);
    Rng rng(s.seed, "init/targets");
    EXPECT_EQ(SurveyTargets(MakePlanningCell(built, s), s.op, built.home, rng, 100).valid,
              cell.survey.valid);
  }
}

// Two UR-10s 0.7 m apart: the usual ranges reach out of the joined workspace at every home, so
// init shrinks them until most targets are reachable, and says so in the file.
TEST(CellInit, RangesShrinkWhereTheUsualOnesLeaveTheWorkspace) {
  const CellInit cell = InitScenario(Placement(Base(0.7, 0, 180)));
  EXPECT_LT(cell.range_scale, 1.0);
  EXPECT_GE(cell.survey.fraction(), 0.6);
  EXPECT_NE(cell.yaml.find("are scaled by"), std::string::npos);
  const Scenario s = ParseScenario(cell.yaml, "init.yaml", ".");
  EXPECT_NEAR(s.op.max_translation_m, 0.12 * cell.range_scale, 1e-12);
  const Cell built = BuildCell(s);
  // The usual ranges at the home chosen leave most targets out of reach.
  OperatorSpec usual = s.op;
  usual.max_rotation_rad = 35 * M_PI / 180;
  usual.min_rotation_rad = 10 * M_PI / 180;
  usual.max_translation_m = 0.12;
  Rng rng(s.seed, "init/targets");
  const TargetSurvey at_usual =
      SurveyTargets(MakePlanningCell(built, s), usual, built.home, rng, 100);
  EXPECT_LT(at_usual.fraction(), 0.6);
  EXPECT_LT(at_usual.valid, cell.survey.valid);
  EXPECT_FALSE(at_usual.commonest_failure.empty());
}

TEST(CellInit, NoReachableCoupledPoseSaysWhy) {
  try {
    InitScenario(Placement(Base(5.0, 0, 180)));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "--base2");
    EXPECT_NE(std::string(e.what()).find("out of reach"), std::string::npos) << e.what();
  }
  EXPECT_THROW(InitScenario(Placement(Base(0.1, 0, 180))), InputError);
}

}  // namespace
}  // namespace kinecal::sim
