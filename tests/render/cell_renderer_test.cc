#include "kinecal/render/cell_renderer.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <set>

#include <stdexcept>

#include "kinecal/render/png_io.h"
#include "kinecal/render/render_error.h"
#include "render_testing.h"

namespace kinecal::render {
namespace {

using testing::PaperCell;

// Tolerances of the comparison with the committed references (tests/render/data, made by
// scripts/render-references --tests). The renderer is deterministic on one machine; these allow
// for another Mesa version or CPU (rasterisation and anti-aliasing differ at edges).
constexpr double kMaxMeanAbsDifference = 6.0;  // grey levels of 255
constexpr double kMinSilhouetteIoU = 0.9;
// A picture of the cell has structure: sky, checker floor, arms.
constexpr double kMinGreyStdDev = 10.0;

CameraSpec Camera(const PaperCell& c, const std::string& name) {
  return FindCamera(ScenarioCameras(c.scenario), name);
}

std::size_t Count(const std::vector<bool>& mask) {
  std::size_t n = 0;
  for (bool b : mask) n += b;
  return n;
}

TEST(CellRenderer, PictureIsNeitherBlankNorUniform) {
  PaperCell c;
  const Image im = c.renderer->Render(DefaultCamera(c.scenario));
  ASSERT_EQ(im.width, testing::kTestWidth);
  ASSERT_EQ(im.height, testing::kTestHeight);
  EXPECT_GT(GreyStdDev(im), kMinGreyStdDev);
  EXPECT_GT(Count(NonBlackMask(im)), im.rgb.size() / 3 * 9 / 10);  // sky and floor everywhere
}

TEST(CellRenderer, ArmsCoverTheRegionOfTheReference) {
  PaperCell c;
  const CameraSpec front = Camera(c, "front");
  const Image silhouette = c.renderer->RenderSilhouette(front);
  const Image ref_silhouette = ReadPng(testing::DataPath("paper_front_silhouette_160x120.png"));
  const std::vector<bool> mask = NonBlackMask(silhouette);
  // The arms are a sizeable part of the view, not a speck and not everything.
  EXPECT_GT(Count(mask), mask.size() / 50);
  EXPECT_LT(Count(mask), mask.size() / 2);
  EXPECT_GE(MaskIoU(mask, NonBlackMask(ref_silhouette)), kMinSilhouetteIoU);
  const Image im = c.renderer->Render(front);
  EXPECT_LE(MeanAbsDifference(im, ReadPng(testing::DataPath("paper_front_160x120.png"))),
            kMaxMeanAbsDifference);
}

TEST(CellRenderer, SameStateGivesIdenticalPixels) {
  PaperCell c;
  const CameraSpec front = Camera(c, "front");
  const Image a = c.renderer->Render(front);
  (void)c.renderer->Render(Camera(c, "top"));  // something else in between
  c.renderer->SetJointPositions(c.cell.home.q1, c.cell.home.q2);
  const Image b = c.renderer->Render(front);
  EXPECT_EQ(a.rgb, b.rgb);
  // Not two blank frames: the picture has the floor, the arms and the frames in many colours,
  // and moving a joint changes it.
  std::set<std::array<std::uint8_t, 3>> colours;
  for (std::size_t i = 0; i + 2 < a.rgb.size(); i += 3) {
    colours.insert({a.rgb[i], a.rgb[i + 1], a.rgb[i + 2]});
  }
  EXPECT_GT(colours.size(), 50u);
  Eigen::VectorXd q1 = c.cell.home.q1;
  q1[0] += 0.3;
  c.renderer->SetJointPositions(q1, c.cell.home.q2);
  EXPECT_NE(c.renderer->Render(front).rgb, a.rgb);
}

// A renderer loaded with another cell (CellRenderer::Load, as kinecal dataset reuses one from
// episode to episode) draws exactly what a new renderer of that cell draws.
TEST(CellRenderer, LoadingAnotherCellGivesThePicturesOfANewRenderer) {
  PaperCell c;
  const CameraSpec front = Camera(c, "front");
  const Image fresh = c.renderer->Render(front);
  sim::Scenario moved = c.scenario;
  moved.robots[1].T_W_M = Pose(ExpSO3(Eigen::Vector3d(0, 0, 3.0)), Eigen::Vector3d(1.3, 0.1, 0));
  const sim::Cell other = sim::BuildCell(moved);
  CellRenderer reused(moved, other, c.renderer->options());
  reused.SetJointPositions(other.home.q1, other.home.q2);
  const Image before = reused.Render(front);
  EXPECT_NE(before.rgb, fresh.rgb);  // the other cell looks different
  // The other base placement needs no other render context: Load keeps the uploaded one.
  EXPECT_TRUE(reused.Load(c.scenario, c.cell));
  reused.SetJointPositions(c.cell.home.q1, c.cell.home.q2);
  EXPECT_EQ(reused.Render(front).rgb, fresh.rgb);
  EXPECT_EQ(reused.RenderSilhouette(front).rgb, c.renderer->RenderSilhouette(front).rgb);
}

// A scene built beforehand (as kinecal dataset does while an episode simulates) draws what the
// renderer's own set-up draws; a scene for other options is refused, not drawn at another size.
TEST(CellRenderer, ASceneBuiltBeforehandIsLoadedOnlyWithTheRenderersOptions) {
  PaperCell c;
  const CameraSpec front = Camera(c, "front");
  const Image own = c.renderer->Render(front);
  CellScene scene(c.scenario, c.cell, c.renderer->options());
  EXPECT_EQ(scene.options().width, c.renderer->options().width);
  EXPECT_TRUE(c.renderer->Load(std::move(scene)));
  EXPECT_THROW((void)scene.options(), std::logic_error);  // moved into the renderer
  c.renderer->SetJointPositions(c.cell.home.q1, c.cell.home.q2);
  EXPECT_EQ(c.renderer->Render(front).rgb, own.rgb);
  RenderOptions bigger = c.renderer->options();
  bigger.width *= 2;
  EXPECT_THROW(c.renderer->Load(CellScene(c.scenario, c.cell, bigger)), std::invalid_argument);
  RenderOptions no_axes = c.renderer->options();
  no_axes.draw_frames = !no_axes.draw_frames;
  EXPECT_THROW(c.renderer->Load(CellScene(c.scenario, c.cell, no_axes)), std::invalid_argument);
  EXPECT_EQ(c.renderer->Render(front).rgb, own.rgb);  // a refused scene leaves the cell loaded
  CellRenderer from_scene(CellScene(c.scenario, c.cell, c.renderer->options()));
  from_scene.SetJointPositions(c.cell.home.q1, c.cell.home.q2);
  EXPECT_EQ(from_scene.Render(front).rgb, own.rgb);
}

// The camera model says where things are in the picture: points on the arms and the coupler,
// projected with K and T_W_C, land on the silhouette; a point in the empty air above the cell
// lands off it. A camera that tracks the coupler moves with it and keeps it in the centre.
TEST(CellRenderer, TheCameraModelProjectsTheArmsOntoTheirPixels) {
  PaperCell c;
  struct Point {
    const char* what;
    Eigen::Vector3d p_W;
    bool on_arm;
  };
  const Pose T_W_E1 = c.scenario.robots[0].T_W_M * c.cell.truth[0].Fk(c.cell.home.q1);
  const Pose T_W_E2 = c.scenario.robots[1].T_W_M * c.cell.truth[1].Fk(c.cell.home.q2);
  const Point points[] = {
      {"flange 1", T_W_E1.translation(), true},
      {"flange 2", T_W_E2.translation(), true},
      {"base 1, 5 cm up", c.scenario.robots[0].T_W_M * Eigen::Vector3d(0, 0, 0.05), true},
      {"air above and beside the coupler",
       0.5 * (T_W_E1.translation() + T_W_E2.translation()) + Eigen::Vector3d(0, 0.7, 0.8), false},
  };
  for (const char* name : {"front", "top", "default"}) {
    SCOPED_TRACE(name);
    const CameraSpec cam = Camera(c, name);
    const CameraModel model = c.renderer->Camera(cam);
    const Image silhouette = c.renderer->RenderSilhouette(cam);
    const std::vector<bool> mask = NonBlackMask(silhouette);
    int checked = 0;
    for (const Point& pt : points) {
      const Eigen::Vector3d p_C = model.T_W_C.inverse() * pt.p_W;
      ASSERT_GT(p_C.z(), 0.0) << pt.what << " is in front of the camera";
      const Eigen::Vector3d uv = model.K * p_C / p_C.z();
      const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
      if (u < 1 || v < 1 || u >= silhouette.width - 1 || v >= silhouette.height - 1) continue;
      ++checked;
      bool any = false, all = true;  // the pixel and its 8 neighbours
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          const bool on = mask[static_cast<std::size_t>((v + dv) * silhouette.width + (u + du))];
          any = any || on;
          all = all && on;
        }
      }
      if (pt.on_arm) {
        EXPECT_TRUE(any) << pt.what << " at (" << u << ", " << v << ")";
      } else {
        EXPECT_FALSE(all) << pt.what << " at (" << u << ", " << v << ")";
        EXPECT_FALSE(mask[static_cast<std::size_t>(v * silhouette.width + u)]) << pt.what;
      }
    }
    EXPECT_GE(checked, 3) << "most points are in view";
  }
  const CameraSpec coupler = Camera(c, "coupler");
  const CameraModel before = c.renderer->Camera(coupler);
  Eigen::VectorXd q1 = c.cell.home.q1;
  q1[0] += 0.3;
  c.renderer->SetJointPositions(q1, c.cell.home.q2);
  const CameraModel after = c.renderer->Camera(coupler);
  EXPECT_GT((after.T_W_C.translation() - before.T_W_C.translation()).norm(), 0.05);
  EXPECT_EQ(after.K, before.K);
}

TEST(CellRenderer, DifferentCamerasAndPosesGiveDifferentPictures) {
  PaperCell c;
  const Image front = c.renderer->Render(Camera(c, "front"));
  const Image top = c.renderer->Render(Camera(c, "top"));
  const Image coupler = c.renderer->Render(Camera(c, "coupler"));
  EXPECT_GT(MeanAbsDifference(front, top), kMaxMeanAbsDifference);
  EXPECT_GT(MeanAbsDifference(front, coupler), kMaxMeanAbsDifference);
  EXPECT_GT(MeanAbsDifference(top, coupler), kMaxMeanAbsDifference);
  // Moving the arms changes the picture; the silhouette follows them.
  Eigen::VectorXd q1 = c.cell.home.q1;
  q1[0] += 0.5;
  c.renderer->SetJointPositions(q1, c.cell.home.q2);
  const std::vector<bool> moved = NonBlackMask(c.renderer->RenderSilhouette(Camera(c, "front")));
  c.renderer->SetJointPositions(c.cell.home.q1, c.cell.home.q2);
  const std::vector<bool> home = NonBlackMask(c.renderer->RenderSilhouette(Camera(c, "front")));
  EXPECT_LT(MaskIoU(moved, home), 0.9);
}

TEST(CellRenderer, OverlayDrawsTextInTheTopLeftCornerOnly) {
  PaperCell c;
  const CameraSpec cam = DefaultCamera(c.scenario);
  const Image plain = c.renderer->Render(cam);
  const Image text = c.renderer->Render(cam, Overlay{"calibration", 3, 7.25, "default"});
  bool changed_top_left = false, changed_elsewhere = false;
  for (int y = 0; y < plain.height; ++y) {
    for (int x = 0; x < plain.width; ++x) {
      const bool diff = plain.Pixel(x, y)[0] != text.Pixel(x, y)[0] ||
                        plain.Pixel(x, y)[1] != text.Pixel(x, y)[1] ||
                        plain.Pixel(x, y)[2] != text.Pixel(x, y)[2];
      (y < plain.height / 3 ? changed_top_left : changed_elsewhere) |= diff;
    }
  }
  EXPECT_TRUE(changed_top_left);
  EXPECT_FALSE(changed_elsewhere);
  EXPECT_EQ(OverlayText({"calibration", 3, 7.25, "front"}), "calibration  pose 3  t 7.250 s  [front]");
  EXPECT_EQ(OverlayText({}), "");
}

TEST(CellRenderer, BadInputsThrow) {
  PaperCell c;
  EXPECT_THROW(c.renderer->SetJointPositions(Eigen::VectorXd::Zero(5), c.cell.home.q2),
               std::invalid_argument);
  CameraSpec cam = DefaultCamera(c.scenario);
  cam.lookat_body = "no_such_body";
  try {
    c.renderer->Render(cam);
    FAIL() << "expected RenderError";
  } catch (const RenderError& e) {
    EXPECT_EQ(e.kind(), RenderErrorKind::kModel);
    EXPECT_NE(std::string(e.what()).find("no_such_body"), std::string::npos);
  }
  RenderOptions too_big;
  too_big.width = CellRenderer::kMaxImageSide + 1;
  EXPECT_THROW(CellRenderer(c.scenario, c.cell, too_big), std::invalid_argument);
}

}  // namespace
}  // namespace kinecal::render
