#include "render_args.h"

#include <cstdio>

#include "kinecal/input_error.h"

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
