#include "kinecal/render/cell_renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <memory>
#include <cstdint>
#include <set>

#include <stdexcept>

#include "kinecal/atomic_file.h"
#include "kinecal/render/png_io.h"
#include "kinecal/render/render_error.h"
#include "kinecal/sim/appearance.h"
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

// The paper's cell with an `appearance:` section (kinecal/sim/appearance.h) appended, drawn as
// kinecal dataset draws it (no anti-aliasing, no axes) from the front camera at the home pose.
struct LookCell {
  PaperCell plain;
  CameraSpec front = Camera(plain, "front");

  static RenderOptions Options() {
    RenderOptions o;
    o.width = testing::kTestWidth;
    o.height = testing::kTestHeight;
    o.samples = 0;
    o.draw_frames = false;
    return o;
  }
  sim::Scenario With(const std::string& appearance) const {
    return sim::ParseScenarioAt(ReadFile(testing::PaperScenarioPath()) + appearance,
                                testing::PaperScenarioPath());
  }
  std::unique_ptr<CellRenderer> Renderer(const sim::Scenario& s) const {
    auto r = std::make_unique<CellRenderer>(s, plain.cell, Options());
    r->SetJointPositions(plain.cell.home.q1, plain.cell.home.q2);
    return r;
  }
  // One renderer loaded with each look in turn (cheaper than a renderer per look; that a loaded
  // renderer draws what a new one does is tested below).
  LabelledPicture Draw(const std::string& appearance) {
    if (!shared) {
      shared = Renderer(With(appearance));
    } else {
      (void)shared->Load(With(appearance), plain.cell);
      shared->SetJointPositions(plain.cell.home.q1, plain.cell.home.q2);
    }
    return shared->RenderLabelled(front);
  }
  std::unique_ptr<CellRenderer> shared;
};

// Another light changes the colours but not which part a pixel shows, nor its depth; with an
// empty section the pictures are the built-in look's.
TEST(CellRendererAppearance, LightingChangesTheColoursButNotTheLabels) {
  LookCell c;
  const LabelledPicture base = c.Draw("");
  EXPECT_EQ(c.Draw("appearance: {}\n").rgb.rgb, base.rgb.rgb);
  const LabelledPicture lit = c.Draw(
      "appearance:\n  light: {direction: [-0.6, 0.3, -1], diffuse: 0.4, specular: 0.5,\n"
      "          headlight_diffuse: 0.1, headlight_ambient: 0.1}\n");
  const std::size_t pixels = base.segment.size();
  // Every lit surface (not the sky, which has no depth and no light) changes.
  std::size_t surfaces = 0, changed = 0;
  for (std::size_t p = 0; p < pixels; ++p) {
    if (base.depth_m[p] == 0.0f) continue;
    ++surfaces;
    changed += !std::equal(&lit.rgb.rgb[3 * p], &lit.rgb.rgb[3 * p + 3], &base.rgb.rgb[3 * p]);
  }
  ASSERT_GT(surfaces, pixels / 4);
  EXPECT_GT(changed, surfaces * 95 / 100);
  EXPECT_EQ(lit.segment, base.segment);
  EXPECT_EQ(lit.depth_m, base.depth_m);
  // Shadows on darken some of the floor behind the arms, and only darken it.
  const LabelledPicture shadowed = c.Draw("appearance:\n  light: {shadows: true}\n");
  EXPECT_EQ(shadowed.segment, base.segment);
  EXPECT_EQ(shadowed.depth_m, base.depth_m);
  std::size_t darker = 0;
  for (std::size_t p = 0; p < pixels; ++p) {
    if (base.segment[p] != kBackgroundSegment) continue;
    const int before = base.rgb.rgb[3 * p] + base.rgb.rgb[3 * p + 1] + base.rgb.rgb[3 * p + 2];
    const int after =
        shadowed.rgb.rgb[3 * p] + shadowed.rgb.rgb[3 * p + 1] + shadowed.rgb.rgb[3 * p + 2];
    darker += after < before - 30;
    EXPECT_LE(after, before + 3) << "pixel " << p;
  }
  EXPECT_GT(darker, pixels / 200);
}

// The links' colour paints the arms' pixels and nothing else; the floor's tint the floor's.
TEST(CellRendererAppearance, LinkAndFloorColoursPaintTheirOwnPixels) {
  LookCell c;
  const LabelledPicture base = c.Draw("");
  const LabelledPicture red =
      c.Draw("appearance:\n  links: {rgba: [0.9, 0.1, 0.1, 1], cap_rgba: [0.9, 0.1, 0.1, 1]}\n");
  const LabelledPicture tinted = c.Draw("appearance:\n  floor: {rgba: [0.4, 0.9, 0.4, 1]}\n");
  const std::vector<std::string>& names = c.plain.renderer->SegmentNames();
  std::size_t link_pixels = 0, reddened = 0, floor_pixels = 0, greened = 0;
  for (std::size_t p = 0; p < base.segment.size(); ++p) {
    const std::uint8_t* b = &base.rgb.rgb[3 * p];
    const std::uint8_t* r = &red.rgb.rgb[3 * p];
    const std::uint8_t* g = &tinted.rgb.rgb[3 * p];
    const std::uint16_t s = base.segment[p];
    const bool link = s != kBackgroundSegment && names[s] != "coupler";
    if (link) {
      ++link_pixels;
      reddened += r[0] - r[1] > b[0] - b[1] + 40;
      EXPECT_TRUE(std::equal(g, g + 3, b)) << "the floor's tint changed arm pixel " << p;
    } else if (s == kBackgroundSegment) {
      EXPECT_TRUE(std::equal(r, r + 3, b)) << "the links' colour changed background pixel " << p;
    }
    if (s == kBackgroundSegment && b[2] < 0.9 * b[0] + 25) {  // the floor, not the bluish sky
      ++floor_pixels;
      greened += g[1] - g[0] > b[1] - b[0] + 20;
    }
  }
  ASSERT_GT(link_pixels, base.segment.size() / 50);
  EXPECT_GT(reddened, link_pixels * 9 / 10);
  ASSERT_GT(floor_pixels, base.segment.size() / 10);
  EXPECT_GT(greened, floor_pixels * 9 / 10);
  EXPECT_EQ(red.segment, base.segment);
  EXPECT_EQ(tinted.segment, base.segment);
}

// A distractor is drawn where it stands, with its own segment id after the coupler's (the arms'
// ids stay), its depth, and no part in the physics or the silhouette.
TEST(CellRendererAppearance, ADistractorAppearsInTheMaskAndDepthWhereItIsProjected) {
  LookCell c;
  const Eigen::Vector3d centre(0.7, -1.2, 0.45);
  const double half = 0.1;
  const std::string look =
      "appearance:\n  distractors:\n"
      "    - {shape: box, size_m: [0.2, 0.2, 0.2], position_m: [0.7, -1.2, 0.45],\n"
      "       rgba: [0.1, 0.6, 0.2, 1]}\n";
  const sim::Scenario s = c.With(look);
  EXPECT_EQ(sim::DescribeCell(s).mjcf, sim::DescribeCell(c.plain.scenario).mjcf);
  const std::unique_ptr<CellRenderer> r = c.Renderer(s);
  const std::vector<std::string>& plain_names = c.plain.renderer->SegmentNames();
  std::vector<std::string> names = plain_names;
  names.push_back("distractor/0");
  EXPECT_EQ(r->SegmentNames(), names);
  const std::uint16_t id = static_cast<std::uint16_t>(plain_names.size());

  const LabelledPicture p = r->RenderLabelled(c.front);
  const LabelledPicture base = c.Draw("");
  const CameraModel cam = r->Camera(c.front);
  const Eigen::Vector3d p_C = cam.T_W_C.inverse() * centre;
  const Eigen::Vector3d uvw = cam.K * p_C;
  int column = 0, row = 0;
  ASSERT_TRUE(PixelAt(uvw.x() / uvw.z(), uvw.y() / uvw.z(), p.width, p.height, &column, &row));
  const std::size_t at = static_cast<std::size_t>(row) * p.width + column;
  EXPECT_EQ(p.segment[at], id);
  EXPECT_EQ(base.segment[at], kBackgroundSegment);
  // The ray through that pixel meets the box's near face (y = centre.y - half) first; camera z
  // grows linearly along a ray.
  const Eigen::Vector3d eye = cam.T_W_C.translation();
  const double t = (centre.y() - half - eye.y()) / (centre.y() - eye.y());
  EXPECT_NEAR(p.depth_m[at], t * p_C.z(), 0.005);
  std::size_t shown = 0;
  for (std::size_t q = 0; q < p.segment.size(); ++q) {
    shown += p.segment[q] == id;
    if (p.segment[q] != id) {
      EXPECT_EQ(p.depth_m[q], base.depth_m[q]) << "pixel " << q;
      EXPECT_EQ(p.segment[q], base.segment[q]) << "pixel " << q;
    }
  }
  EXPECT_GT(shown, 20u);
  EXPECT_EQ(r->RenderSilhouette(c.front).rgb, c.Renderer(c.plain.scenario)->RenderSilhouette(c.front).rgb);
}

// A renderer loaded with a cell of another look (as kinecal dataset's episodes draw their own)
// keeps its render context and draws what a new renderer of that look draws.
TEST(CellRendererAppearance, LoadingAnotherLookGivesThePicturesOfANewRenderer) {
  const LookCell c;
  const std::string look =
      "appearance:\n  light: {direction: [0.3, -0.2, -1], diffuse: 0.7, shadows: true,"
      " headlight_diffuse: 0.3, headlight_ambient: 0.2}\n"
      "  links: {rgba: [0.2, 0.3, 0.8, 1]}\n  floor: {rgba: [0.9, 0.8, 0.6, 1]}\n"
      "  distractors: [{shape: sphere, size_m: [0.15], position_m: [1.6, -1.0, 0.15],"
      " rgba: [0.9, 0.9, 0.1, 1]}]\n";
  const sim::Scenario s = c.With(look);
  const LabelledPicture fresh = c.Renderer(s)->RenderLabelled(c.front);
  const std::unique_ptr<CellRenderer> reused = c.Renderer(c.plain.scenario);
  (void)reused->RenderLabelled(c.front);
  EXPECT_TRUE(reused->Load(s, c.plain.cell));
  reused->SetJointPositions(c.plain.cell.home.q1, c.plain.cell.home.q2);
  const LabelledPicture again = reused->RenderLabelled(c.front);
  EXPECT_EQ(again.rgb.rgb, fresh.rgb.rgb);
  EXPECT_EQ(again.segment, fresh.segment);
  EXPECT_EQ(again.depth_m, fresh.depth_m);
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
