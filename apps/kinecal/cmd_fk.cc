// kinecal fk --urdf FILE [--calibration FILE] --joints q0,...,q5 [--json]
#include <iostream>
#include <memory>

#include "commands.h"
#include "kinecal/input_error.h"
#include "kinecal/text.h"
#include "kinecal/result_json.h"
#include "kinecal/robot_model.h"

namespace kinecal::cli {

RunFn AddFkCommand(CLI::App& app) {
  struct Args {
    std::string urdf, calibration, joints, root = "base", tip = "tool0";
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("fk", "Forward kinematics: the tip pose in the root frame");
  sub->add_option("--urdf", args->urdf, "robot URDF")->required();
  sub->add_option("--calibration", args->calibration, "UR calibration.conf with DH deltas");
  sub->add_option("--joints", args->joints, "joint values q0,q1,... [rad]")->required();
  sub->add_option("--root", args->root, "root link")->capture_default_str();
  sub->add_option("--tip", args->tip, "tip link")->capture_default_str();
  sub->add_flag("--json", args->json, "print {\"pose\": 4x4 row-major} as JSON");
  return [args]() {
    RobotModel model = RobotModel::FromUrdfFile(args->urdf, args->root, args->tip);
    if (!args->calibration.empty()) {
      try {
        model = model.WithDhDeltas(ReadUrCalibration(args->calibration));
      } catch (const std::invalid_argument& e) {
        throw InputError(args->calibration, 0, "", e.what());
      }
    }
    std::string joints = args->joints;
    const std::vector<std::string> fields = SplitCsvLine(joints);
    Eigen::VectorXd q(static_cast<Eigen::Index>(fields.size()));
    for (size_t i = 0; i < fields.size(); ++i) {
      if (!ParseFiniteDouble(fields[i], &q[static_cast<Eigen::Index>(i)])) {
        throw InputError("--joints", 0, "q" + std::to_string(i), "not a number: '" + fields[i] + "'");
      }
    }
    if (q.size() != model.dof()) {
      throw InputError("--joints", 0, "", "got " + std::to_string(q.size()) + " values, " +
                                              args->urdf + " has " + std::to_string(model.dof()) +
                                              " joints");
    }
    const Pose T_root_tip = model.Fk(q);
    if (args->json) {
      nlohmann::json j;
      j["pose"] = PoseToJson(T_root_tip);
      j["root"] = args->root;
      j["tip"] = args->tip;
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << DescribePose("T_" + args->root + "_" + args->tip, T_root_tip);
    }
    return static_cast<int>(kExitOk);
  };
}

}  // namespace kinecal::cli
