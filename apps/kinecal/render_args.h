// Command-line options shared by the commands that take pictures (`kinecal render`, `kinecal
// simulate --snapshots`): cameras, image size, anti-aliasing, overlay and axes.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "kinecal/sim/scenario.h"

#ifdef KINECAL_HAVE_RENDER
#include "kinecal/render/camera.h"
#include "kinecal/render/cell_renderer.h"
#endif

namespace kinecal::cli {

struct RenderArgs {
  std::vector<std::string> cameras;  ///< --camera NAME (repeatable)
  std::string size = "640x480";      ///< --size WxH
  int msaa = 4;                      ///< --msaa N
  bool no_overlay = false;
  bool no_axes = false;
};

/// Adds --camera, --size, --msaa, --no-overlay, --no-axes to `sub`.
void AddRenderArgs(CLI::App* sub, RenderArgs* args);

/// The message for a build without OSMesa/libpng.
extern const char* const kNoRenderSupport;

#ifdef KINECAL_HAVE_RENDER
/// Image size and options. Throws InputError ("--size") for a malformed or out-of-range size.
render::RenderOptions ToRenderOptions(const RenderArgs& args);

/// The cameras named by --camera, or `fallback` (all of the scenario's when empty). Throws
/// render::RenderError(kUnknownCamera) for a name the scenario does not define.
std::vector<render::CameraSpec> SelectCameras(const sim::Scenario& scenario, const RenderArgs& args,
                                              const std::string& fallback);
#endif

}  // namespace kinecal::cli
