#include "ros_args.h"

#include <iostream>

#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"

namespace kinecal::cli {

bool RosArgs::asked() const {
  for (const CLI::Option* o : options) {
    if (o->count() > 0) return true;
  }
  return false;
}

void AddRosOptions(CLI::App* sub, RosArgs* args, bool with_urdf) {
  std::vector<const CLI::Option*>& o = args->options;
  o.push_back(sub->add_option("--ros", args->file,
                  "also write the ROS 2 output (a static_transform_publisher command and a URDF "
                  "fixed joint between the robots' frames, as printed; docs/ros.md) to this file"));
  o.push_back(sub->add_option("--ros-prefix1", args->prefix1, "tf prefix of robot 1's frames (may be empty)")
      ->capture_default_str());
  o.push_back(sub->add_option("--ros-prefix2", args->prefix2, "tf prefix of robot 2's frames (may be empty)")
      ->capture_default_str());
  o.push_back(sub->add_option("--ros-joint", args->joint, "name of the URDF joint in the ROS output")
      ->capture_default_str());
  if (with_urdf) {
    o.push_back(sub->add_option("--ros-frame", args->frame,
                    "the link of both URDFs the ROS transform connects (default: base_link when "
                    "the URDF has it, else the --root link), composed with the URDF's fixed "
                    "transform between it and --root"));
  } else {
    o.push_back(sub->add_option("--ros-link", args->link,
                    "the name, in the ROS output, of the frames the pose pairs are in (no URDF: "
                    "nothing is composed)")
        ->capture_default_str());
  }
}

RosFrames RosFramesFromUrdfs(const RosArgs& args, const std::string& urdf1,
                             const std::string& urdf2, const std::string& root_link) {
  CheckRosName("--ros-joint", args.joint);
  return {RosFrameFromUrdf(ReadFile(urdf1), urdf1, root_link, args.frame, args.prefix1,
                           "--ros-frame", "--ros-prefix1"),
          RosFrameFromUrdf(ReadFile(urdf2), urdf2, root_link, args.frame, args.prefix2,
                           "--ros-frame", "--ros-prefix2")};
}

std::optional<RosFrames> RosFramesIfNameable(const RosArgs& args, const std::string& urdf1,
                                             const std::string& urdf2, const std::string& root_link,
                                             std::string* note) {
  if (args.asked()) return RosFramesFromUrdfs(args, urdf1, urdf2, root_link);
  try {
    return RosFramesFromUrdfs(args, urdf1, urdf2, root_link);
  } catch (const InputError& e) {
    *note = std::string("no ROS output: ") + e.what() +
            " (name the frames with --ros-frame / --ros-prefix1 / --ros-prefix2)";
    return std::nullopt;
  }
}

RosFrames RosFramesWithoutUrdfs(const RosArgs& args) {
  CheckRosName("--ros-joint", args.joint);
  return {RosFrameWithoutUrdf(args.link, args.prefix1, "--ros-link", "--ros-prefix1"),
          RosFrameWithoutUrdf(args.link, args.prefix2, "--ros-link", "--ros-prefix2")};
}

void EmitRosOutput(const RosArgs& args, const RosFrames& frames, const Pose& T_M1_M2, bool ok,
                   const std::string& command) {
  if (!ok) {
    if (!args.file.empty()) {
      std::cerr << "kinecal " << command << ": " << args.file
                << " not written: the solve is not ok, so there is no transform to publish\n";
    }
    return;
  }
  const std::string text = FormatRosOutput(T_M1_M2, frames.robot1, frames.robot2, args.joint);
  std::cout << text;
  if (!args.file.empty()) {
    WriteFileAtomic(args.file, text);
    std::cout << "wrote " << args.file << "\n";
  }
}

void EmitRosOutput(const RosArgs& args, const std::optional<RosFrames>& frames,
                   const std::string& note, const Pose& T_M1_M2, bool ok,
                   const std::string& command) {
  if (frames) {
    EmitRosOutput(args, *frames, T_M1_M2, ok, command);
  } else if (ok) {
    std::cout << note << "\n";
  }
}

}  // namespace kinecal::cli
