#include "scene_decor.h"

#include <cmath>
#include <sstream>

#include <Eigen/Geometry>

#include "kinecal/render/render_error.h"
#include "kinecal/se3.h"

namespace kinecal::render {
namespace {

// A shape counts as sitting on the link origin when it is within this of it (URDF origins are
// written to 1e-12; the shipped housings are exactly at the origin).
constexpr double kOnOrigin_m = 1e-6;
constexpr double kAlignedCos = 1.0 - 1e-9;
constexpr int kFloorTextureSide = 512;
constexpr double kFloorTileRepeat = 6.0;  // checker repeats over the floor half size
// The key light's shadow map (appearance.light.shadows): kShadowMapSide texels; MuJoCo scales
// the region a directional light's map covers by map.shadowclip (kShadowClip) and the extent.
// 2048 with shadowclip 4 made a labelled episode with shadows ~13 % slower, and its shadows
// looked coarser (docs/dataset.md, "Speed").
constexpr int kShadowMapSide = 1024;
// Tessellation of cylinders and spheres. llvmpipe's time per picture is mostly vertex work:
// MuJoCo's default (28 slices, 16 stacks) costs 1.5x more than this at 640x480, and 20 slices
// still look round in the coupler close-up.
constexpr int kNumSlices = 20;
constexpr int kNumStacks = 2;
// The model's spatial extent, fixed rather than computed from the bodies: MuJoCo scales the clip
// planes (znear, zfar) and the shadow clip by it and copies it into the render context, so a
// fixed value keeps the pictures of two cells independent of where their bases stand and lets
// one render context serve both (CellRenderer::Load). About a two-arm cell's size.
constexpr double kSceneExtent_m = 4.0;
constexpr double kShadowClip = 1.0;

// Universal Robots CB3 colours (approximate): light grey aluminium with light blue joint caps.
constexpr std::array<float, 4> kUrGrey{0.80f, 0.81f, 0.82f, 1.0f};
constexpr std::array<float, 4> kUrTubeGrey{0.74f, 0.75f, 0.77f, 1.0f};
constexpr std::array<float, 4> kUrBaseGrey{0.58f, 0.59f, 0.61f, 1.0f};
constexpr std::array<float, 4> kFlangeMetal{0.50f, 0.51f, 0.53f, 1.0f};
constexpr std::array<float, 4> kUrCapBlue{0.42f, 0.64f, 0.86f, 1.0f};
constexpr std::array<float, 4> kCouplerDark{0.20f, 0.21f, 0.24f, 1.0f};

// "a a a" (a grey of intensity a).
std::string Grey(double a) {
  std::ostringstream out;
  out << a << " " << a << " " << a;
  return out.str();
}

std::string Rgba(const sim::Rgba& c) {
  std::ostringstream out;
  out << c[0] << " " << c[1] << " " << c[2] << " " << c[3];
  return out.str();
}

std::string Vec(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out.precision(17);
  out << v.x() << " " << v.y() << " " << v.z();
  return out.str();
}

// MJCF geom attributes of a distractor: type, size (MuJoCo's half sizes), pose.
std::string DistractorGeom(const sim::DistractorSpec& d, std::size_t index) {
  std::ostringstream out;
  out.precision(17);
  out << "<geom name=\"" << kDistractorGeomPrefix << index << "\" type=\"";
  switch (d.shape) {
    case sim::DistractorSpec::Shape::kBox:
      out << "box\" size=\"" << 0.5 * d.size_m[0] << " " << 0.5 * d.size_m[1] << " "
          << 0.5 * d.size_m[2];
      break;
    case sim::DistractorSpec::Shape::kSphere:
      out << "sphere\" size=\"" << d.size_m[0];
      break;
    case sim::DistractorSpec::Shape::kCylinder:
      out << "cylinder\" size=\"" << d.size_m[0] << " " << 0.5 * d.size_m[1];
      break;
  }
  const Eigen::Quaterniond q(RotationFromRpy(d.rpy_rad));
  out << "\" pos=\"" << Vec(d.position_W) << "\" quat=\"" << q.w() << " " << q.x() << " "
      << q.y() << " " << q.z() << "\" rgba=\"" << Rgba(d.rgba) << "\" group=\"" << kFloorGroup
      << "\" contype=\"0\" conaffinity=\"0\"/>";
  return out.str();
}

}  // namespace

std::string DecorateMjcf(const std::string& mjcf, const DecorSpec& spec) {
  const std::string worldbody = "<worldbody>";
  const std::size_t at = mjcf.find(worldbody);
  if (at == std::string::npos) {
    throw RenderError(RenderErrorKind::kModel, "the generated scene has no <worldbody>");
  }
  for (const char* own : {"<visual>", "<statistic"}) {
    if (mjcf.find(own) != std::string::npos) {
      throw RenderError(RenderErrorKind::kModel, std::string("the generated scene already has a ") +
                                                     own + " section; the renderer adds its own");
    }
  }
  const sim::LightSpec& light = spec.appearance.light;
  std::ostringstream head, body;
  head << "<statistic extent=\"" << kSceneExtent_m << "\"/>\n  <visual>\n"
       << "    <global offwidth=\"" << spec.width << "\" offheight=\"" << spec.height << "\"/>\n"
       << "    <quality offsamples=\"" << spec.samples << "\" numslices=\"" << kNumSlices
       << "\" numstacks=\"" << kNumStacks << "\" shadowsize=\"" << kShadowMapSide
       << "\"/>\n"
       << "    <headlight ambient=\"" << Grey(light.headlight_ambient) << "\" diffuse=\""
       << Grey(light.headlight_diffuse) << "\" specular=\"0.05 0.05 0.05\"/>\n"
       << "    <map znear=\"0.01\" zfar=\"50\" shadowclip=\"" << kShadowClip << "\"/>\n"
       << "  </visual>\n"
       << "  <asset>\n"
       << "    <texture name=\"kinecal_sky\" type=\"skybox\" builtin=\"gradient\" "
          "rgb1=\"0.86 0.90 0.95\" rgb2=\"0.55 0.62 0.72\" width=\"256\" height=\"256\"/>\n"
       << "    <texture name=\"kinecal_checker\" type=\"2d\" builtin=\"checker\" "
          "rgb1=\"0.78 0.78 0.76\" rgb2=\"0.66 0.66 0.64\" width=\""
       << kFloorTextureSide << "\" height=\"" << kFloorTextureSide << "\"/>\n"
       << "    <material name=\"kinecal_floor\" texture=\"kinecal_checker\" texrepeat=\""
       << kFloorTileRepeat << " " << kFloorTileRepeat << "\" rgba=\""
       << Rgba(spec.appearance.floor_rgba) << "\"/>\n"
       << "  </asset>\n  ";
  const Eigen::Vector3d dir = light.direction_W.normalized();
  body << "\n    <light name=\"kinecal_key\" directional=\"true\" castshadow=\""
       << (light.shadows ? "true" : "false") << "\" pos=\""
       << Vec(spec.light_target_W - kLightDistance_m * dir) << "\" dir=\"" << Vec(light.direction_W)
       << "\" diffuse=\"" << Grey(light.diffuse) << "\" specular=\"" << Grey(light.specular)
       << "\"/>\n"
       << "    <geom name=\"" << kFloorGeom << "\" type=\"plane\" size=\""
       << spec.floor_half_size_m << " " << spec.floor_half_size_m
       << " 0.05\" material=\"kinecal_floor\" group=\"" << kFloorGroup
       << "\" contype=\"0\" conaffinity=\"0\"/>";
  for (std::size_t i = 0; i < spec.appearance.distractors.size(); ++i) {
    body << "\n    " << DistractorGeom(spec.appearance.distractors[i], i);
  }
  std::string out = mjcf;
  out.insert(at + worldbody.size(), body.str());
  out.insert(at, head.str());
  return out;
}

ShapeRole ClassifyShape(const sim::LinkShape& shape, int link_index, int links) {
  if (link_index == 0) return ShapeRole::kBase;
  const bool cylinder = shape.type == sim::LinkShape::Type::kCylinder;
  const Eigen::Vector3d z_link = shape.T_link_geom.rotation().col(2);
  const bool on_axis = cylinder && z_link.z() > kAlignedCos &&
                       shape.T_link_geom.translation().head<2>().norm() < kOnOrigin_m;
  if (on_axis && shape.T_link_geom.translation().norm() < kOnOrigin_m) return ShapeRole::kHousing;
  if (on_axis && link_index == links - 1) return ShapeRole::kFlange;
  return ShapeRole::kTube;
}

std::array<float, 4> RoleColor(ShapeRole role) {
  switch (role) {
    case ShapeRole::kBase:
      return kUrBaseGrey;
    case ShapeRole::kHousing:
      return kUrGrey;
    case ShapeRole::kTube:
      return kUrTubeGrey;
    case ShapeRole::kFlange:
      return kFlangeMetal;
    case ShapeRole::kCoupler:
      return kCouplerDark;
  }
  return kUrGrey;
}

std::array<float, 4> JointCapColor() { return kUrCapBlue; }

}  // namespace kinecal::render
