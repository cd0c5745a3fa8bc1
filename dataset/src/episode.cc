#include "kinecal/dataset/episode.h"

#include <stdexcept>

#include "kinecal/input_error.h"
#include "kinecal/sim/experiment.h"

#ifdef KINECAL_DATASET_HAVE_RENDER
#include <future>
#include <memory>
#include <mutex>

#include "kinecal/render/camera.h"
#include "kinecal/render/cell_renderer.h"
#include "kinecal/render/render_error.h"
#endif

namespace kinecal::dataset {
namespace {

struct Snapshot {
  int session = 0;
  int pose = 0;
  double t = 0.0;
  Eigen::VectorXd q1, q2;
};

#ifdef KINECAL_DATASET_HAVE_RENDER
struct Pictures {
  std::vector<render::CameraSpec> cameras;
  std::unique_ptr<render::CellRenderer> renderer;
};

}  // namespace
#endif

struct RendererPool::Impl {
#ifdef KINECAL_DATASET_HAVE_RENDER
  std::mutex mutex;
  std::vector<std::unique_ptr<render::CellRenderer>> idle;

  std::unique_ptr<render::CellRenderer> Take() {
    std::lock_guard<std::mutex> lock(mutex);
    if (idle.empty()) return nullptr;
    std::unique_ptr<render::CellRenderer> r = std::move(idle.back());
    idle.pop_back();
    return r;
  }
  void Give(std::unique_ptr<render::CellRenderer> r) {
    if (!r) return;
    std::lock_guard<std::mutex> lock(mutex);
    idle.push_back(std::move(r));
  }
#endif
};

RendererPool::RendererPool() : impl_(std::make_unique<Impl>()) {}
RendererPool::~RendererPool() = default;

#ifdef KINECAL_DATASET_HAVE_RENDER
namespace {

// The cameras, the renderer's own cell (the scene text Simulate builds from the same scenario)
// and the renderer: a pooled one loaded with this cell, or a new one with one warm-up picture
// per camera (llvmpipe compiles its shaders on a context's first draw). Runs on its own thread
// while the episode simulates.
Pictures SetUpPictures(const sim::Scenario& scenario, const ImageSpec& spec,
                       RendererPool* renderers) {
  Pictures p;
  const std::vector<render::CameraSpec> all = render::ScenarioCameras(scenario);
  for (const std::string& name : spec.cameras) p.cameras.push_back(render::FindCamera(all, name));
  const sim::CellModels cell = sim::DescribeCell(scenario);  // no simulator: only its text
  render::RenderOptions options;
  options.width = spec.width;
  options.height = spec.height;
  options.samples = 0;
  options.draw_frames = false;  // what a camera in the cell would see
  if (renderers != nullptr) p.renderer = renderers->impl().Take();
  // All renderers of a run have the same options (the spec's), so a pooled one fits.
  if (p.renderer) {
    (void)p.renderer->Load(scenario, cell);  // its context has drawn: shaders are compiled
  } else {
    p.renderer = std::make_unique<render::CellRenderer>(scenario, cell, options);
    for (const render::CameraSpec& camera : p.cameras) (void)p.renderer->Render(camera);
  }
  return p;
}

void Render(Pictures& p, const std::vector<Snapshot>& snapshots,
            std::array<EpisodeSession, 2>* sessions) {
  for (EpisodeSession& s : *sessions) s.images.rgb.assign(p.cameras.size(), {});
  for (const Snapshot& snap : snapshots) {
    SessionImages& images = (*sessions)[snap.session].images;
    images.pose.push_back(snap.pose);
    images.time_s.push_back(snap.t);
    p.renderer->SetJointPositions(snap.q1, snap.q2);
    for (std::size_t c = 0; c < p.cameras.size(); ++c) {
      const render::Image image = p.renderer->Render(p.cameras[c]);
      images.rgb[c].insert(images.rgb[c].end(), image.rgb.begin(), image.rgb.end());
    }
  }
}
#endif

}  // namespace

bool ImagesSupported() {
#ifdef KINECAL_DATASET_HAVE_RENDER
  return true;
#else
  return false;
#endif
}

void CheckImageSpec(const sim::Scenario& scenario, const ImageSpec& images) {
#ifdef KINECAL_DATASET_HAVE_RENDER
  const std::vector<render::CameraSpec> all = render::ScenarioCameras(scenario);
  for (const std::string& name : images.cameras) {
    try {
      (void)render::FindCamera(all, name);
    } catch (const render::RenderError& e) {
      throw InputError(scenario.source, 0, "dataset.images.cameras",
                       e.what());
    }
  }
#else
  (void)scenario;
  (void)images;
#endif
}

SampleTruth LabelPackets(const std::vector<sim::Packet>& packets,
                         const std::vector<sim::StationaryInterval>& intervals) {
  SampleTruth truth;
  truth.stationary.assign(packets.size(), 0);
  truth.pose.assign(packets.size(), -1);
  for (std::size_t i = 0; i < packets.size(); ++i) {
    const double t = packets[i].sample_time_s;
    for (const sim::StationaryInterval& interval : intervals) {
      if (t >= interval.start_s && t <= interval.end_s) {
        truth.stationary[i] = 1;
        truth.pose[i] = interval.target;
        break;
      }
    }
  }
  return truth;
}

Episode RunEpisode(const sim::Scenario& scenario, const DatasetSpec& spec, std::uint64_t index,
                   bool with_images, RendererPool* renderers) {
  if (with_images && !ImagesSupported()) {
    throw std::runtime_error("--images: this kinecal was built without rendering (OSMesa)");
  }
  Episode ep;
  ep.index = index;
  ep.seed = EpisodeSeed(scenario.seed, index);
  ep.parameters = DrawParameters(spec, ep.seed);
  ep.with_images = with_images;
  ep.image_spec = spec.images;
  const sim::Scenario episode = EpisodeScenario(scenario, ep.parameters, ep.seed);
  const PipelineConfig config = sim::ScenarioPipelineConfig(episode);

#ifdef KINECAL_DATASET_HAVE_RENDER
  // The renderer is set up while the episode simulates (a renderer is used by one thread at a
  // time: first the set-up thread, then this one).
  std::future<Pictures> pictures;
  if (with_images) {
    pictures = std::async(std::launch::async, SetUpPictures, std::cref(episode),
                          std::cref(spec.images), renderers);
  }
#endif
  std::vector<Snapshot> snapshots;
  sim::SimulateOptions options;
  options.record_trajectory = false;  // the true joints come with every packet
  if (with_images) {
    options.on_stationary = [&snapshots](const sim::SessionState& s) {
      snapshots.push_back({*s.session == "calibration" ? 0 : 1, s.pose, s.t, *s.q1, *s.q2});
    };
  }
  ep.sim = sim::Simulate(episode, options);
  if (ep.sim.status != sim::SimStatus::kOk) return ep;  // (a pending set-up is waited for)

  // The pipeline's labels, as `kinecal calibrate` would compute them from the logs (nominal
  // models: the labels do not depend on them).
  const RobotModel r1 = LoadRobot(episode.robots[0].urdf_path, config.robot1_calibration);
  const RobotModel r2 = LoadRobot(episode.robots[1].urdf_path, config.robot2_calibration);
  const sim::SessionResult* results[2] = {&ep.sim.calibration, &ep.sim.evaluation};
  for (int s = 0; s < 2; ++s) {
    EpisodeSession& out = ep.sessions[s];
    for (int r = 0; r < 2; ++r) {
      out.truth[r] = LabelPackets(results[s]->packets[r], results[s]->stationary);
    }
    out.pipeline = ExtractPoses(sim::SessionLog(*results[s], 0), sim::SessionLog(*results[s], 1),
                                r1, r2, config)
                       .labels;
    out.pipeline_timeline = config.merge.timeline == MergeTimeline::kRobot1 ? "robot1" : "robot2";
  }
#ifdef KINECAL_DATASET_HAVE_RENDER
  if (with_images) {
    Pictures p = pictures.get();  // rethrows a set-up error
    Render(p, snapshots, &ep.sessions);
    if (renderers != nullptr) renderers->impl().Give(std::move(p.renderer));
  }
#endif
  return ep;
}

}  // namespace kinecal::dataset
