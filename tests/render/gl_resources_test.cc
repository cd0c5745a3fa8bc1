#include "gl_resources.h"

#include <gtest/gtest.h>

#include <string>

#include "mj_convert.h"

namespace kinecal::render {
namespace {

// A small decorated-like scene: a textured plane and a box on a hinge, placed at `x`.
std::string Scene(double x, const std::string& texture_rgb = "0.8 0.8 0.8",
                  const std::string& plane_size = "3 3 0.05", const std::string& extra = "") {
  return "<mujoco><statistic extent=\"4\"/><visual><quality shadowsize=\"256\"/></visual>"
         "<asset><texture name=\"c\" type=\"2d\" builtin=\"checker\" rgb1=\"" + texture_rgb +
         "\" rgb2=\"0.6 0.6 0.6\" width=\"64\" height=\"64\"/>"
         "<material name=\"floor\" texture=\"c\" texrepeat=\"6 6\"/></asset><worldbody>"
         "<geom type=\"plane\" size=\"" + plane_size + "\" material=\"floor\"/>" + extra +
         "<body pos=\"" + std::to_string(x) + " 0 1\"><joint type=\"hinge\"/>"
         "<geom type=\"box\" size=\"0.1 0.2 0.3\" rgba=\"1 0 0 1\"/></body></worldbody></mujoco>";
}

sim::MjModelPtr Load(const std::string& mjcf) { return sim::LoadMjcfFromString(mjcf, "t.xml"); }

TEST(GlResources, BodiesElsewhereNeedTheSameContext) {
  const sim::MjModelPtr a = Load(Scene(0.0)), b = Load(Scene(1.5));
  EXPECT_NE(a->body_pos[3], b->body_pos[3]);
  std::string why;
  EXPECT_TRUE(SameGlResources(a.get(), b.get(), &why)) << why;
}

TEST(GlResources, TheFieldOfViewIsNotPartOfTheContext) {
  const sim::MjModelPtr a = Load(Scene(0.0)), b = Load(Scene(0.0));
  b->vis.global.fovy = a->vis.global.fovy + 10.0f;
  EXPECT_TRUE(SameGlResources(a.get(), b.get()));
}

TEST(GlResources, EachUploadedThingThatDiffersIsNamed) {
  const sim::MjModelPtr a = Load(Scene(0.0));
  struct Case {
    sim::MjModelPtr other;
    std::string what;
  };
  Case cases[] = {
      {Load(Scene(0.0, "0.2 0.2 0.2")), "textures"},
      {Load(Scene(0.0, "0.8 0.8 0.8", "4 3 0.05")), "plane sizes"},
      {Load(Scene(0.0, "0.8 0.8 0.8", "3 3 0.05", "<geom type=\"plane\" size=\"1 1 0.1\"/>")),
       "number of planes"},
  };
  for (const Case& c : cases) {
    std::string why;
    EXPECT_FALSE(SameGlResources(a.get(), c.other.get(), &why)) << c.what;
    EXPECT_EQ(why, c.what);
  }
  sim::MjModelPtr shadow = Load(Scene(0.0));
  shadow->vis.quality.shadowsize = 512;
  std::string why;
  EXPECT_FALSE(SameGlResources(a.get(), shadow.get(), &why));
  EXPECT_EQ(why, "visual settings");
  sim::MjModelPtr wider = Load(Scene(0.0));
  wider->stat.extent = 5.0;
  EXPECT_FALSE(SameGlResources(a.get(), wider.get(), &why));
  EXPECT_EQ(why, "statistic extent");
}

TEST(GlResources, ModelsWithMeshesAreNeverSaidToAgree) {
  const std::string mesh =
      "<mujoco><asset><mesh name=\"t\" vertex=\"0 0 0  1 0 0  0 1 0  0 0 1\"/></asset>"
      "<worldbody><geom type=\"mesh\" mesh=\"t\"/></worldbody></mujoco>";
  const sim::MjModelPtr a = Load(mesh), b = Load(mesh);
  std::string why;
  EXPECT_FALSE(SameGlResources(a.get(), b.get(), &why));
  EXPECT_NE(why.find("meshes"), std::string::npos);
}

}  // namespace
}  // namespace kinecal::render
