// The render-only additions to the generated cell: a floor, lights, a sky, offscreen buffer
// size, and the appearance (colour role) of every robot shape. The physics scene text from
// sim::BuildPairMjcf is not changed for simulation; only the renderer's copy is decorated.
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>

#include "kinecal/sim/appearance.h"
#include "urdf_links.h"

namespace kinecal::render {

/// Offscreen buffer and look of the decorated scene.
struct DecorSpec {
  int width = 640, height = 480;  ///< offscreen buffer (m->vis.global.offwidth/offheight)
  int samples = 4;                ///< offscreen multisampling
  double floor_half_size_m = 3.0;
  /// The scenario's look (kinecal/sim/appearance.h): lights, floor tint, distractors (the
  /// shapes' colours are the renderer's, CellScene).
  sim::AppearanceSpec appearance;
  /// Where the key light's shadow camera looks (the cell's centre): the light stands
  /// kLightDistance_m before it against its direction.
  Eigen::Vector3d light_target_W{0.7, 0.0, 0.5};
};

/// How far the key light stands from DecorSpec::light_target_W [m].
inline constexpr double kLightDistance_m = 4.5;

/// Name of the floor geom added by DecorateMjcf.
inline constexpr const char* kFloorGeom = "kinecal_floor";
/// Name of distractor i's geom: this prefix and i.
inline constexpr const char* kDistractorGeomPrefix = "kinecal_distractor_";
/// Geom group of the floor and the distractors (switched off for silhouettes) and of hidden
/// physics shapes.
inline constexpr int kFloorGroup = 2;
inline constexpr int kHiddenGroup = 5;

/// `mjcf` with <statistic> (a fixed extent), <visual> (with the headlight of the appearance),
/// <asset> (checker floor tinted by appearance.floor_rgba, sky gradient) and, at the top of
/// <worldbody>, the key light of the appearance, a floor plane and the distractors (render-only
/// geoms: no contact, no mass, in kFloorGroup). Throws RenderError(kModel) if the text has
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
