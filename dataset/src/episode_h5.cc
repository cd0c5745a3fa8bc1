#include "episode_h5.h"

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>

#include "h5.h"

namespace kinecal::dataset {
namespace {

using base::h5::Check;
using base::h5::Handle;

constexpr int kDeflateLevel = 4;
constexpr hsize_t kChunkElements = 65536;

const char* const kSessionNames[2] = {"calibration", "evaluation"};

// The entries of a fixed-size matrix, row after row (how the file stores matrices).
template <typename Derived>
std::vector<double> RowMajor(const Eigen::MatrixBase<Derived>& m) {
  std::vector<double> v;
  v.reserve(static_cast<std::size_t>(m.size()));
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) v.push_back(m(r, c));
  }
  return v;
}

std::vector<double> Matrix(const Pose& pose) { return RowMajor(pose.matrix()); }

void Doubles(hid_t g, const std::string& name, const std::vector<double>& v,
             std::vector<hsize_t> dims = {}) {
  if (dims.empty()) dims = {v.size()};
  WriteArray(g, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dims, v.data());
}

void Ints(hid_t g, const std::string& name, const std::vector<int>& v) {
  WriteArray(g, name, H5T_STD_I32LE, H5T_NATIVE_INT, {v.size()}, v.data());
}

void Bytes(hid_t g, const std::string& name, const std::vector<std::uint8_t>& v) {
  WriteArray(g, name, H5T_STD_U8LE, H5T_NATIVE_UINT8, {v.size()}, v.data());
}

// Rows of joint vectors as an (N, dof) array.
void JointRows(hid_t g, const std::string& name, const std::vector<const Eigen::VectorXd*>& rows,
               int dof) {
  std::vector<double> v;
  v.reserve(rows.size() * dof);
  for (const Eigen::VectorXd* q : rows) v.insert(v.end(), q->data(), q->data() + q->size());
  Doubles(g, name, v, {rows.size(), static_cast<hsize_t>(dof)});
}

void WriteRobot(hid_t session, const std::string& name, const std::vector<sim::Packet>& packets,
                const SampleTruth& truth, int dof) {
  Handle g(base::h5::CreateGroup(session, name), H5Gclose, "creating " + name);
  std::vector<double> arrival, controller, sample;
  std::vector<const Eigen::VectorXd*> q, q_true;
  for (const sim::Packet& p : packets) {
    arrival.push_back(p.arrival_s);
    controller.push_back(p.controller_time_s);
    sample.push_back(p.sample_time_s);
    q.push_back(&p.q);
    q_true.push_back(&p.q_true);
  }
  Doubles(g.get(), "arrival_time_s", arrival);
  Doubles(g.get(), "controller_time_s", controller);
  Doubles(g.get(), "sample_time_s", sample);
  JointRows(g.get(), "q_rad", q, dof);
  JointRows(g.get(), "q_true_rad", q_true, dof);
  Bytes(g.get(), "label_stationary", truth.stationary);
  Ints(g.get(), "label_pose", truth.pose);
}

// A (n,) array of UTF-8 strings (variable length, unfiltered: HDF5 filters do not apply to them).
void Strings(hid_t g, const std::string& name, const std::vector<std::string>& v) {
  std::vector<const char*> ptrs;
  for (const std::string& x : v) ptrs.push_back(x.c_str());
  const hsize_t n = v.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "dataspace for " + name);
  Handle type(base::h5::StringType(), H5Tclose, "string type");
  Handle dcpl(base::h5::UntimedCreationList(H5P_DATASET_CREATE), H5Pclose,
              "dataset creation list");
  Handle set(H5Dcreate2(g, name.c_str(), type.get(), space.get(), H5P_DEFAULT, dcpl.get(),
                        H5P_DEFAULT),
             H5Dclose, "creating dataset " + name);
  if (n > 0) {
    Check(H5Dwrite(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()),
          "writing " + name);
  }
}

void Poses(hid_t g, const std::string& name, const std::vector<Pose>& poses) {
  std::vector<double> v;
  for (const Pose& T : poses) {
    const std::vector<double> m = Matrix(T);
    v.insert(v.end(), m.begin(), m.end());
  }
  Doubles(g, name, v, {poses.size(), 4, 4});
}

// The labels of dataset.images.labels (docs/dataset.md, "Labels").
void WriteLabels(hid_t g, const SessionImages& images, const ImageSpec& spec) {
  const hsize_t k = images.pose.size(), h = spec.height, w = spec.width;
  if (spec.segmentation) Strings(g, "segmentation_names", images.segment_names);
  if (spec.keypoints) {
    const hsize_t n = images.keypoint_names.size();
    Strings(g, "keypoint_names", images.keypoint_names);
    Doubles(g, "keypoints_W_m", images.keypoints_W_m, {k, n, 3});
    for (int r = 0; r < 2; ++r) {
      const std::string robot = "robot" + std::to_string(r + 1);
      const hsize_t dof = k > 0 ? images.q_true_rad[r].size() / k : 0;
      Doubles(g, robot + "_q_true_rad", images.q_true_rad[r], {k, dof});
      Doubles(g, robot + "_q_rad", images.q_rad[r], {k, dof});
      Ints(g, robot + "_sample_index", images.sample_index[r]);
    }
  }
  for (std::size_t c = 0; c < spec.cameras.size(); ++c) {
    const std::string& camera = spec.cameras[c];
    if (spec.depth) {
      WriteArray(g, camera + "_depth", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, {k, h, w},
                 images.depth_m.at(c).data());
    }
    if (spec.segmentation) {
      WriteArray(g, camera + "_segmentation", H5T_STD_U16LE, H5T_NATIVE_UINT16, {k, h, w},
                 images.segmentation.at(c).data());
    }
    if (spec.keypoints) {
      const hsize_t n = images.keypoint_names.size();
      Doubles(g, camera + "_keypoints", images.keypoints_uvz.at(c), {k, n, 3});
      WriteArray(g, camera + "_keypoint_visibility", H5T_STD_U8LE, H5T_NATIVE_UINT8, {k, n},
                 images.keypoint_visibility.at(c).data());
      Poses(g, camera + "_T_C_M1", images.T_C_M1.at(c));
      Poses(g, camera + "_T_C_M2", images.T_C_M2.at(c));
    }
  }
}

void WriteImages(hid_t session, const SessionImages& images, const ImageSpec& spec) {
  Handle g(base::h5::CreateGroup(session, "images"), H5Gclose, "creating images");
  Ints(g.get(), "pose", images.pose);
  Doubles(g.get(), "time_s", images.time_s);
  for (std::size_t c = 0; c < spec.cameras.size(); ++c) {
    const std::vector<std::uint8_t>& rgb = images.rgb.at(c);
    WriteArray(g.get(), spec.cameras[c], H5T_STD_U8LE, H5T_NATIVE_UINT8,
               {images.pose.size(), static_cast<hsize_t>(spec.height),
                static_cast<hsize_t>(spec.width), 3},
               rgb.data());
    Doubles(g.get(), spec.cameras[c] + "_K", RowMajor(images.K.at(c)), {3, 3});
    Poses(g.get(), spec.cameras[c] + "_T_W_C", images.T_W_C.at(c));
  }
  WriteLabels(g.get(), images, spec);
}

void DoubleAttribute(hid_t obj, const std::string& name, double value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar dataspace");
  Handle attr(H5Acreate2(obj, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, "creating attribute " + name);
  Check(H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value), "writing attribute " + name);
}

// clock/: robot 2's clock against robot 1's, true and as the pipeline took it (docs/dataset.md).
void WriteClock(hid_t session, const ClockLabels& c) {
  Handle g(base::h5::CreateGroup(session, "clock"), H5Gclose, "creating clock");
  base::h5::WriteAttribute(g.get(), "timing", TimingModeName(c.timing.mode));
  DoubleAttribute(g.get(), "reference_time_s", c.truth.reference_time_s);
  DoubleAttribute(g.get(), "true_offset_s", c.truth.offset_s);
  DoubleAttribute(g.get(), "true_drift", c.truth.drift);
  DoubleAttribute(g.get(), "controller_reference_time_s", c.controller_truth.reference_time_s);
  DoubleAttribute(g.get(), "true_controller_offset_s", c.controller_truth.offset_s);
  DoubleAttribute(g.get(), "true_controller_drift", c.controller_truth.drift);
  if (c.timing.mode == TimingMode::kNone) return;
  // The mapping applied to robot 2's stamps, at the truth's reference time.
  const double t_ref = c.truth.reference_time_s;
  DoubleAttribute(g.get(), "applied_offset_s", c.timing.applied.ToRobot2(t_ref) - t_ref);
  DoubleAttribute(g.get(), "applied_drift", c.timing.applied.drift);
  if (c.timing.mode != TimingMode::kEstimate) return;
  const TimeAlignmentResult& e = c.timing.estimate;
  base::h5::WriteAttribute(g.get(), "estimate_status", StatusName(e.status));
  base::h5::WriteAttribute(g.get(), "estimate_message", e.message);
  if (!e.ok()) return;
  DoubleAttribute(g.get(), "estimated_offset_std_s", e.offset_std_s);
  DoubleAttribute(g.get(), "estimated_drift_std", e.drift_std);
  WriteIntAttribute(g.get(), "drift_estimated", e.drift_estimated ? 1 : 0);
}

void WriteSession(hid_t episode, int s, const sim::SessionResult& result,
                  const EpisodeSession& labels, const Episode& ep) {
  Handle g(base::h5::CreateGroup(episode, kSessionNames[s]), H5Gclose,
           std::string("creating ") + kSessionNames[s]);
  WriteIntAttribute(g.get(), "targets", static_cast<std::int64_t>(result.targets.size()));
  std::vector<int> pose;
  std::vector<double> start, end;
  for (const sim::StationaryInterval& i : result.stationary) {
    pose.push_back(i.target);
    start.push_back(i.start_s);
    end.push_back(i.end_s);
  }
  Ints(g.get(), "stationary_pose", pose);
  Doubles(g.get(), "stationary_start_s", start);
  Doubles(g.get(), "stationary_end_s", end);
  for (int r = 0; r < 2; ++r) {
    const int dof = result.packets[r].empty() ? 6 : static_cast<int>(result.packets[r][0].q.size());
    WriteRobot(g.get(), r == 0 ? "robot1" : "robot2", result.packets[r], labels.truth[r], dof);
  }
  WriteClock(g.get(), labels.clock);
  Handle p(base::h5::CreateGroup(g.get(), "pipeline"), H5Gclose, "creating pipeline");
  base::h5::WriteAttribute(p.get(), "timeline", labels.pipeline_timeline);
  Doubles(p.get(), "time_s", labels.pipeline.t);
  Ints(p.get(), "sample_index", labels.pipeline.source_index);
  Bytes(p.get(), "stationary", labels.pipeline.stationary);
  Ints(p.get(), "pose", labels.pipeline.pose);
  if (ep.with_images) WriteImages(g.get(), labels.images, ep.image_spec);
}

void WriteDeltas(hid_t g, const std::string& name, const DhDeltas& d) {
  const std::size_t n = d.delta_theta.size();
  std::vector<double> v;
  for (std::size_t j = 0; j < n; ++j) {
    for (const std::vector<double>* c : {&d.delta_theta, &d.delta_a, &d.delta_d, &d.delta_alpha}) {
      v.push_back(j < c->size() ? (*c)[j] : 0.0);
    }
  }
  Doubles(g, name, v, {n, 4});
}

// A drawn value as numbers (a scalar or a flat list), if it is one.
bool NumericValue(const std::string& yaml, std::vector<double>* out) {
  out->clear();
  try {
    const YAML::Node n = YAML::Load(yaml);
    if (n.IsScalar()) {
      double x;
      if (!YAML::convert<double>::decode(n, x)) return false;
      out->push_back(x);
      return true;
    }
    if (!n.IsSequence() || n.size() == 0) return false;
    for (std::size_t i = 0; i < n.size(); ++i) {
      double x;
      if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], x)) return false;
      out->push_back(x);
    }
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

void WriteParameters(hid_t episode, const std::vector<base::Override>& parameters) {
  Handle g(base::h5::CreateGroup(episode, "parameters"), H5Gclose, "creating parameters");
  nlohmann::json json = nlohmann::json::object();
  for (const base::Override& o : parameters) {
    std::vector<double> x;
    if (NumericValue(o.value, &x)) {
      Doubles(g.get(), o.key, x);
      json[o.key] = x.size() == 1 && o.value.find('[') == std::string::npos ? nlohmann::json(x[0])
                                                                             : nlohmann::json(x);
    } else {
      base::h5::WriteAttribute(g.get(), o.key, o.value);
      json[o.key] = o.value;
    }
  }
  base::h5::WriteAttribute(episode, "parameters", json.dump());
}

}  // namespace

void WriteIntAttribute(hid_t obj, const std::string& name, std::int64_t value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar dataspace");
  Handle attr(H5Acreate2(obj, name.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, "creating attribute " + name);
  Check(H5Awrite(attr.get(), H5T_NATIVE_INT64, &value), "writing attribute " + name);
}

void WriteUintAttribute(hid_t obj, const std::string& name, std::uint64_t value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar dataspace");
  Handle attr(H5Acreate2(obj, name.c_str(), H5T_STD_U64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, "creating attribute " + name);
  Check(H5Awrite(attr.get(), H5T_NATIVE_UINT64, &value), "writing attribute " + name);
}

void WriteArray(hid_t group, const std::string& name, hid_t file_type, hid_t mem_type,
                const std::vector<hsize_t>& dims, const void* data) {
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
               "dataspace for " + name);
  Handle dcpl(base::h5::UntimedCreationList(H5P_DATASET_CREATE), H5Pclose,
              "dataset creation list");
  hsize_t elements = 1;
  for (const hsize_t d : dims) elements *= d;
  if (elements > 0) {
    std::vector<hsize_t> chunk = dims;
    hsize_t row = 1;
    for (std::size_t i = 1; i < dims.size(); ++i) row *= dims[i];
    chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(dims[0], kChunkElements / std::max<hsize_t>(1, row)));
    Check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), "chunking " + name);
    Check(H5Pset_shuffle(dcpl.get()), "shuffle filter for " + name);
    Check(H5Pset_deflate(dcpl.get(), kDeflateLevel), "deflate filter for " + name);
  }
  Handle set(H5Dcreate2(group, name.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(),
                        H5P_DEFAULT),
             H5Dclose, "creating dataset " + name);
  if (elements > 0) {
    Check(H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "writing " + name);
  }
}

void WriteEpisode(hid_t parent, const std::string& name, const Episode& ep) {
  Handle g(base::h5::CreateGroup(parent, name), H5Gclose, "creating episode " + name);
  WriteIntAttribute(g.get(), "index", static_cast<std::int64_t>(ep.index));
  WriteUintAttribute(g.get(), "seed", ep.seed);
  base::h5::WriteAttribute(g.get(), "status", StatusName(ep.sim.status));
  base::h5::WriteAttribute(g.get(), "message", ep.sim.message);
  WriteParameters(g.get(), ep.parameters);
  Handle truth(base::h5::CreateGroup(g.get(), "truth"), H5Gclose, "creating truth");
  Doubles(truth.get(), "T_M1_M2", Matrix(ep.sim.T_M1_M2), {4, 4});
  Doubles(truth.get(), "T_E1_E2", Matrix(ep.sim.T_E1_E2), {4, 4});
  Doubles(truth.get(), "T_W_M1", Matrix(ep.sim.scenario.robots[0].T_W_M), {4, 4});
  Doubles(truth.get(), "T_W_M2", Matrix(ep.sim.scenario.robots[1].T_W_M), {4, 4});
  WriteDeltas(truth.get(), "dh_deltas_robot1", ep.sim.true_deltas[0]);
  WriteDeltas(truth.get(), "dh_deltas_robot2", ep.sim.true_deltas[1]);
  if (ep.sim.status != sim::SimStatus::kOk) return;
  const sim::SessionResult* results[2] = {&ep.sim.calibration, &ep.sim.evaluation};
  for (int s = 0; s < 2; ++s) WriteSession(g.get(), s, *results[s], ep.sessions[s], ep);
}

}  // namespace kinecal::dataset
