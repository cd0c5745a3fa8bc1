// Inertials and collision shapes of a serial chain's links, read from its URDF (urdfdom). Core's
// RobotModel holds only kinematics; the scene needs mass and geometry too.
#pragma once

#include <string>
#include <vector>

#include "kinecal/robot_model.h"

namespace kinecal::sim {

struct LinkShape {
  enum class Type { kCylinder, kBox, kSphere } type = Type::kCylinder;
  Pose T_link_geom;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< cylinder (radius, length, 0); box (x,y,z); sphere (r,0,0)
};

struct LinkData {
  std::string name;
  double mass = 0.0;                 ///< 0: no inertial
  Eigen::Vector3d com = Eigen::Vector3d::Zero();           ///< in the link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();       ///< about the CoM, in the link frame
  std::vector<LinkShape> shapes;     ///< collision geometry (visuals if there is none), or the
                                     ///< visuals when read with ShapeSource::kVisual
};

/// Which URDF geometry becomes LinkData::shapes: collision shapes for physics and planning, the
/// (often longer) visual shapes for rendering (kinecal::render).
enum class ShapeSource { kCollision, kVisual };

/// The root link followed by each moving joint's child link of `model`, read from `urdf_path`.
/// Inertia tensors are rotated from the URDF inertial frame into the link frame (I = R I' R^T).
/// Throws InputError naming the file and link on an unreadable file or unsupported geometry.
std::vector<LinkData> ReadChainLinks(const std::string& urdf_path, const RobotModel& model,
                                     ShapeSource source = ShapeSource::kCollision);

}  // namespace kinecal::sim
