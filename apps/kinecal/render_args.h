// Command-line options shared by the commands that take pictures (`kinecal render`, `kinecal
// simulate` and `kinecal run` with --snapshots / --frames): cameras, image size, anti-aliasing,
// overlay and axes; and the picture session that feeds a simulation's observers.
#pragma once

#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "kinecal/sim/scenario.h"
#include "kinecal/sim/simulate.h"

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

/// Adds --camera, --size, --msaa, --no-overlay, --no-axes to `sub` (defaults from `args`).
void AddRenderArgs(CLI::App* sub, RenderArgs* args);

/// --snapshots, --frames FPS and the render options of a simulating command.
struct PictureArgs {
  bool snapshots = false;
  double frames_fps = 0.0;
  RenderArgs render;
};

/// Adds --snapshots, --frames and the render options (no anti-aliasing by default: speed).
void AddPictureArgs(CLI::App* sub, PictureArgs* args);

/// The message for a build without OSMesa/libpng.
extern const char* const kNoRenderSupport;

/// The pictures of one simulation. Does nothing (and never touches OpenGL) unless --snapshots
/// or --frames was given.
class PictureSession {
 public:
  PictureSession();
  ~PictureSession();
  PictureSession(const PictureSession&) = delete;
  PictureSession& operator=(const PictureSession&) = delete;

  /// Builds the renderer for `scenario` and attaches it to `options`. Returns 0, or the exit
  /// code after printing "<command>: why" when pictures were asked but cannot be taken (unknown
  /// camera: 2; no rendering support or no GL context: 1). Throws InputError for a bad --size.
  int Start(const std::string& command, const sim::Scenario& scenario, const PictureArgs& args,
            const std::string& out_dir, sim::SimulateOptions* options);
  /// Waits for the pictures and prints what was written (nothing if none were asked for).
  void Finish(std::ostream& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

#ifdef KINECAL_HAVE_RENDER
/// Image size and options. Throws InputError ("--size") for a malformed or out-of-range size.
render::RenderOptions ToRenderOptions(const RenderArgs& args);

/// The cameras named by --camera, or `fallback` (all of the scenario's when empty). Throws
/// render::RenderError(kUnknownCamera) for a name the scenario does not define.
std::vector<render::CameraSpec> SelectCameras(const sim::Scenario& scenario, const RenderArgs& args,
                                              const std::string& fallback);
#endif

}  // namespace kinecal::cli
