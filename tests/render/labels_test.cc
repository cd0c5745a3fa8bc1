// The labels of a picture (kinecal/render/labels.h, CellRenderer::RenderLabelled): depth against
// the known distances of the floor and of a housing's flat top, the segmentation against the
// silhouette and the keypoints, and the keypoints' visibility against a view where the base is
// known to be hidden under the shoulder.
#include "kinecal/render/labels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>

#include "kinecal/render/cell_renderer.h"
#include "kinecal/render/render_error.h"
#include "render_testing.h"

namespace kinecal::render {
namespace {

using testing::kTestHeight;
using testing::kTestWidth;

constexpr double kDegToRad = M_PI / 180.0;
// Depth buffer values of a plane are interpolated at pixel centres: a few of its steps.
constexpr double kDepthSteps = 3.0;
// The UR10 URDF's shoulder housing: a cylinder of length 0.165 m centred on the shoulder pan
// joint's origin, axis vertical for an upright base; the renderer's joint cap reaches 1 mm
// beyond its end (cell_renderer.cc, kCapOverhang_m).
constexpr double kShoulderTopAboveJoint_m = 0.5 * 0.165 + 0.001;

// The paper's cell drawn without anti-aliasing (labels need exact segment colours) or axes, as
// kinecal dataset draws it.
struct LabelCell {
  sim::Scenario scenario = sim::LoadScenario(testing::PaperScenarioPath());
  sim::Cell cell = sim::BuildCell(scenario);
  std::unique_ptr<CellRenderer> renderer;

  LabelCell() {
    RenderOptions o;
    o.width = kTestWidth;
    o.height = kTestHeight;
    o.samples = 0;
    o.draw_frames = false;
    renderer = std::make_unique<CellRenderer>(scenario, cell, o);
    renderer->SetJointPositions(cell.home.q1, cell.home.q2);
  }

  // Robot 1 with its upper arm and forearm stretched out horizontally (shoulder lift and elbow
  // at 0): nothing of it is above its shoulder.
  void StretchRobot1() {
    Eigen::VectorXd q1 = cell.home.q1;
    q1[1] = 0.0;
    q1[2] = 0.0;
    renderer->SetJointPositions(q1, cell.home.q2);
  }

  const Keypoint& Find(const std::vector<Keypoint>& all, const std::string& name) const {
    for (const Keypoint& k : all) {
      if (k.name == name) return k;
    }
    throw std::logic_error("no keypoint " + name);
  }
};

// A camera straight down at `lookat_W` from `distance_m` above it.
CameraSpec Above(const Eigen::Vector3d& lookat_W, double distance_m) {
  CameraSpec c;
  c.name = "above";
  c.lookat_W = lookat_W;
  c.distance_m = distance_m;
  c.azimuth_rad = 90.0 * kDegToRad;
  c.elevation_rad = -90.0 * kDegToRad;
  c.fovy_rad = 45.0 * kDegToRad;
  return c;
}

float DepthAt(const LabelledPicture& p, int column, int row) {
  return p.depth_m[static_cast<std::size_t>(row) * p.width + column];
}

TEST(LinearDepth, MapsTheBufferOntoTheClipRange) {
  const double n = 0.04, f = 200.0;
  EXPECT_NEAR(LinearDepth(0.0, n, f), n, 1e-15);
  EXPECT_NEAR(LinearDepth(1.0, n, f), f, 1e-9);
  // The inverse of OpenGL's projection: a point at z has buffer value (1/n - 1/z) / (1/n - 1/f).
  for (const double z : {0.1, 1.0, 3.7, 50.0}) {
    const double b = (1.0 / n - 1.0 / z) / (1.0 / n - 1.0 / f);
    EXPECT_NEAR(LinearDepth(b, n, f), z, 1e-9 * z) << z;
    const double db = 1.0 / 16777216.0;
    EXPECT_NEAR(DepthStep(z, n, f), LinearDepth(b + db, n, f) - z, 1e-3 * DepthStep(z, n, f));
  }
  EXPECT_LT(DepthStep(3.0, n, f), 2e-5) << "sub-0.1 mm at the cell's distance";
}

TEST(ViewKeypoint, ProjectsAndTestsTheDepth) {
  CameraModel cam;
  cam.K << 100, 0, 4.5, 0, 100, 2.5, 0, 0, 1;
  const int w = 10, h = 6;
  std::vector<float> depth(w * h, 0.0f);
  Keypoint k{"k", Eigen::Vector3d(0.01, -0.02, 2.0), 0.1, {}};
  KeypointView v = ViewKeypoint(cam, k, depth, w, h);
  EXPECT_NEAR(v.u, 4.5 + 100 * 0.01 / 2.0, 1e-12);
  EXPECT_NEAR(v.v, 2.5 - 100 * 0.02 / 2.0, 1e-12);
  EXPECT_EQ(v.z, 2.0);
  EXPECT_EQ(v.visibility, kVisible) << "nothing drawn at its pixel";
  const std::size_t pixel = 2 * w + 5;  // (u, v) = (5, 1.5): row 2 (1.5 rounds up), column 5
  depth[pixel] = 1.95f;                 // its own housing, 5 cm in front
  EXPECT_EQ(ViewKeypoint(cam, k, depth, w, h).visibility, kVisible);
  depth[pixel] = 1.5f;  // something else, 0.5 m in front
  EXPECT_EQ(ViewKeypoint(cam, k, depth, w, h).visibility, kOccluded);
  depth[pixel] = 2.5f;  // behind it
  EXPECT_EQ(ViewKeypoint(cam, k, depth, w, h).visibility, kVisible);
  k.p_W = Eigen::Vector3d(0.2, 0, 2.0);  // u = 14.5: right of the picture
  EXPECT_EQ(ViewKeypoint(cam, k, depth, w, h).visibility, kOutsidePicture);
  k.p_W = Eigen::Vector3d(0, 0, -1.0);  // behind the camera
  EXPECT_EQ(ViewKeypoint(cam, k, depth, w, h).visibility, kOutsidePicture);
  EXPECT_THROW(ViewKeypoint(cam, k, std::vector<float>(5), w, h), std::invalid_argument);
  // With a segmentation, its pixel must also show one of its parts.
  k.p_W = Eigen::Vector3d(0.01, -0.02, 2.0);
  k.segments = {3, 4};
  depth[pixel] = 1.95f;
  std::vector<std::uint16_t> segment(w * h, 0);
  EXPECT_EQ(ViewKeypoint(cam, k, depth, w, h, &segment).visibility, kOccluded) << "shows 0";
  segment[pixel] = 4;
  EXPECT_EQ(ViewKeypoint(cam, k, depth, w, h, &segment).visibility, kVisible);
  depth[pixel] = 1.5f;
  EXPECT_EQ(ViewKeypoint(cam, k, depth, w, h, &segment).visibility, kOccluded) << "too far in front";
  segment.pop_back();
  EXPECT_THROW(ViewKeypoint(cam, k, depth, w, h, &segment), std::invalid_argument);
  int c = 0, r = 0;
  EXPECT_TRUE(PixelAt(-0.5, 5.49, w, h, &c, &r)) << "pixel 0 covers [-0.5, 0.5)";
  EXPECT_EQ(c, 0);
  EXPECT_EQ(r, 5);
  EXPECT_FALSE(PixelAt(-0.51, 0, w, h, &c, &r));
  EXPECT_FALSE(PixelAt(0, 5.5, w, h, &c, &r));
  EXPECT_FALSE(PixelAt(9.5, 0, w, h, &c, &r));
}

// The floor seen from above at an angle, away from the arms: every pixel's depth is that of the
// ray of K through the pixel centre meeting the plane z = 0.
TEST(RenderLabelled, DepthOfTheFloorIsItsKnownDistance) {
  LabelCell c;
  for (const double elevation_deg : {-90.0, -35.0}) {
    SCOPED_TRACE(elevation_deg);
    CameraSpec cam = Above(Eigen::Vector3d(0.7, -2.0, 0.0), 1.2);
    cam.azimuth_rad = -90.0 * kDegToRad;  // looking along -y, away from the arms
    cam.elevation_rad = elevation_deg * kDegToRad;
    const LabelledPicture p = c.renderer->RenderLabelled(cam);
    const CameraModel model = c.renderer->Camera(cam);
    ASSERT_EQ(p.depth_m.size(), static_cast<std::size_t>(kTestWidth * kTestHeight));
    EXPECT_NEAR(p.znear_m, 0.01 * 4.0, 1e-6) << "znear x the decorated scene's extent";
    EXPECT_NEAR(p.zfar_m, 50.0 * 4.0, 1e-4);
    const Eigen::Matrix3d K_inv = model.K.inverse();
    const Eigen::Matrix3d R_W_C = model.T_W_C.rotation();
    const Eigen::Vector3d t_W_C = model.T_W_C.translation();
    int floor = 0;
    double worst_steps = 0.0;
    for (int row = 0; row < p.height; ++row) {
      for (int col = 0; col < p.width; ++col) {
        const Eigen::Vector3d ray_C = K_inv * Eigen::Vector3d(col, row, 1.0);  // z_C = 1
        const Eigen::Vector3d ray_W = R_W_C * ray_C;
        if (ray_W.z() >= -1e-9) continue;  // above the horizon: sky
        const double z = -t_W_C.z() / ray_W.z();
        const Eigen::Vector3d hit = t_W_C + z * ray_W;
        if (std::abs(hit.x()) > 2.9 || std::abs(hit.y()) > 2.9) continue;  // beyond the floor
        ++floor;
        EXPECT_EQ(p.segment[static_cast<std::size_t>(row) * p.width + col], kBackgroundSegment);
        const double error = std::abs(DepthAt(p, col, row) - z);
        worst_steps = std::max(worst_steps, error / DepthStep(z, p.znear_m, p.zfar_m));
      }
    }
    EXPECT_GT(floor, p.width * p.height / 2);
    EXPECT_LE(worst_steps, kDepthSteps) << "largest depth error in depth steps";
  }
}

// Looking up from near the floor: the sky (and only the sky) has no depth.
TEST(RenderLabelled, TheSkyHasNoDepth) {
  LabelCell c;
  CameraSpec cam = Above(Eigen::Vector3d(0.7, -2.5, 0.3), 0.5);
  cam.azimuth_rad = -90.0 * kDegToRad;  // away from the arms
  cam.elevation_rad = 5.0 * kDegToRad;
  const LabelledPicture p = c.renderer->RenderLabelled(cam);
  std::size_t sky = 0;
  for (int col = 0; col < p.width; ++col) {
    EXPECT_EQ(DepthAt(p, col, 0), 0.0f) << "top row: sky";
    EXPECT_GT(DepthAt(p, col, p.height - 1), 0.0f) << "bottom row: floor";
  }
  for (const float z : p.depth_m) sky += z == 0.0f;
  EXPECT_GT(sky, p.depth_m.size() / 3);
  EXPECT_LT(sky, p.depth_m.size());
}

// Straight above robot 1's shoulder: the pixel of the shoulder pan joint's origin shows the flat
// top of its housing, a known distance above the joint.
TEST(RenderLabelled, DepthOfTheShoulderTopIsItsKnownDistance) {
  LabelCell c;
  c.StretchRobot1();
  const std::vector<Keypoint> keypoints = c.renderer->Keypoints();
  const Keypoint& shoulder = c.Find(keypoints, "robot1/shoulder_pan_joint");
  const double distance = 1.0;
  const CameraSpec cam = Above(shoulder.p_W, distance);
  const LabelledPicture p = c.renderer->RenderLabelled(cam);
  const KeypointView view =
      ViewKeypoint(c.renderer->Camera(cam), shoulder, p.depth_m, p.width, p.height);
  EXPECT_NEAR(view.z, distance, 1e-9);
  int col = 0, row = 0;
  ASSERT_TRUE(PixelAt(view.u, view.v, p.width, p.height, &col, &row));
  const double expected = distance - kShoulderTopAboveJoint_m;
  EXPECT_NEAR(DepthAt(p, col, row), expected, kDepthSteps * DepthStep(expected, p.znear_m, p.zfar_m));
  EXPECT_EQ(view.visibility, kVisible);
  EXPECT_EQ(c.renderer->SegmentNames().at(p.segment[row * p.width + col]), "robot1/shoulder_link");
}

// Straight above robot 1's base: the base frame's origin (on the floor, at the bottom of the
// base plate) is hidden under the shoulder housing, 0.21 m above it; the shoulder joint is seen.
TEST(RenderLabelled, ABaseHiddenUnderTheShoulderIsOccluded) {
  LabelCell c;
  c.StretchRobot1();
  const std::vector<Keypoint> keypoints = c.renderer->Keypoints();
  const Keypoint& base = c.Find(keypoints, "robot1/base");
  EXPECT_NEAR((base.p_W - c.renderer->BasePose(0).translation()).norm(), 0.0, 1e-12);
  EXPECT_LT(base.margin_m, 0.2) << "the base plate alone is smaller than the shoulder's height";
  const CameraSpec cam = Above(base.p_W, 1.5);
  const LabelledPicture p = c.renderer->RenderLabelled(cam);
  const CameraModel model = c.renderer->Camera(cam);
  const KeypointView hidden = ViewKeypoint(model, base, p.depth_m, p.width, p.height);
  EXPECT_EQ(hidden.visibility, kOccluded);
  EXPECT_EQ(ViewKeypoint(model, base, p.depth_m, p.width, p.height, &p.segment).visibility,
            kOccluded);
  int col = 0, row = 0;
  ASSERT_TRUE(PixelAt(hidden.u, hidden.v, p.width, p.height, &col, &row));
  // What is seen is the shoulder's top (the true robot's shoulder height, ~0.1273 m, above it).
  const Keypoint& shoulder = c.Find(keypoints, "robot1/shoulder_pan_joint");
  const double above = shoulder.p_W.z() - base.p_W.z() + kShoulderTopAboveJoint_m;
  EXPECT_NEAR(hidden.z - DepthAt(p, col, row), above, 1e-4);
  EXPECT_GT(above, base.margin_m + 0.05);
  const KeypointView seen = ViewKeypoint(model, shoulder, p.depth_m, p.width, p.height);
  EXPECT_EQ(seen.visibility, kVisible);
  // From the front, the same base is in view.
  const CameraSpec front = FindCamera(ScenarioCameras(c.scenario), "front");
  const LabelledPicture q = c.renderer->RenderLabelled(front);
  EXPECT_EQ(ViewKeypoint(c.renderer->Camera(front), base, q.depth_m, q.width, q.height).visibility,
            kVisible);
}

TEST(RenderLabelled, SegmentNamesAndKeypointsOfBothArms) {
  LabelCell c;
  const std::vector<std::string>& names = c.renderer->SegmentNames();
  ASSERT_EQ(names.size(), 1u + 7u + 7u + 1u) << "background, 7 links per UR10, the coupler";
  EXPECT_EQ(names.front(), "background");
  EXPECT_EQ(names[1], "robot1/base");
  EXPECT_EQ(names[8], "robot2/base");
  EXPECT_EQ(names[14], "robot2/wrist_3_link");
  EXPECT_EQ(names.back(), "coupler");
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  const std::vector<Keypoint> k = c.renderer->Keypoints();
  ASSERT_EQ(k.size(), 16u) << "base, 6 joints, flange per arm";
  EXPECT_EQ(c.renderer->KeypointNames().size(), k.size());
  EXPECT_EQ(k[0].name, "robot1/base");
  EXPECT_EQ(k[3].name, "robot1/elbow_joint");
  EXPECT_EQ(k[15].name, "robot2/flange");
  // The flanges are where the true FK puts them; the UR's last joint origin is the flange's (but
  // for the true robot's deviations).
  const Pose T_W_E1 = c.scenario.robots[0].T_W_M * c.cell.truth[0].Fk(c.cell.home.q1);
  EXPECT_LT((k[7].p_W - T_W_E1.translation()).norm(), 1e-9);
  EXPECT_LT((k[6].p_W - k[7].p_W).norm(), 2e-3);
  for (const Keypoint& kp : k) {
    EXPECT_GT(kp.margin_m, 0.0) << kp.name << " lies in a shape";
    EXPECT_LT(kp.margin_m, 0.2) << kp.name;
    EXPECT_FALSE(kp.segments.empty()) << kp.name;
    for (const std::uint16_t s : kp.segments) {
      EXPECT_EQ(names.at(s).rfind(kp.name.substr(0, 7), 0) == 0 || names.at(s) == "coupler", true)
          << kp.name << " belongs to " << names.at(s);
    }
  }
  for (int r = 0; r < 2; ++r) {
    const Pose M = c.renderer->BasePose(r);
    EXPECT_LT((M.matrix() - c.scenario.robots[r].T_W_M.matrix()).norm(), 1e-9);
  }
}

// In the scenario's views of the home pose, every visible keypoint lands in the mask of a part
// it belongs to — so on the right robot — with a depth between its own z and its margin in
// front; both arms cover pixels, and the segmentation's foreground is the silhouette.
TEST(RenderLabelled, KeypointsLandInTheirPartsAndTheDepthAgrees) {
  LabelCell c;
  const std::vector<std::string>& names = c.renderer->SegmentNames();
  for (const char* camera_name : {"front", "default", "top"}) {
    SCOPED_TRACE(camera_name);
    const CameraSpec cam = FindCamera(ScenarioCameras(c.scenario), camera_name);
    const LabelledPicture p = c.renderer->RenderLabelled(cam);
    const CameraModel model = c.renderer->Camera(cam);
    std::map<int, int> visible;  // per robot
    for (const Keypoint& k : c.renderer->Keypoints()) {
      // Visible by the depth alone: with the segmentation too, the check below would hold by
      // construction.
      const KeypointView view = ViewKeypoint(model, k, p.depth_m, p.width, p.height);
      if (view.visibility != kVisible) continue;
      int col = 0, row = 0;
      ASSERT_TRUE(PixelAt(view.u, view.v, p.width, p.height, &col, &row));
      const std::uint16_t s = p.segment[static_cast<std::size_t>(row) * p.width + col];
      EXPECT_NE(std::find(k.segments.begin(), k.segments.end(), s), k.segments.end())
          << k.name << " at (" << col << ", " << row << ") shows " << names.at(s);
      const double depth = DepthAt(p, col, row);
      EXPECT_LE(depth, view.z + kDepthSteps * DepthStep(view.z, p.znear_m, p.zfar_m)) << k.name;
      EXPECT_GE(depth, view.z - k.margin_m) << k.name;
      ++visible[k.name[5] - '0'];
    }
    EXPECT_GE(visible[1], 4);
    EXPECT_GE(visible[2], 4);
    // Both arms are in the picture, each a sizeable part of it.
    std::size_t pixels[2] = {0, 0};
    for (const std::uint16_t s : p.segment) {
      if (names.at(s).rfind("robot1/", 0) == 0) ++pixels[0];
      if (names.at(s).rfind("robot2/", 0) == 0) ++pixels[1];
    }
    EXPECT_GT(pixels[0], p.segment.size() / 100);
    EXPECT_GT(pixels[1], p.segment.size() / 100);
    const std::vector<bool> silhouette = NonBlackMask(c.renderer->RenderSilhouette(cam));
    std::size_t differ = 0;
    for (std::size_t i = 0; i < silhouette.size(); ++i) {
      differ += silhouette[i] != (p.segment[i] != kBackgroundSegment);
    }
    EXPECT_EQ(differ, 0u) << "pixels where segmentation and silhouette disagree";
  }
}

// Labels change nothing of the colour picture: it is the picture Render draws, before and after.
TEST(RenderLabelled, TheColourPictureIsRendersPicture) {
  LabelCell c;
  const CameraSpec cam = FindCamera(ScenarioCameras(c.scenario), "front");
  const Image before = c.renderer->Render(cam);
  const LabelledPicture p = c.renderer->RenderLabelled(cam);
  EXPECT_TRUE(p.rgb.rgb == before.rgb);
  EXPECT_TRUE(c.renderer->Render(cam).rgb == before.rgb);
  const LabelledPicture again = c.renderer->RenderLabelled(cam);
  EXPECT_TRUE(again.depth_m == p.depth_m);
  EXPECT_TRUE(again.segment == p.segment);
}

TEST(RenderLabelled, AMultisampledRendererRefuses) {
  testing::PaperCell c;  // 4x multisampling
  EXPECT_THROW(c.renderer->RenderLabelled(DefaultCamera(c.scenario)), RenderError);
  EXPECT_THROW(c.renderer->BasePose(2), std::invalid_argument);
}

}  // namespace
}  // namespace kinecal::render
