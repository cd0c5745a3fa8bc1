// kinecal simulate SCENARIO.yaml --out DIR [--seed N] [--snapshots] [--frames FPS] [render options]
#include <iostream>
#include <memory>

#include "commands.h"
#include "kinecal/sim/outputs.h"
#include "kinecal/sim/scenario.h"
#include "kinecal/sim/simulate.h"
#include "render_args.h"

#ifdef KINECAL_HAVE_RENDER
#include "kinecal/render/render_error.h"
#include "kinecal/render/snapshots.h"
#endif

namespace kinecal::cli {

RunFn AddSimulateCommand(CLI::App& app) {
  struct Args {
    std::string scenario, out;
    std::uint64_t seed = 0;
    bool has_seed = false;
    bool snapshots = false;
    double frames_fps = 0.0;
    RenderArgs render;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "simulate", "Simulate the two-robot experiment of a scenario and write its logs and truth");
  sub->add_option("scenario", args->scenario, "scenario YAML file")->required();
  sub->add_option("--out", args->out, "output directory")->required();
  sub->add_option("--seed", args->seed, "seed (overrides the scenario's)")
      ->each([args](const std::string&) { args->has_seed = true; });
  sub->add_flag("--snapshots", args->snapshots,
                "a PNG at every stationary pose (DIR/snapshots/<session>_pose<KK>_<camera>.png)");
  sub->add_option("--frames", args->frames_fps,
                  "a PNG frame sequence of the motion at FPS frames per simulated second "
                  "(DIR/frames/; an MP4 too when ffmpeg is installed)")
      ->check(CLI::PositiveNumber);
  // Snapshots favour speed: no anti-aliasing unless asked for (--msaa 4, as `kinecal render`).
  args->render.msaa = 0;
  AddRenderArgs(sub, &args->render);
  return [args]() {
    sim::Scenario scenario = sim::LoadScenario(args->scenario);
    if (args->has_seed) scenario.seed = args->seed;
    sim::SimulateOptions options;
    const bool pictures = args->snapshots || args->frames_fps > 0.0;
#ifdef KINECAL_HAVE_RENDER
    // Only with --snapshots / --frames does anything here touch OpenGL.
    std::unique_ptr<render::SnapshotRecorder> recorder;
    if (pictures) {
      render::SnapshotOptions so;
      so.dir = args->out;
      so.render = ToRenderOptions(args->render);
      so.overlay = !args->render.no_overlay;
      so.stationary = args->snapshots;
      so.frame_rate_hz = args->frames_fps;
      try {
        so.cameras = SelectCameras(scenario, args->render, "default");
        const sim::Cell cell = sim::BuildCell(scenario);
        recorder = std::make_unique<render::SnapshotRecorder>(scenario, cell, so);
      } catch (const render::RenderError& e) {
        std::cerr << "kinecal simulate: " << e.what() << "\n";
        return int{e.kind() == render::RenderErrorKind::kUnknownCamera ? kExitBadInput
                                                                         : kExitFailure};
      }
      recorder->Attach(&options);
    }
#else
    if (pictures) {
      std::cerr << "kinecal simulate: --snapshots / --frames: " << kNoRenderSupport << "\n";
      return int{kExitFailure};
    }
#endif
    const sim::SimulationResult result = sim::Simulate(scenario, options);
    if (result.status != sim::SimStatus::kOk) {
      std::cerr << "kinecal simulate: " << args->scenario << ": " << result.message << "\n";
      // A script the arms cannot follow is a problem of the scenario; divergence of the physics.
      return int{result.status == sim::SimStatus::kDiverged ? kExitDiverged : kExitBadInput};
    }
    sim::WriteSimulationOutputs(result, args->out);
#ifdef KINECAL_HAVE_RENDER
    if (recorder) {
      const render::SnapshotSummary pics = recorder->Finish();
      std::cout << "pictures: " << pics.snapshots << " snapshots, " << pics.frames
                << " frames x " << ToRenderOptions(args->render).width << "x"
                << ToRenderOptions(args->render).height << " (render thread "
                << pics.render_wall_s << " s)\n";
      for (const std::string& v : pics.videos) std::cout << "video: " << v << "\n";
      if (!pics.video_note.empty()) std::cout << "note: " << pics.video_note << "\n";
    }
#endif
    const nlohmann::json stats = sim::SimStatsJson(result, true);
    std::cout << "simulated " << scenario.name << " (seed " << scenario.seed << "): "
              << stats["simulated_time_s"].get<double>() << " s in "
              << stats["wall_time_s"].get<double>() << " s wall (planning "
              << stats["planning_wall_s"].get<double>() << " s, "
              << static_cast<long>(stats["steps_per_s"].get<double>())
              << " steps/s while stepping); closure "
              << stats["closure_moving_mm"].get<double>() * 1e3 << " um moving, "
              << stats["closure_rest_mm"].get<double>() * 1e3 << " um at rest -> " << args->out
              << "\n";
    return int{kExitOk};
  };
}

}  // namespace kinecal::cli
