// The calibrated base-to-base transform for ROS 2 users: a tf2 static_transform_publisher command
// line and a URDF fixed joint between the two robots' trees (`calibrate` and `solve`, --ros;
// docs/ros.md).
//
// kinecal's T_M1_M2 is between the frames the solve used: the chains' root links (`base` in the
// shipped UR models = DH frame 0, the controller's base). A ROS tf tree is connected at other
// links, usually `base_link`, which UR's descriptions put Rz(pi) away from `base`. So each robot
// names its ROS frame with the fixed transform between that frame and the solve's root, and the
// published transform is T_F1_F2 = T_F1_M1 * T_M1_M2 * T_M2_F2.
#pragma once

#include <string>
#include <string_view>

#include "kinecal/se3.h"

namespace kinecal {

/// Whether `name` can go into a shell command line and an XML attribute as it is: 1 to 256 of
/// the letters A-Z a-z, digits, '_', '-', '.' and '/', starting with a letter, digit or '_'
/// (tf2 frame ids must not start with '/'; a leading '-' would read as an option). Nothing
/// that needs quoting or escaping (whitespace, quotes, '<', '>', '&', '$', ...) passes.
bool IsRosName(std::string_view name);
/// Throws InputError(`option`, "...") naming the value and the rule unless IsRosName(name).
void CheckRosName(const std::string& option, const std::string& name);
/// Throws InputError(`option`, ...) unless `prefix` is empty or IsRosName(prefix) (a tf prefix,
/// e.g. "robot1/" or "robot1_").
void CheckRosPrefix(const std::string& option, const std::string& prefix);

/// One robot's frame in the ROS tf tree: its id (prefix + link) and where the solve's root frame
/// M is in it.
struct RosRobotFrame {
  std::string frame_id;   ///< e.g. "robot1/base_link"
  std::string link;       ///< the link in the robot's URDF, e.g. "base_link"
  std::string root_link;  ///< the link the solve used (M), e.g. "base"
  Pose T_frame_root;      ///< T_F_M: M in the ROS frame F (identity when link == root_link)
  std::string tree_root;  ///< the URDF's root link; empty without a URDF (`solve`)
};

/// A robot's ROS frame from its URDF text: `ros_link` (empty: `base_link` if the URDF has it,
/// else `root_link`) with T_frame_root = FixedLinkTransform(xml, ros_link, root_link), named
/// `prefix` + link. Throws InputError naming `source_name` for a link that is missing or joined
/// to the root by a moving joint, naming `option` for a link name IsRosName refuses, and naming
/// `prefix_option` for a refused prefix.
RosRobotFrame RosFrameFromUrdf(const std::string& xml, const std::string& source_name,
                               const std::string& root_link, const std::string& ros_link,
                               const std::string& prefix, const std::string& option,
                               const std::string& prefix_option);
/// A robot's ROS frame without a URDF (`solve`): `link` is the frame the poses are in, named as
/// such (T_frame_root = identity). Throws InputError as RosFrameFromUrdf.
RosRobotFrame RosFrameWithoutUrdf(const std::string& link, const std::string& prefix,
                                  const std::string& option, const std::string& prefix_option);

/// T_F1_F2 = T_F1_M1 * T_M1_M2 * T_M2_F2: robot 2's ROS frame in robot 1's.
Pose RosTransform(const Pose& T_M1_M2, const RosRobotFrame& robot1, const RosRobotFrame& robot2);

/// `ros2 run tf2_ros static_transform_publisher --x X --y Y --z Z --qx QX --qy QY --qz QZ --qw QW
/// --frame-id PARENT --child-frame-id CHILD` (ROS 2 Humble and later) publishing T_parent_child:
/// metres and the unit quaternion with qw >= 0, 10 decimals (reads back to 1e-9). Both names
/// must pass IsRosName (std::invalid_argument otherwise).
std::string StaticTransformPublisherCommand(const Pose& T_parent_child, const std::string& parent,
                                            const std::string& child);
/// A URDF fixed joint (lines ending in '\n', indented by two spaces inside the element):
///   <joint name="NAME" type="fixed">
///     <parent link="PARENT"/>
///     <child link="CHILD"/>
///     <origin xyz="..." rpy="..."/>    (UrdfOrigin with 10 decimals)
///   </joint>
/// The names must pass IsRosName (std::invalid_argument otherwise).
std::string UrdfFixedJoint(const Pose& T_parent_child, const std::string& joint_name,
                           const std::string& parent, const std::string& child);

/// The text `calibrate` and `solve` print and --ros writes: '#' comments naming the frames and
/// how T_F1_F2 was composed, the static_transform_publisher command and the URDF joint (named
/// `joint_name`), and a note when robot 2's link is not its URDF's root (a tf frame has one
/// parent: attaching a non-root link gives it a second one).
std::string FormatRosOutput(const Pose& T_M1_M2, const RosRobotFrame& robot1,
                            const RosRobotFrame& robot2, const std::string& joint_name);

}  // namespace kinecal
