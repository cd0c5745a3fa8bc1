// The render-only additions to the generated cell: a floor, lights, a sky, offscreen buffer
// size, and the appearance (colour role) of every robot shape. The physics scene text from
// sim::BuildPairMjcf is not changed for simulation; only the renderer's copy is decorated.
#pragma once

#include <array>
#include <string>

#include "urdf_links.h"

namespace kinecal::render {

/// Offscreen buffer and look of the decorated scene.
struct DecorSpec {
  int width = 640, height = 480;  ///< offscreen buffer (m->vis.global.offwidth/offheight)
  int samples = 4;                ///< offscreen multisampling
  double floor_half_size_m = 3.0;
};

/// Name of the floor geom added by DecorateMjcf.
inline constexpr const char* kFloorGeom = "kinecal_floor";
/// Geom group of the floor (switched off for silhouettes) and of hidden physics shapes.
inline constexpr int kFloorGroup = 2;
inline constexpr int kHiddenGroup = 5;

/// `mjcf` with <statistic> (a fixed extent), <visual>, <asset> (checker floor, sky gradient) and a
/// floor plane and lights at the top of <worldbody>. Throws RenderError(kModel) if the text has
/// no <worldbody> or already has a <visual> or <statistic> section (it would be ambiguous which
/// one wins).
std::string DecorateMjcf(const std::string& mjcf, const DecorSpec& spec);

/// What a robot shape is, for its colour.
enum class ShapeRole {
  kBase,     ///< the base plate of the root link
  kHousing,  ///< a joint housing: cylinder on the link's joint axis (gets blue end caps)
  kTube,     ///< an arm tube or any other shape
  kFlange,   ///< the tool flange of the last link
  kCoupler,  ///< a coupler half
};

/// Classifies a URDF visual shape of link `link_index` (0 = root link) of a chain of `links`.
ShapeRole ClassifyShape(const sim::LinkShape& shape, int link_index, int links);

/// RGBA of a role, and the UR light blue of the joint caps.
std::array<float, 4> RoleColor(ShapeRole role);
std::array<float, 4> JointCapColor();

}  // namespace kinecal::render
