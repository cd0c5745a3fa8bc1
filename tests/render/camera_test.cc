#include "kinecal/render/camera.h"

#include <gtest/gtest.h>

#include <cmath>

#include "kinecal/input_error.h"
#include "kinecal/render/render_error.h"
#include "render_testing.h"

namespace kinecal::render {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kTol = 1e-12;

sim::Scenario WithCameras(const std::string& cameras_yaml) {
  const sim::Scenario paper = sim::LoadScenario(testing::PaperScenarioPath());
  std::string text = paper.text;
  text = text.substr(0, text.find("\ncameras:") + 1) + cameras_yaml;
  return sim::ParseScenario(text, "cams.yaml",
                            kinecal::testing::SourcePath("scenarios"));
}

TEST(Camera, ShippedScenarioNamesFrontTopAndCoupler) {
  const sim::Scenario s = sim::LoadScenario(testing::PaperScenarioPath());
  const std::vector<CameraSpec> cams = ScenarioCameras(s);
  ASSERT_EQ(cams.size(), 4u);
  EXPECT_EQ(cams[0].name, "default");
  EXPECT_EQ(cams[1].name, "front");
  EXPECT_EQ(cams[2].name, "top");
  EXPECT_EQ(cams[3].name, "coupler");
  EXPECT_NEAR(cams[1].azimuth_rad, 90 * kDeg, kTol);
  EXPECT_NEAR(cams[1].elevation_rad, -10 * kDeg, kTol);
  EXPECT_TRUE(cams[1].lookat_body.empty());
  EXPECT_EQ(cams[3].lookat_body, "r1_coupler");
}

// The pinhole model of an orbit camera: the lookat point is on the optical axis at `distance`
// and projects to the image centre; the camera's y axis (image down) points down in the world
// for a level camera; f follows the vertical field of view; the model is a proper pose.
TEST(Camera, OrbitModelLooksAtItsPointWithOpenCvAxes) {
  CameraSpec c;
  c.lookat_W = Eigen::Vector3d(0.7, -0.2, 0.4);
  c.distance_m = 3.0;
  c.azimuth_rad = 90 * kDeg;  // looking along +y
  c.elevation_rad = -20 * kDeg;
  c.fovy_rad = 50 * kDeg;
  const CameraModel m = OrbitCameraModel(c, c.lookat_W, 160, 120);
  const Eigen::Vector3d p_C = m.T_W_C.inverse() * c.lookat_W;
  EXPECT_NEAR(p_C.x(), 0.0, kTol);
  EXPECT_NEAR(p_C.y(), 0.0, kTol);
  EXPECT_NEAR(p_C.z(), 3.0, kTol);
  const Eigen::Vector3d uv = m.K * p_C / p_C.z();
  EXPECT_NEAR(uv.x(), 79.5, kTol);  // centre of a 160-pixel row, pixel centres at integers
  EXPECT_NEAR(uv.y(), 59.5, kTol);
  EXPECT_NEAR(m.K(0, 0), 60.0 / std::tan(25 * kDeg), 1e-9);
  EXPECT_EQ(m.K(0, 0), m.K(1, 1));
  const Eigen::Matrix3d R = m.T_W_C.rotation();
  EXPECT_NEAR(R.col(2).y(), std::cos(20 * kDeg), kTol);  // forward: along +y, tilted down
  EXPECT_NEAR(R.col(2).z(), -std::sin(20 * kDeg), kTol);
  EXPECT_NEAR(R.col(0).x(), 1.0, kTol);  // right: +x when looking along +y
  EXPECT_LT(R.col(1).z(), 0.0);          // image down is world down
  EXPECT_NEAR(R.determinant(), 1.0, kTol);
  // A point above the lookat point is in the upper half of the picture.
  const Eigen::Vector3d above = m.T_W_C.inverse() * (c.lookat_W + Eigen::Vector3d(0, 0, 0.5));
  EXPECT_LT((m.K * above / above.z()).y(), 59.5);
}

TEST(Camera, DefaultLooksAtTheCellCentreFromAcrossTheBaseLine) {
  const sim::Scenario s = sim::LoadScenario(testing::PaperScenarioPath());
  const CameraSpec c = DefaultCamera(s);
  // Bases at x = 0 and x = 1.4; home at z = 0.5.
  EXPECT_NEAR(c.lookat_W.x(), 0.7, kTol);
  EXPECT_NEAR(c.lookat_W.y(), 0.0, kTol);
  EXPECT_NEAR(c.lookat_W.z(), 0.25, kTol);
  EXPECT_NEAR(c.azimuth_rad, 90 * kDeg, kTol);
  EXPECT_LT(c.elevation_rad, 0.0);
  EXPECT_GT(c.distance_m, 1.4);
}

TEST(Camera, UnknownCameraListsTheNames) {
  const std::vector<CameraSpec> cams = ScenarioCameras(sim::LoadScenario(testing::PaperScenarioPath()));
  EXPECT_EQ(FindCamera(cams, "top").name, "top");
  try {
    FindCamera(cams, "side");
    FAIL() << "expected RenderError";
  } catch (const RenderError& e) {
    EXPECT_EQ(e.kind(), RenderErrorKind::kUnknownCamera);
    EXPECT_NE(std::string(e.what()).find("'side'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("front"), std::string::npos) << e.what();
  }
}

TEST(Camera, ScenarioCanReplaceTheDefault) {
  const sim::Scenario s = WithCameras(
      "cameras:\n  default: {lookat_m: [1, 2, 3], distance_m: 4, fovy_deg: 30}\n");
  const std::vector<CameraSpec> cams = ScenarioCameras(s);
  ASSERT_EQ(cams.size(), 1u);
  EXPECT_EQ(cams[0].lookat_W, Eigen::Vector3d(1, 2, 3));
  EXPECT_NEAR(cams[0].fovy_rad, 30 * kDeg, kTol);
}

TEST(Camera, MalformedEntriesAreInputErrorsWithTheLine) {
  const std::string head = "cameras:\n";
  const char* const bad[] = {
      "  a: {lookat_m: [0, 0], distance_m: 1}\n",                         // 2 coordinates
      "  a: {distance_m: 1}\n",                                           // no lookat
      "  a: {lookat_m: [0, 0, 0], lookat_body: r1_coupler, distance_m: 1}\n",  // both
      "  a: {lookat_m: [0, 0, 0]}\n",                                     // no distance
      "  a: {lookat_m: [0, 0, 0], distance_m: -1}\n",
      "  a: {lookat_m: [0, 0, 0], distance_m: 1, elevation_deg: 95}\n",
      "  a: {lookat_m: [0, 0, 0], distance_m: 1, zoom: 2}\n",              // unknown key
      "  a: [1, 2]\n",
  };
  for (const char* entry : bad) {
    try {
      ScenarioCameras(WithCameras(head + entry));
      ADD_FAILURE() << "accepted: " << entry;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "cams.yaml");
      EXPECT_GT(e.line(), 0) << entry;
    }
  }
}

// A camera's name becomes file names (NAME.png, snapshots/..._NAME.png, frames/SESSION/NAME/):
// one that could leave the output folder, or is not a plain file name, is refused at its line.
TEST(Camera, ANameThatIsNotAPlainFileNameIsRefusedAtItsLine) {
  for (const char* name : {"../../escaped_cam", "sub/cam", "'..'", "\".hidden\"", "\"a b\"",
                           "\"frame_%05d\"", "\"x\\ny\""}) {
    const std::string yaml =
        std::string("cameras:\n  ok: {lookat_m: [0, 0, 0], distance_m: 1}\n  ") + name +
        ": {lookat_m: [0, 0, 0], distance_m: 1}\n";
    try {
      ScenarioCameras(WithCameras(yaml));
      ADD_FAILURE() << "accepted: " << name;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "cams.yaml");
      EXPECT_GT(e.line(), 0) << name;
      EXPECT_EQ(e.field().rfind("cameras.", 0), 0u) << e.field();
      EXPECT_NE(std::string(e.what()).find("file name"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace kinecal::render
