// The ROS 2 output that `calibrate` and `solve` print and `--ros FILE` writes (docs/ros.md): its
// options and the one place that prints and writes it.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "kinecal/ros_output.h"

namespace kinecal::cli {

struct RosArgs {
  std::string file;                        ///< --ros FILE (empty: print only)
  std::string prefix1 = "robot1/";         ///< --ros-prefix1: tf prefix of robot 1's frames
  std::string prefix2 = "robot2/";         ///< --ros-prefix2
  std::string joint = "robot1_to_robot2";  ///< --ros-joint: the URDF joint's name
  std::string frame;                       ///< calibrate --ros-frame (empty: base_link if the
                                           ///< URDF has it, else the --root link)
  std::string link = "base";               ///< solve --ros-link: the pose pairs' frames
  std::vector<const CLI::Option*> options;  ///< the options above (AddRosOptions)
  /// Whether any --ros* option was given: then a name that cannot be used is an error.
  bool asked() const;
};

/// Adds --ros, --ros-prefix1, --ros-prefix2 and --ros-joint, and --ros-frame (`with_urdf`:
/// calibrate, whose URDFs give the fixed transform to that frame) or --ros-link (solve: no URDF,
/// the pairs' own frames named as they are).
void AddRosOptions(CLI::App* sub, RosArgs* args, bool with_urdf);

/// Both robots' ROS frames from their URDF files (calibrate), `root_link` the chain root the
/// solve uses. Throws InputError for a refused name or a link the URDF cannot connect.
struct RosFrames {
  RosRobotFrame robot1, robot2;
};
RosFrames RosFramesFromUrdfs(const RosArgs& args, const std::string& urdf1,
                             const std::string& urdf2, const std::string& root_link);
/// RosFramesFromUrdfs when a --ros* option was given (its errors stop the command); without one, a
/// URDF whose links cannot be named in ROS (a name tf2 refuses) does not stop the calibration:
/// the result is empty and *note says why the ROS output is left out.
std::optional<RosFrames> RosFramesIfNameable(const RosArgs& args, const std::string& urdf1,
                                             const std::string& urdf2, const std::string& root_link,
                                             std::string* note);
/// Both robots' ROS frames without URDFs (solve): prefix + --ros-link.
RosFrames RosFramesWithoutUrdfs(const RosArgs& args);

/// Prints FormatRosOutput to stdout and, with --ros, writes the same text to that file
/// atomically (OutputError, exit 1, when it cannot be written). `ok`: the solve's status is ok;
/// otherwise nothing is printed or written and stderr says why the file was not written.
void EmitRosOutput(const RosArgs& args, const RosFrames& frames, const Pose& T_M1_M2, bool ok,
                   const std::string& command);
/// The same for frames that may be missing (RosFramesIfNameable): then only the note is printed.
void EmitRosOutput(const RosArgs& args, const std::optional<RosFrames>& frames,
                   const std::string& note, const Pose& T_M1_M2, bool ok,
                   const std::string& command);

}  // namespace kinecal::cli
