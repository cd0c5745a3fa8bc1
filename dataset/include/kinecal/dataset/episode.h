// One episode of a training dataset: a simulated session pair (calibration, evaluation) of a
// scenario whose parameters were drawn from the `dataset:` ranges, the ground-truth label of
// every logged sample, the pipeline's own labels, and (optionally) pictures of the stationary
// poses.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "kinecal/base/overrides.h"
#include "kinecal/dataset/ranges.h"
#include "kinecal/pipeline.h"
#include "kinecal/sim/simulate.h"

namespace kinecal::dataset {

/// Ground truth of every packet of one robot's log (in log order).
struct SampleTruth {
  /// 1 when the packet was sampled (Packet::sample_time_s) inside a true stationary interval of
  /// the session (released and at rest, sim::StationaryInterval), else 0.
  std::vector<std::uint8_t> stationary;
  /// The target (pose) index of that interval; -1 while moving.
  std::vector<int> pose;
};

/// Labels every packet of `packets` against the session's true stationary intervals.
SampleTruth LabelPackets(const std::vector<sim::Packet>& packets,
                         const std::vector<sim::StationaryInterval>& intervals);

/// Pictures of a session's stationary poses, one per pose and camera.
struct SessionImages {
  std::vector<int> pose;       ///< target index of each picture
  std::vector<double> time_s;  ///< simulated time (end of the dwell)
  /// Per camera (ImageSpec::cameras order): pose.size() * height * width * 3 bytes, RGB, rows
  /// top-down.
  std::vector<std::vector<std::uint8_t>> rgb;
  /// Per camera, the pinhole model of its pictures (OpenCV convention, kinecal/render/camera.h):
  /// the intrinsics and the camera pose T_W_C of every picture (a camera tracking a body moves
  /// with it).
  std::vector<Eigen::Matrix3d> K;
  std::vector<std::vector<Pose>> T_W_C;

  // Labels (ImageSpec: dataset.images.labels), per camera unless said otherwise; pixels
  // row-major, rows top-down, pose.size() pictures after each other.
  std::vector<std::vector<float>> depth_m;                ///< depth: camera z [m], 0 = none
  std::vector<std::vector<std::uint16_t>> segmentation;   ///< segmentation: segment ids
  std::vector<std::string> segment_names;                 ///< segmentation: id -> name
  std::vector<std::string> keypoint_names;                ///< keypoints: N names
  std::vector<double> keypoints_W_m;                      ///< keypoints: (K, N, 3), all cameras
  std::vector<std::vector<double>> keypoints_uvz;         ///< keypoints: (K, N, 3) u, v [px], z [m]
  std::vector<std::vector<std::uint8_t>> keypoint_visibility;  ///< keypoints: (K, N) 0, 1, 2
  std::vector<std::vector<Pose>> T_C_M1, T_C_M2;          ///< keypoints: the bases in the camera
  /// keypoints, per robot: the true joint values drawn, (K, dof) row after row, and the last
  /// logged packet at the picture's time (its row in the robot's arrays, -1 if none yet) with
  /// its measured joint values.
  std::array<std::vector<double>, 2> q_true_rad, q_rad;
  std::array<std::vector<int>, 2> sample_index;
};

/// Robot 2's clock against robot 1's in one session (docs/dataset.md, `clock/`): the truth and
/// what the pipeline's timing stage (pipeline.timing) applied and estimated.
struct ClockLabels {
  /// The logs' timestamps (the PC's arrival stamps, what the pipeline reads), at the reference
  /// time of the pipeline's estimate when it has one, else the middle of robot 1's log
  /// (sim::TrueClockMapping).
  ClockMapping truth;
  /// The controllers' own clocks (`controller_time_s`), at the middle of robot 1's.
  ClockMapping controller_truth;
  SessionTiming timing;  ///< the pipeline's timing stage (mode none: nothing applied)
};

/// The clock labels of a simulated session whose pipeline timing stage gave `timing`.
ClockLabels LabelClocks(const sim::SessionResult& session, const SessionTiming& timing);

struct EpisodeSession {
  std::array<SampleTruth, 2> truth;  ///< per robot
  ClockLabels clock;
  SampleLabels pipeline;             ///< the pipeline's labels on its merged timeline
  std::string pipeline_timeline = "robot1";  ///< whose log that timeline is (merge.timeline)
  SessionImages images;
};

struct Episode {
  std::uint64_t index = 0;
  std::uint64_t seed = 0;                    ///< EpisodeSeed(scenario seed, index)
  std::vector<base::Override> parameters;    ///< drawn, in range order
  sim::SimulationResult sim;                 ///< logs and truth (sim.status: ok or not)
  std::array<EpisodeSession, 2> sessions;    ///< calibration, evaluation (when sim is ok)
  bool with_images = false;
  ImageSpec image_spec;
};

/// Fills images->sample_index and images->q_rad from `session`'s logs: for each picture time,
/// the last packet of each robot that had arrived by then (arrival time <= the picture's time),
/// NaN joint values and index -1 before the first.
void LogAtPictures(const sim::SessionResult& session, SessionImages* images);

/// True when this build can take pictures (kinecal::render with OSMesa).
bool ImagesSupported();

/// Checks that every camera of `images` is one of the scenario's (see kinecal::render's
/// ScenarioCameras). Throws InputError(scenario file, 0, "dataset.images.cameras", ...) listing
/// the available names. Without rendering support it checks nothing.
void CheckImageSpec(const sim::Scenario& scenario, const ImageSpec& images);

/// The renderer of a dataset run, shared by its worker threads: made once (its shaders compiled
/// once) and lent to one episode at a time, which loads its own cell into it (CellRenderer::Load
/// keeps the GL context and MuJoCo's render context). Episodes build their scenes while they
/// simulate and wait only for the drawing of another episode's pictures, which could not run at
/// the same time anyway (one renderer draws at a time in a process). Thread-safe. Which episode
/// drew before does not change an episode's pictures.
class RendererPool {
 public:
  RendererPool();
  ~RendererPool();
  RendererPool(const RendererPool&) = delete;
  RendererPool& operator=(const RendererPool&) = delete;
  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// Draws episode `index`'s parameters, simulates it, labels it and (with_images) renders the
/// stationary poses. A simulation that fails (planning, divergence) is returned with its status
/// and message and no sessions. Throws InputError for bad input (scenario, pipeline section,
/// unknown camera), RenderError when pictures cannot be taken, std::runtime_error when images
/// are asked for but not supported.
/// `renderers` (may be null: a new renderer per episode) supplies and takes back the renderer.
Episode RunEpisode(const sim::Scenario& scenario, const DatasetSpec& spec, std::uint64_t index,
                   bool with_images, RendererPool* renderers = nullptr);

}  // namespace kinecal::dataset
