#include "scene_decor.h"

#include <gtest/gtest.h>

#include "kinecal/render/render_error.h"
#include "mj_convert.h"
#include "render_testing.h"

namespace kinecal::render {
namespace {

TEST(SceneDecor, DecoratedSceneLoadsWithFloorAndOffscreenSize) {
  const sim::Scenario s = sim::LoadScenario(testing::PaperScenarioPath());
  const sim::Cell cell = sim::BuildCell(s);
  DecorSpec spec;
  spec.width = 321;
  spec.height = 123;
  const sim::MjModelPtr m = sim::LoadMjcfFromString(DecorateMjcf(cell.mjcf, spec), "decor.xml");
  EXPECT_EQ(m->vis.global.offwidth, 321);
  EXPECT_EQ(m->vis.global.offheight, 123);
  const int floor = mj_name2id(m.get(), mjOBJ_GEOM, kFloorGeom);
  ASSERT_GE(floor, 0);
  EXPECT_EQ(m->geom_type[floor], mjGEOM_PLANE);
  EXPECT_EQ(m->geom_group[floor], kFloorGroup);
  EXPECT_EQ(m->geom_contype[floor], 0);  // never in contact queries
  EXPECT_EQ(m->geom_conaffinity[floor], 0);
  // The physics is unchanged: same bodies and joints as the simulator's scene.
  const sim::MjModelPtr plain = sim::LoadMjcfFromString(cell.mjcf, "plain.xml");
  EXPECT_EQ(m->nbody, plain->nbody);
  EXPECT_EQ(m->njnt, plain->njnt);
  EXPECT_EQ(m->ngeom, plain->ngeom + 1);
}

TEST(SceneDecor, RejectsTextWithoutWorldbodyOrWithVisual) {
  EXPECT_THROW(DecorateMjcf("<mujoco/>", {}), RenderError);
  EXPECT_THROW(DecorateMjcf("<mujoco><visual/><worldbody/></mujoco>", {}), RenderError);
  EXPECT_THROW(DecorateMjcf("<mujoco><statistic extent=\"1\"/><worldbody/></mujoco>", {}),
               RenderError);
}

// The extent is the decoration's, not computed from where the bases stand: clip planes and the
// render context do not change from cell to cell.
TEST(SceneDecor, ExtentIsFixedWhereverTheBasesStand) {
  sim::Scenario s = sim::LoadScenario(testing::PaperScenarioPath());
  const sim::MjModelPtr a =
      sim::LoadMjcfFromString(DecorateMjcf(sim::DescribeCell(s).mjcf, {}), "a.xml");
  const sim::MjModelPtr computed = sim::LoadMjcfFromString(sim::DescribeCell(s).mjcf, "c.xml");
  s.robots[1].T_W_M = Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(2.5, 0.4, 0.0));
  const sim::MjModelPtr b =
      sim::LoadMjcfFromString(DecorateMjcf(sim::DescribeCell(s).mjcf, {}), "b.xml");
  const sim::MjModelPtr computed_b = sim::LoadMjcfFromString(sim::DescribeCell(s).mjcf, "d.xml");
  EXPECT_NE(computed->stat.extent, computed_b->stat.extent);  // MuJoCo's own would move
  EXPECT_EQ(a->stat.extent, b->stat.extent);
  EXPECT_GT(a->stat.extent, 1.0);
}

TEST(SceneDecor, ClassifiesTheUr10Visuals) {
  const std::string urdf = kinecal::testing::SourcePath("models/ur10/ur10.urdf");
  const RobotModel model = RobotModel::FromUrdfFile(urdf);
  const std::vector<sim::LinkData> links =
      sim::ReadChainLinks(urdf, model, sim::ShapeSource::kVisual);
  ASSERT_EQ(links.size(), 7u);
  int housings = 0, tubes = 0, flanges = 0, bases = 0;
  for (std::size_t l = 0; l < links.size(); ++l) {
    for (const sim::LinkShape& s : links[l].shapes) {
      switch (ClassifyShape(s, static_cast<int>(l), static_cast<int>(links.size()))) {
        case ShapeRole::kHousing: ++housings; break;
        case ShapeRole::kTube: ++tubes; break;
        case ShapeRole::kFlange: ++flanges; break;
        case ShapeRole::kBase: ++bases; break;
        case ShapeRole::kCoupler: break;
      }
    }
  }
  EXPECT_EQ(bases, 1);
  EXPECT_EQ(housings, 5);  // shoulder, upper arm, forearm (elbow), wrist 1, wrist 2
  EXPECT_EQ(tubes, 2);     // upper arm and forearm tubes
  EXPECT_EQ(flanges, 1);   // wrist 3
  // The visual tube of the upper arm spans the whole link length a2 = 0.612 m (the collision
  // tube is shorter so that planning does not see self-contact at the joints).
  EXPECT_NEAR(links[2].shapes[1].size[1], 0.612, 1e-12);
}

}  // namespace
}  // namespace kinecal::render
