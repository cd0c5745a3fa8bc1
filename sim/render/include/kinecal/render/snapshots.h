// Pictures taken while a simulation runs (`kinecal simulate --snapshots`, `--frames FPS`): the
// stepping loop hands the true joint values to sim::SimulateOptions' observers, which queue them
// for one render thread, so drawing and PNG encoding overlap with the physics. Files in `dir`:
//
//   snapshots/<session>_pose<KK>_<camera>.png     one per stationary pose and camera
//   frames/<session>/<camera>/frame_<NNNNN>.png   the frame sequence of the motion
//   frames/<session>_<camera>.mp4                 when ffmpeg is on PATH
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "kinecal/render/camera.h"
#include "kinecal/render/cell_renderer.h"
#include "kinecal/sim/simulate.h"

namespace kinecal::render {

/// The highest frame rate of a frame sequence (frames per simulated second): a film's rate and
/// then some; it bounds the frames of a session to 60 per simulated second.
inline constexpr double kMaxFrameRateHz = 60.0;

struct SnapshotOptions {
  std::string dir;                  ///< output directory (subdirectories are created)
  std::vector<CameraSpec> cameras;  ///< every picture is taken from each of these
  RenderOptions render;             ///< size, anti-aliasing, axes
  bool overlay = true;              ///< session, pose index and time in the corner
  bool stationary = true;           ///< a PNG at every stationary pose
  double frame_rate_hz = 0.0;       ///< > 0: frame sequences at this rate of simulated time
                                    ///< (at most kMaxFrameRateHz)
};

/// What a recorder wrote.
struct SnapshotSummary {
  int snapshots = 0;                  ///< stationary-pose PNGs
  int frames = 0;                     ///< frame PNGs
  double render_wall_s = 0.0;         ///< render thread: drawing and writing
  std::vector<std::string> videos;    ///< MP4 files made by ffmpeg
  std::string video_note;             ///< why there are none, when frames were asked for
};

/// "<session>_pose<KK>_<camera>.png" (KK zero-padded to two digits).
std::string SnapshotFileName(const std::string& session, int pose, const std::string& camera);

/// The full path of ffmpeg if an executable of that name is on PATH, else "".
std::string FindFfmpeg();

/// Renders the pictures of one simulation on its own thread.
class SnapshotRecorder {
 public:
  /// Checks that an OSMesa context of the asked size can be made (RenderError kNoOsMesa /
  /// kContext otherwise, before any simulation runs) and that every camera tracking a body names
  /// one of the scene (CheckTrackedBodies: InputError), then starts the render thread, which
  /// builds the renderer and llvmpipe's shaders while the caller's simulation plans and starts:
  /// that set-up is not on the simulation's path. An error of that set-up (e.g. a scene MuJoCo's
  /// renderer rejects) or of a picture is rethrown by Finish. `scenario` is copied. Throws std::invalid_argument for an image size outside
  /// 1..CellRenderer::kMaxImageSide or a frame rate outside 0..kMaxFrameRateHz.
  SnapshotRecorder(const sim::Scenario& scenario, const SnapshotOptions& options);
  ~SnapshotRecorder();
  SnapshotRecorder(const SnapshotRecorder&) = delete;
  SnapshotRecorder& operator=(const SnapshotRecorder&) = delete;

  /// Sets options->on_stationary / on_frame / frame_rate_hz to feed this recorder.
  void Attach(sim::SimulateOptions* options);

  /// Waits until every queued picture is written, encodes the MP4s when ffmpeg is installed, and
  /// returns what was written. Rethrows the first error of the render thread (RenderError,
  /// InputError for a file that cannot be written).
  SnapshotSummary Finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kinecal::render
