#include "render_args.h"

#include <cstdio>
#include <iostream>

#include "commands.h"
#include "kinecal/input_error.h"

#ifdef KINECAL_HAVE_RENDER
#include "kinecal/render/render_error.h"
#include "kinecal/render/snapshots.h"
#endif

namespace kinecal::cli {

const char* const kNoRenderSupport =
    "this kinecal was built without offscreen rendering (OSMesa or libpng missing at build time: "
    "apt-get install libosmesa6-dev libpng-dev, then reconfigure and rebuild)";

void AddRenderArgs(CLI::App* sub, RenderArgs* args) {
  sub->add_option("--camera", args->cameras,
                  "camera name from the scenario's cameras: section, or 'default' (repeatable)");
  sub->add_option("--size", args->size, "image size WxH in pixels")->capture_default_str();
  sub->add_option("--msaa", args->msaa, "multisampling (anti-aliasing) samples, 0 = off")
      ->capture_default_str();
  sub->add_flag("--no-overlay", args->no_overlay, "no session / pose / time text in the picture");
  sub->add_flag("--no-axes", args->no_axes, "do not draw the base and flange frames");
}

void AddPictureArgs(CLI::App* sub, PictureArgs* args) {
  sub->add_flag("--snapshots", args->snapshots,
                "a PNG at every stationary pose (DIR/snapshots/<session>_pose<KK>_<camera>.png)");
  sub->add_option("--frames", args->frames_fps,
                  "a PNG frame sequence of the motion at FPS frames per simulated second "
                  "(DIR/frames/; an MP4 too when ffmpeg is installed)")
      ->check(CLI::PositiveNumber);
  // Snapshots favour speed: no anti-aliasing unless asked for (--msaa 4, as `kinecal render`).
  args->render.msaa = 0;
  AddRenderArgs(sub, &args->render);
}

struct PictureSession::Impl {
#ifdef KINECAL_HAVE_RENDER
  std::unique_ptr<render::SnapshotRecorder> recorder;
  render::RenderOptions options;
#endif
};

PictureSession::PictureSession() : impl_(std::make_unique<Impl>()) {}
PictureSession::~PictureSession() = default;

int PictureSession::Start(const std::string& command, const sim::Scenario& scenario,
                          const PictureArgs& args, const std::string& out_dir,
                          sim::SimulateOptions* options) {
  if (!args.snapshots && args.frames_fps <= 0.0) return kExitOk;
#ifdef KINECAL_HAVE_RENDER
  if (args.frames_fps > render::kMaxFrameRateHz) {
    char got[32];
    std::snprintf(got, sizeof got, "%g", args.frames_fps);
    throw InputError("command line", 0, "--frames",
                     "at most " + std::to_string(static_cast<int>(render::kMaxFrameRateHz)) +
                         " frames per simulated second, got " + got);
  }
  render::SnapshotOptions so;
  so.dir = out_dir;
  so.render = ToRenderOptions(args.render);
  so.overlay = !args.render.no_overlay;
  so.stationary = args.snapshots;
  so.frame_rate_hz = args.frames_fps;
  try {
    so.cameras = SelectCameras(scenario, args.render, "default");
    impl_->recorder = std::make_unique<render::SnapshotRecorder>(scenario, so);
  } catch (const render::RenderError& e) {
    std::cerr << command << ": " << e.what() << "\n";
    return e.kind() == render::RenderErrorKind::kUnknownCamera ? kExitBadInput : kExitFailure;
  }
  impl_->options = so.render;
  impl_->recorder->Attach(options);
  return kExitOk;
#else
  (void)scenario;
  (void)out_dir;
  (void)options;
  std::cerr << command << ": --snapshots / --frames: " << kNoRenderSupport << "\n";
  return kExitFailure;
#endif
}

void PictureSession::Finish(std::ostream& out) {
#ifdef KINECAL_HAVE_RENDER
  if (!impl_->recorder) return;
  const render::SnapshotSummary pics = impl_->recorder->Finish();
  impl_->recorder.reset();
  out << "pictures: " << pics.snapshots << " snapshots, " << pics.frames << " frames ("
      << impl_->options.width << "x" << impl_->options.height << "; render thread "
      << pics.render_wall_s << " s)\n";
  for (const std::string& v : pics.videos) out << "video: " << v << "\n";
  if (!pics.video_note.empty()) out << "note: " << pics.video_note << "\n";
#else
  (void)out;
#endif
}

#ifdef KINECAL_HAVE_RENDER
render::RenderOptions ToRenderOptions(const RenderArgs& args) {
  render::RenderOptions o;
  int w = 0, h = 0;
  char tail = 0;
  if (std::sscanf(args.size.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 1 || h < 1 ||
      w > render::CellRenderer::kMaxImageSide || h > render::CellRenderer::kMaxImageSide) {
    throw InputError("command line", 0, "--size",
                     "expected WxH with 1 <= W, H <= " +
                         std::to_string(render::CellRenderer::kMaxImageSide) + ", got '" +
                         args.size + "'");
  }
  if (args.msaa < 0 || args.msaa > 16) {
    throw InputError("command line", 0, "--msaa", "expected 0..16, got " + std::to_string(args.msaa));
  }
  o.width = w;
  o.height = h;
  o.samples = args.msaa;
  o.draw_frames = !args.no_axes;
  return o;
}

std::vector<render::CameraSpec> SelectCameras(const sim::Scenario& scenario, const RenderArgs& args,
                                              const std::string& fallback) {
  const std::vector<render::CameraSpec> all = render::ScenarioCameras(scenario);
  if (args.cameras.empty()) {
    if (fallback.empty()) return all;
    return {render::FindCamera(all, fallback)};
  }
  std::vector<render::CameraSpec> out;
  for (const std::string& name : args.cameras) out.push_back(render::FindCamera(all, name));
  return out;
}
#endif

}  // namespace kinecal::cli
