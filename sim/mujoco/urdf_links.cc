#include "urdf_links.h"

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"

namespace kinecal::sim {
namespace {

Pose ToPose(const urdf::Pose& p) {
  const Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  return Pose::FromProjected(q.normalized().toRotationMatrix(),
                             Eigen::Vector3d(p.position.x, p.position.y, p.position.z));
}

bool ToShape(const urdf::Geometry& g, const Pose& origin, LinkShape* out) {
  out->T_link_geom = origin;
  switch (g.type) {
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      out->type = LinkShape::Type::kCylinder;
      out->size = Eigen::Vector3d(c.radius, c.length, 0.0);
      return true;
    }
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(g);
      out->type = LinkShape::Type::kBox;
      out->size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
      return true;
    }
    case urdf::Geometry::SPHERE: {
      const auto& s = static_cast<const urdf::Sphere&>(g);
      out->type = LinkShape::Type::kSphere;
      out->size = Eigen::Vector3d(s.radius, 0.0, 0.0);
      return true;
    }
    default:
      return false;  // meshes are not used by the shipped models
  }
}

LinkData ReadLink(const urdf::Link& link, const std::string& path, ShapeSource source) {
  LinkData out;
  out.name = link.name;
  if (link.inertial) {
    const urdf::Inertial& in = *link.inertial;
    out.mass = in.mass;
    const Pose T_link_inertial = ToPose(in.origin);
    out.com = T_link_inertial.translation();
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Eigen::Matrix3d& R = T_link_inertial.rotation();
    out.inertia = R * I * R.transpose();
  }
  const bool use_collisions = source == ShapeSource::kCollision
                                  ? !link.collision_array.empty()
                                  : link.visual_array.empty();
  const std::size_t n = use_collisions ? link.collision_array.size() : link.visual_array.size();
  for (std::size_t i = 0; i < n; ++i) {
    const urdf::GeometrySharedPtr g =
        use_collisions ? link.collision_array[i]->geometry : link.visual_array[i]->geometry;
    const urdf::Pose& origin =
        use_collisions ? link.collision_array[i]->origin : link.visual_array[i]->origin;
    if (!g) continue;
    LinkShape shape;
    if (!ToShape(*g, ToPose(origin), &shape)) {
      throw InputError(path, 0, "link",
                       "link '" + link.name + "': only cylinder, box and sphere geometry is supported");
    }
    out.shapes.push_back(shape);
  }
  return out;
}

}  // namespace

std::vector<LinkData> ReadChainLinks(const std::string& urdf_path, const RobotModel& model,
                                     ShapeSource source) {
  const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(ReadFile(urdf_path));
  if (!urdf_model) throw InputError(urdf_path, 0, "", "not a valid URDF");
  std::vector<LinkData> out;
  std::vector<std::string> names{model.root_link()};
  for (const JointInfo& j : model.joints()) names.push_back(j.child_link);
  for (const std::string& name : names) {
    const urdf::LinkConstSharedPtr link = urdf_model->getLink(name);
    if (!link) throw InputError(urdf_path, 0, "link", "link '" + name + "' not found");
    out.push_back(ReadLink(*link, urdf_path, source));
  }
  return out;
}

}  // namespace kinecal::sim
