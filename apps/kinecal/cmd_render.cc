// kinecal render SCENARIO.yaml --out DIR [--camera NAME]... [--size WxH] [--pose K]
//   [--session calibration|evaluation] [--silhouette] [--msaa N] [--no-overlay] [--no-axes]
// One PNG per camera (all the scenario's cameras unless --camera is given) of the cell at its
// start pose, or at stationary pose K of a session (the session is simulated up to that pose),
// each with the camera's pinhole model beside it (<picture>.camera.json: K and T_W_C, OpenCV
// convention, see kinecal/render/camera.h).
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"
#include "kinecal/result_json.h"
#include "kinecal/sim/scenario.h"
#include "kinecal/sim/simulate.h"
#include "render_args.h"
#include "kinecal/dataset/whole_scenario.h"

#ifdef KINECAL_HAVE_RENDER
#include "kinecal/render/camera.h"
#include "kinecal/render/png_io.h"
#include "kinecal/render/render_error.h"
#include "kinecal/render/snapshots.h"
#endif

namespace kinecal::cli {
namespace {

struct Args {
  std::string scenario, out, session = "calibration";
  int pose = -1;
  bool silhouette = false;
  RenderArgs render;
};

#ifdef KINECAL_HAVE_RENDER
// The simulation diverged on the way to --pose (exit 4).
struct Diverged : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The true joint values at the end of the dwell at pose K, simulated from the session start.
struct PoseState {
  Eigen::VectorXd q1, q2;
  double t = 0.0;
};

PoseState SimulateToPose(sim::Cell& cell, const sim::Scenario& scenario, const Args& args) {
  const sim::PlanResult plan = sim::PlanScenarioSession(cell, scenario, args.session);
  if (!plan.ok) {
    throw InputError(scenario.source, 0, "operator", args.session + " session: " + plan.message);
  }
  const int poses = static_cast<int>(plan.targets.size());
  if (args.pose >= poses) {
    throw InputError("command line", 0, "--pose",
                     "the " + args.session + " session has poses 0.." + std::to_string(poses - 1) +
                         ", not " + std::to_string(args.pose));
  }
  const std::vector<sim::PlannedTarget> prefix(plan.targets.begin(),
                                               plan.targets.begin() + args.pose + 1);
  std::optional<PoseState> state;
  sim::SimulateOptions options;
  options.record_trajectory = false;
  options.on_stationary = [&](const sim::SessionState& s) {
    if (s.pose == args.pose) state = PoseState{*s.q1, *s.q2, s.t};
  };
  sim::SessionResult session;
  std::string message;
  if (!sim::RunSession(cell, scenario, prefix, args.session, options, &session, &message)) {
    throw Diverged("simulating to pose " + std::to_string(args.pose) + ": " + message);
  }
  if (!state) {
    throw std::runtime_error("the pair did not come to rest at " + args.session + " pose " +
                             std::to_string(args.pose));
  }
  return *state;
}

// The pinhole model of a picture, for vision tools (OpenCV, COLMAP, ...).
nlohmann::json CameraJson(const std::string& name, const render::CameraModel& model,
                          const render::RenderOptions& options) {
  nlohmann::json K = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) K.push_back({model.K(r, 0), model.K(r, 1), model.K(r, 2)});
  return {{"camera", name},
          {"width", options.width},
          {"height", options.height},
          {"K", K},
          {"T_W_C", PoseToJson(model.T_W_C)},
          {"convention", "OpenCV pinhole, no distortion: (u, v, 1) ~ K p_C, u the column and v the "
                         "row from the top, (0, 0) the centre of the top-left pixel; camera frame "
                         "x right, y down, z along the view; T_W_C = camera pose in the world"}};
}

int Run(const Args& args) {
  const sim::Scenario scenario = dataset::LoadWholeScenario(args.scenario);
  const render::RenderOptions options = ToRenderOptions(args.render);
  const std::vector<render::CameraSpec> cameras = SelectCameras(scenario, args.render, "");
  sim::Cell cell = sim::BuildCell(scenario);
  render::CheckTrackedBodies(scenario, cell, cameras);
  PoseState state{cell.home.q1, cell.home.q2, 0.0};
  if (args.pose >= 0) state = SimulateToPose(cell, scenario, args);
  render::CellRenderer renderer(scenario, cell, options);
  renderer.SetJointPositions(state.q1, state.q2);
  CreateOutputDirectory(args.out);
  for (const render::CameraSpec& camera : cameras) {
    render::Overlay overlay;
    std::string file = camera.name + ".png";
    if (args.pose >= 0) {
      overlay = {args.session, args.pose, state.t, camera.name};
      file = render::SnapshotFileName(args.session, args.pose, camera.name);
    } else {
      overlay = {scenario.name + "  start pose", -1, -1.0, camera.name};
    }
    if (args.render.no_overlay) overlay = {};
    if (args.silhouette) file = file.substr(0, file.size() - 4) + "_silhouette.png";
    const std::string path = (std::filesystem::path(args.out) / file).string();
    render::WritePng(path, args.silhouette ? renderer.RenderSilhouette(camera)
                                           : renderer.Render(camera, overlay));
    std::cout << path << "\n";
    const std::string model_path = path.substr(0, path.size() - 4) + ".camera.json";
    WriteFileAtomic(model_path,
                    CameraJson(camera.name, renderer.Camera(camera), options).dump(2) + "\n");
  }
  return kExitOk;
}
#endif

}  // namespace

RunFn AddRenderCommand(CLI::App& app) {
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "render", "Offscreen pictures (PNG) of a scenario's cell at its start pose or a stationary pose");
  sub->add_option("scenario", args->scenario, "scenario YAML file")->required();
  sub->add_option("--out", args->out, "output directory")->required();
  sub->add_option("--pose", args->pose, "stationary pose K of the session (0-based); default: start pose")
      ->check(CLI::Range(0, std::numeric_limits<int>::max()));
  sub->add_option("--session", args->session, "session of --pose")
      ->check(CLI::IsMember({"calibration", "evaluation"}))
      ->capture_default_str();
  sub->add_flag("--silhouette", args->silhouette,
                "write masks instead: arms and coupler non-black, the rest black (<camera>_silhouette.png)");
  AddRenderArgs(sub, &args->render);
  return [args]() {
#ifdef KINECAL_HAVE_RENDER
    try {
      return Run(*args);
    } catch (const Diverged& e) {
      std::cerr << "kinecal render: simulation diverged: " << e.what() << "\n";
      return int{kExitDiverged};
    } catch (const render::RenderError& e) {
      std::cerr << "kinecal render: " << e.what() << "\n";
      return int{e.kind() == render::RenderErrorKind::kUnknownCamera ? kExitBadInput
                                                                       : kExitFailure};
    }
#else
    std::cerr << "kinecal render: " << kNoRenderSupport << "\n";
    return int{kExitFailure};
#endif
  };
}

}  // namespace kinecal::cli
