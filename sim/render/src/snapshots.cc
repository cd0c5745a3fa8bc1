#include "kinecal/render/snapshots.h"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"
#include "kinecal/process.h"
#include "kinecal/render/png_io.h"
#include "osmesa_context.h"

namespace kinecal::render {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFramePattern = "frame_%05d.png";

struct Job {
  bool stationary = true;
  std::string session;
  int pose = 0;
  int frame = 0;  // index within the session's frame sequence
  double t = 0.0;
  Eigen::VectorXd q1, q2;
};

std::string FrameFileName(int frame) {
  char name[32];
  std::snprintf(name, sizeof name, kFramePattern, frame);
  return name;
}

void CreateDirectories(const fs::path& dir) { CreateOutputDirectory(dir.string()); }

}  // namespace

std::string SnapshotFileName(const std::string& session, int pose, const std::string& camera) {
  char index[16];
  std::snprintf(index, sizeof index, "%02d", pose);
  return session + "_pose" + index + "_" + camera + ".png";
}

std::string FindFfmpeg() {
  std::string path;
  return FindExecutable("ffmpeg", &path) ? path : "";
}

struct SnapshotRecorder::Impl {
  SnapshotOptions options;
  std::mutex mutex;
  std::condition_variable wake;
  std::deque<Job> queue;
  bool closing = false;
  bool finished = false;
  std::exception_ptr error;
  std::map<std::string, int> next_frame;  // per session; touched by the stepping thread only
  std::map<std::string, int> frames_per_session;  // written, per session
  SnapshotSummary summary;
  std::thread worker;

  void Run(const sim::Scenario& scenario, const sim::CellModels& cell) {
    std::unique_ptr<CellRenderer> renderer;
    try {
      renderer = std::make_unique<CellRenderer>(scenario, cell, options.render);
      // llvmpipe compiles its shaders on the first draw (~0.2-0.5 s): do that now, while the
      // stepping thread plans and runs the first moves, not when the first snapshot is due.
      for (const CameraSpec& camera : options.cameras) {
        (void)renderer->Render(camera, options.overlay ? Overlay{"warm-up", 0, 0.0, camera.name}
                                                       : Overlay{});
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
    }
    for (;;) {
      Job job;
      {
        std::unique_lock<std::mutex> lock(mutex);
        wake.wait(lock, [&] { return closing || !queue.empty(); });
        if (queue.empty()) return;
        job = std::move(queue.front());
        queue.pop_front();
        if (error) continue;  // after a failure, drain without drawing
      }
      try {
        const auto start = std::chrono::steady_clock::now();
        Draw(*renderer, job);
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::lock_guard<std::mutex> lock(mutex);
        summary.render_wall_s += wall;
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
      }
    }
  }

  void Draw(CellRenderer& renderer, const Job& job) {
    renderer.SetJointPositions(job.q1, job.q2);
    for (const CameraSpec& camera : options.cameras) {
      Overlay overlay;
      if (options.overlay) overlay = {job.session, job.pose, job.t, camera.name};
      const Image image = renderer.Render(camera, overlay);
      if (job.stationary) {
        WritePng((fs::path(options.dir) / "snapshots" /
                  SnapshotFileName(job.session, job.pose, camera.name)).string(),
                 image);
      } else {
        WritePng((fs::path(options.dir) / "frames" / job.session / camera.name /
                  FrameFileName(job.frame)).string(),
                 image);
      }
    }
    std::lock_guard<std::mutex> lock(mutex);
    if (job.stationary) {
      ++summary.snapshots;
    } else {
      ++summary.frames;
      frames_per_session[job.session] = std::max(frames_per_session[job.session], job.frame + 1);
    }
  }

  void Push(Job job) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      queue.push_back(std::move(job));
    }
    wake.notify_one();
  }

  void Close() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      closing = true;
    }
    wake.notify_one();
    if (worker.joinable()) worker.join();
  }

  void EncodeVideos() {
    if (options.frame_rate_hz <= 0.0 || frames_per_session.empty()) return;
    const std::string ffmpeg = FindFfmpeg();
    if (ffmpeg.empty()) {
      summary.video_note = "ffmpeg is not on PATH: wrote the frame PNGs only (no MP4)";
      return;
    }
    char rate[32];
    std::snprintf(rate, sizeof rate, "%g", options.frame_rate_hz);
    for (const auto& [session, frames] : frames_per_session) {
      for (const CameraSpec& camera : options.cameras) {
        const fs::path frames_dir = fs::path(options.dir) / "frames" / session / camera.name;
        const std::string video =
            (fs::path(options.dir) / "frames" / (session + "_" + camera.name + ".mp4")).string();
        // Even dimensions for yuv420p; the most widely playable pixel format.
        const int status = RunProgram({ffmpeg, "-y", "-loglevel", "error", "-framerate", rate,
                                       "-i", (frames_dir / kFramePattern).string(), "-vf",
                                       "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p",
                                       video});
        if (status == 0) {
          summary.videos.push_back(video);
        } else {
          summary.video_note += "ffmpeg failed for " + video + " (exit " +
                                std::to_string(status) + "); ";
        }
      }
    }
  }
};

SnapshotRecorder::SnapshotRecorder(const sim::Scenario& scenario, const SnapshotOptions& options)
    : impl_(std::make_unique<Impl>()) {
  CheckImageSize(options.render);
  if (!(options.frame_rate_hz >= 0.0 && options.frame_rate_hz <= kMaxFrameRateHz)) {
    throw std::invalid_argument("frame rate " + std::to_string(options.frame_rate_hz) +
                                " is outside 0.." + std::to_string(kMaxFrameRateHz) +
                                " frames per simulated second");
  }
  // The errors a user can meet (no OSMesa, no context of this size) surface here, at once.
  { const OsMesaContext probe(options.render.width, options.render.height); }
  sim::CellModels cell = sim::DescribeCell(scenario);
  CheckTrackedBodies(scenario, cell, options.cameras);
  impl_->options = options;
  if (options.stationary) CreateDirectories(fs::path(options.dir) / "snapshots");
  Impl* impl = impl_.get();
  impl_->worker = std::thread(
      [impl, scenario, cell = std::move(cell)] { impl->Run(scenario, cell); });
}

SnapshotRecorder::~SnapshotRecorder() {
  if (!impl_->finished) impl_->Close();
}

void SnapshotRecorder::Attach(sim::SimulateOptions* sim_options) {
  Impl* impl = impl_.get();
  if (impl->options.stationary) {
    sim_options->on_stationary = [impl](const sim::SessionState& s) {
      impl->Push(Job{true, *s.session, s.pose, 0, s.t, *s.q1, *s.q2});
    };
  }
  if (impl->options.frame_rate_hz > 0.0) {
    for (const CameraSpec& camera : impl->options.cameras) {
      for (const char* session : {"calibration", "evaluation"}) {
        CreateDirectories(fs::path(impl->options.dir) / "frames" / session / camera.name);
      }
    }
    sim_options->frame_rate_hz = impl->options.frame_rate_hz;
    sim_options->on_frame = [impl](const sim::SessionState& s) {
      const int frame = impl->next_frame[*s.session]++;
      impl->Push(Job{false, *s.session, s.pose, frame, s.t, *s.q1, *s.q2});
    };
  }
}

SnapshotSummary SnapshotRecorder::Finish() {
  impl_->Close();
  impl_->finished = true;
  if (impl_->error) std::rethrow_exception(impl_->error);
  impl_->EncodeVideos();
  return impl_->summary;
}

}  // namespace kinecal::render
