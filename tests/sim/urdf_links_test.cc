#include "urdf_links.h"

#include <gtest/gtest.h>

#include "kinecal_testing.h"

namespace kinecal::sim {
namespace {

// The UR-10's shoulder inertia is given in a frame rotated by rpy (pi/2, 0, 0): the tensor in
// the link frame is R I R^T (MuJoCo 2.2.2 rejects quat + fullinertia, so we rotate it).
TEST(UrdfLinks, InertiaIsRotatedIntoTheLinkFrame) {
  const std::string path = kinecal::testing::SourcePath("models/ur10/ur10.urdf");
  const RobotModel model = RobotModel::FromUrdfFile(path);
  const std::vector<LinkData> links = ReadChainLinks(path, model);
  ASSERT_EQ(links.size(), 7u);
  EXPECT_EQ(links[1].name, "shoulder_link");
  EXPECT_DOUBLE_EQ(links[1].mass, 7.1);
  // Rx(pi/2) maps y -> z, z -> -y: Iyy' = Izz, Izz' = Iyy.
  EXPECT_NEAR(links[1].inertia(0, 0), 0.03408, 1e-12);
  EXPECT_NEAR(links[1].inertia(1, 1), 0.02156, 1e-12);
  EXPECT_NEAR(links[1].inertia(2, 2), 0.03529, 1e-12);
  EXPECT_NEAR(links[1].inertia(0, 2), 0.00002, 1e-12);
  EXPECT_NEAR((links[1].inertia - links[1].inertia.transpose()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(links[2].com.x(), -0.232, 1e-15);
  double total = 0;
  for (const LinkData& l : links) total += l.mass;
  EXPECT_NEAR(total, 4.0 + 7.1 + 12.7 + 4.27 + 2.0 + 2.0 + 0.365, 1e-12);
  for (std::size_t i = 1; i < links.size(); ++i) EXPECT_FALSE(links[i].shapes.empty()) << links[i].name;
}

// Rendering reads the visual shapes: the upper arm's visual tube spans the link (a2 = 0.612 m),
// its collision tube is shorter so that planning sees no contact at the joints.
TEST(UrdfLinks, VisualShapesOnRequest) {
  const std::string path = kinecal::testing::SourcePath("models/ur10/ur10.urdf");
  const RobotModel model = RobotModel::FromUrdfFile(path);
  const std::vector<LinkData> collision = ReadChainLinks(path, model);
  const std::vector<LinkData> visual = ReadChainLinks(path, model, ShapeSource::kVisual);
  ASSERT_EQ(visual.size(), collision.size());
  ASSERT_EQ(visual[2].shapes.size(), 2u);
  EXPECT_NEAR(visual[2].shapes[1].size[1], 0.612, 1e-12);
  EXPECT_LT(collision[2].shapes[1].size[1], 0.612);
  EXPECT_EQ(visual[2].mass, collision[2].mass);
}

}  // namespace
}  // namespace kinecal::sim
