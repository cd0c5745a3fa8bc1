#include "kinecal/ros_output.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "kinecal/input_error.h"
#include "kinecal/result_json.h"
#include "kinecal/robot_model.h"
#include "kinecal/text.h"

namespace kinecal {
namespace {

/// Longest name IsRosName accepts (frame ids and link names are short; this bounds echoes).
constexpr std::size_t kMaxRosNameLength = 256;
/// Digits after the point in the ROS output: 1e-10 m and 1e-10 of a unit quaternion, so that the
/// printed numbers read back to 1e-9.
constexpr int kRosDecimals = 10;

constexpr const char* kRosNameRule =
    "1 to 256 of the letters A-Z a-z, digits, '_', '-', '.' and '/', starting with a letter, digit "
    "or '_' (it goes into a shell command line and XML unquoted)";

bool IsRosChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || c == '.' || c == '/';
}

void RequireRosName(const std::string& name, const char* what) {
  if (!IsRosName(name)) {
    throw std::invalid_argument(std::string(what) + " '" + name +
                                "' is not a ROS name: " + kRosNameRule);
  }
}

// A value printed with kRosDecimals, without a sign when it prints as zero.
std::string Number(double v) {
  const double half_step = 0.5 * std::pow(10.0, -kRosDecimals);
  if (std::abs(v) < half_step) v = 0.0;
  char buf[64];
  const int n = std::snprintf(buf, sizeof buf, "%.*f", kRosDecimals, v);
  if (n < 0 || static_cast<std::size_t>(n) >= sizeof buf) {
    throw std::invalid_argument("ROS output: value " + std::to_string(v) + " is out of range");
  }
  return buf;
}

}  // namespace

bool IsRosName(std::string_view name) {
  if (name.empty() || name.size() > kMaxRosNameLength) return false;
  if (name.front() == '/' || name.front() == '-' || name.front() == '.') return false;
  for (const char c : name) {
    if (!IsRosChar(c)) return false;
  }
  return true;
}

void CheckRosName(const std::string& option, const std::string& name) {
  if (!IsRosName(name)) throw InputError(option, 0, "", "'" + name + "': " + kRosNameRule);
}

void CheckRosPrefix(const std::string& option, const std::string& prefix) {
  if (!prefix.empty()) CheckRosName(option, prefix);
}

RosRobotFrame RosFrameFromUrdf(const std::string& xml, const std::string& source_name,
                               const std::string& root_link, const std::string& ros_link,
                               const std::string& prefix, const std::string& option,
                               const std::string& prefix_option) {
  CheckRosPrefix(prefix_option, prefix);
  RosRobotFrame f;
  f.link = !ros_link.empty()                            ? ros_link
           : UrdfHasLink(xml, source_name, "base_link") ? "base_link"
                                                        : root_link;
  CheckRosName(ros_link.empty() ? source_name : option, f.link);
  f.frame_id = prefix + f.link;
  CheckRosName(prefix_option, f.frame_id);  // both parts pass; together they may be too long
  f.root_link = root_link;
  f.T_frame_root = FixedLinkTransform(xml, source_name, f.link, root_link);
  f.tree_root = UrdfRootLink(xml, source_name);
  return f;
}

RosRobotFrame RosFrameWithoutUrdf(const std::string& link, const std::string& prefix,
                                  const std::string& option, const std::string& prefix_option) {
  CheckRosPrefix(prefix_option, prefix);
  CheckRosName(option, link);
  RosRobotFrame f;
  f.link = link;
  f.frame_id = prefix + link;
  CheckRosName(prefix_option, f.frame_id);
  f.root_link = link;
  return f;
}

Pose RosTransform(const Pose& T_M1_M2, const RosRobotFrame& robot1, const RosRobotFrame& robot2) {
  const Pose& T_F1_M1 = robot1.T_frame_root;
  const Pose T_M2_F2 = robot2.T_frame_root.inverse();
  return T_F1_M1 * T_M1_M2 * T_M2_F2;
}

std::string StaticTransformPublisherCommand(const Pose& T_parent_child, const std::string& parent,
                                            const std::string& child) {
  RequireRosName(parent, "parent frame");
  RequireRosName(child, "child frame");
  const Eigen::Vector3d& t = T_parent_child.translation();
  Eigen::Quaterniond q = T_parent_child.quaternion();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // the same rotation; one sign for the same bytes
  return "ros2 run tf2_ros static_transform_publisher --x " + Number(t.x()) + " --y " +
         Number(t.y()) + " --z " + Number(t.z()) + " --qx " + Number(q.x()) + " --qy " +
         Number(q.y()) + " --qz " + Number(q.z()) + " --qw " + Number(q.w()) + " --frame-id " +
         parent + " --child-frame-id " + child;
}

std::string UrdfFixedJoint(const Pose& T_parent_child, const std::string& joint_name,
                           const std::string& parent, const std::string& child) {
  RequireRosName(joint_name, "joint");
  RequireRosName(parent, "parent link");
  RequireRosName(child, "child link");
  return "<joint name=\"" + joint_name + "\" type=\"fixed\">\n  <parent link=\"" + parent +
         "\"/>\n  <child link=\"" + child + "\"/>\n  " + UrdfOrigin(T_parent_child, kRosDecimals) +
         "\n</joint>\n";
}

std::string FormatRosOutput(const Pose& T_M1_M2, const RosRobotFrame& robot1,
                            const RosRobotFrame& robot2, const std::string& joint_name) {
  const Pose T_F1_F2 = RosTransform(T_M1_M2, robot1, robot2);
  // Frame ids and the joint name passed IsRosName (the command and the joint check again); the
  // links below appear in comments only, made printable so that none can end a comment line.
  const std::string root1 = Printable(robot1.root_link), root2 = Printable(robot2.root_link);
  const std::string tree_root2 = Printable(robot2.tree_root);
  std::string out =
      "# ROS 2 (Humble and later): " + robot2.frame_id + " in " + robot1.frame_id + "\n# = ";
  const bool from_urdf = !robot1.tree_root.empty() && !robot2.tree_root.empty();
  if (robot1.link != robot1.root_link) {
    out += "T_" + robot1.link + "_" + root1 + " (robot 1's URDF) * ";
  }
  out += "T_M1_M2";
  if (robot2.link != robot2.root_link) {
    out += " * T_" + root2 + "_" + robot2.link + " (robot 2's URDF)";
  }
  out += from_urdf ? "; T_M1_M2 is " + root2 + " (robot 2) in " + root1 +
                         " (robot 1), the links the solve used\n"
                   : " as solved: no URDF, so the frames are the pose pairs' own, named " +
                         robot1.link + " and " + robot2.link + "\n";
  if (!robot2.tree_root.empty() && robot2.link != robot2.tree_root) {
    out += "# note: " + robot2.link + " has a parent in robot 2's URDF (its root is " + tree_root2 +
           "); a tf frame has one parent, so the child of this transform should be the root\n";
  }
  out += StaticTransformPublisherCommand(T_F1_F2, robot1.frame_id, robot2.frame_id) + "\n";
  out += "# URDF: a fixed joint between the two robots' trees\n";
  out += UrdfFixedJoint(T_F1_F2, joint_name, robot1.frame_id, robot2.frame_id);
  return out;
}

}  // namespace kinecal
