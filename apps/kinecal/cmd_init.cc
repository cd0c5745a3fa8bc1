// kinecal init --robot1 URDF --robot2 URDF --base2 x,y,z,roll,pitch,yaw [--base1 ...]
//              --coupler FILE [--coupler-pose x,y,z,roll,pitch,yaw] [--poses N] [--name NAME]
//              --out cell.yaml
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.h"
#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"
#include "kinecal/sim/cell_init.h"
#include "kinecal/sim/scenario.h"
#include "kinecal/text.h"

namespace kinecal::cli {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// "x,y,z,roll,pitch,yaw" with x, y, z in `length_scale` units of m (1: m, 1e-3: mm) and the
// angles in degrees (fixed-axis, as the scenarios' rpy_deg).
Pose PoseArg(const std::string& option, const std::string& text, double length_scale) {
  const std::vector<std::string> f = SplitCsvLine(text);
  if (f.size() != 6) {
    throw InputError(option, 0, "", "expected x,y,z,roll,pitch,yaw (6 numbers), got '" + text + "'");
  }
  double v[6];
  for (int i = 0; i < 6; ++i) {
    if (!ParseFiniteDouble(f[i], &v[i])) {
      throw InputError(option, 0, "", "not a number: '" + f[i] + "'");
    }
  }
  return Pose(RotationFromRpy(Eigen::Vector3d(v[3], v[4], v[5]) * kDegToRad),
              Eigen::Vector3d(v[0], v[1], v[2]) * length_scale);
}

// `path` as the scenario at `out` should name it: relative to the scenario's directory.
std::string AsNamedFrom(const std::string& path, const std::string& out) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::absolute(fs::path(out)).parent_path();
  return fs::absolute(path).lexically_normal().lexically_relative(dir).string();
}

}  // namespace

RunFn AddInitCommand(CLI::App& app) {
  struct Args {
    std::string robot1, robot2, base1 = "0,0,0,0,0,0", base2, coupler, coupler_pose, name, out;
    int poses = 37;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "init", "Write a complete scenario for your own cell from two URDFs and a placement");
  sub->add_option("--robot1", args->robot1, "robot 1's URDF")->required();
  sub->add_option("--robot2", args->robot2, "robot 2's URDF")->required();
  sub->add_option("--base1", args->base1,
                  "robot 1's base in the world: x,y,z [m],roll,pitch,yaw [deg] (default 0)");
  sub->add_option("--base2", args->base2, "robot 2's base in the world: x,y,z [m],roll,pitch,yaw [deg]")
      ->required();
  sub->add_option("--coupler", args->coupler, "the coupler's halves (models/couplers/*.yaml)")
      ->required();
  sub->add_option("--coupler-pose", args->coupler_pose,
                  "flange 2 in flange 1: x,y,z [mm],roll,pitch,yaw [deg] (default: the halves "
                  "end to end, flange 2 facing flange 1)");
  sub->add_option("--poses", args->poses, "calibration poses (default 37)");
  sub->add_option("--name", args->name, "the scenario's name (default: the file's stem)");
  sub->add_option("--out", args->out, "the scenario file to write")->required();
  return [args]() {
    if (args->poses < 6 || args->poses > 1000) {
      throw InputError("--poses", 0, "", "must be 6 .. 1000, got " + std::to_string(args->poses));
    }
    sim::CellPlacement p;
    p.name = args->name.empty() ? std::filesystem::path(args->out).stem().string() : args->name;
    if (!IsPlainName(p.name)) throw InputError("--name", 0, "", PlainNameRule());
    p.urdf_resolved = {args->robot1, args->robot2};
    p.urdf = {AsNamedFrom(args->robot1, args->out), AsNamedFrom(args->robot2, args->out)};
    p.T_W_M = {PoseArg("--base1", args->base1, 1.0), PoseArg("--base2", args->base2, 1.0)};
    p.coupler_file_resolved = args->coupler;
    p.coupler_file = AsNamedFrom(args->coupler, args->out);
    if (!args->coupler_pose.empty()) p.T_E1_E2 = PoseArg("--coupler-pose", args->coupler_pose, 1e-3);
    p.poses = args->poses;
    const sim::CellInit cell = sim::InitScenario(p);
    // The file must load as it is, from where it is written (its paths are relative to it).
    const std::string dir =
        std::filesystem::absolute(std::filesystem::path(args->out)).parent_path().string();
    sim::ParseScenario(cell.yaml, args->out, dir);
    WriteFileAtomic(args->out, cell.yaml);
    std::cout << "wrote " << args->out << ": home at (" << cell.T_W_E1_home.translation().x()
              << ", " << cell.T_W_E1_home.translation().y() << ", "
              << cell.T_W_E1_home.translation().z() << ") m; " << cell.survey.valid << " of "
              << cell.survey.draws << " targets drawn around it reachable";
    if (cell.range_scale < 1.0) std::cout << " (the operator's ranges scaled by " << cell.range_scale << ")";
    std::cout << "; run it with: kinecal run "
              << args->out << " --out DIR\n";
    return int{kExitOk};
  };
}

}  // namespace kinecal::cli
