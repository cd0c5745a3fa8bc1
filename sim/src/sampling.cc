#include "kinecal/sim/sampling.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace kinecal::sim {
namespace {

constexpr double kPpm = 1e-6;
// TCP delivers in order; a packet arriving "at the same time" as the previous one is stamped
// at least this much later by the PC.
constexpr double kMinArrivalSpacing_s = 1e-6;
// Slack for the first tick: a tick exactly at t = 0 must not be lost to rounding of offset * rate.
constexpr double kTickRounding = 1e-9;

}  // namespace

EncoderStream::EncoderStream(const SamplingSpec& spec, int dof, Rng rng)
    : spec_(spec), dof_(dof), rng_(std::move(rng)) {
  // First tick at or after t = 0.
  tick_ = static_cast<long>(std::ceil(spec_.clock_offset_s * spec_.rate_hz - kTickRounding));
  next_sample_time_ = SampleTimeOfTick(tick_);
  while (next_sample_time_ < 0.0) next_sample_time_ = SampleTimeOfTick(++tick_);
}

double EncoderStream::SampleTimeOfTick(long k) const {
  const double controller_time = static_cast<double>(k) / spec_.rate_hz;
  return (controller_time - spec_.clock_offset_s) / (1.0 + kPpm * spec_.clock_drift_ppm);
}

void EncoderStream::Sample(const Eigen::VectorXd& q_true) {
  Packet p;
  p.sample_time_s = next_sample_time_;
  p.controller_time_s = static_cast<double>(tick_) / spec_.rate_hz;
  p.q_true = q_true;
  p.q.resize(dof_);
  for (int i = 0; i < dof_; ++i) {
    double q = q_true[i];
    if (spec_.encoder_noise_rad > 0.0) q += rng_.Normal(0.0, spec_.encoder_noise_rad);
    if (spec_.encoder_resolution_rad > 0.0) {
      q = spec_.encoder_resolution_rad * std::round(q / spec_.encoder_resolution_rad);
    }
    p.q[i] = q;
  }
  double latency = spec_.latency_s;
  if (spec_.latency_jitter_s > 0.0) latency += rng_.Normal(0.0, spec_.latency_jitter_s);
  latency = std::max(0.0, latency);
  // Draw the drop decision every tick, so the noise stream does not depend on it.
  const bool dropped = spec_.drop_probability > 0.0 && rng_.Uniform() < spec_.drop_probability;
  ++stats_.ticks;
  if (dropped) {
    ++stats_.dropped;
  } else {
    p.arrival_s = std::max(p.sample_time_s + latency, last_arrival_ + kMinArrivalSpacing_s);
    last_arrival_ = p.arrival_s;
    packets_.push_back(std::move(p));
  }
  next_sample_time_ = SampleTimeOfTick(++tick_);
}

std::string RtdeCsv(const std::vector<Packet>& packets) {
  std::string out = "timestamp controller_timestamp";
  const int dof = packets.empty() ? 6 : static_cast<int>(packets.front().q.size());
  for (int i = 0; i < dof; ++i) out += " actual_q_" + std::to_string(i);
  out += "\n";
  char buf[64];
  for (const Packet& p : packets) {
    std::snprintf(buf, sizeof(buf), "%.6f %.6f", p.arrival_s, p.controller_time_s);
    out += buf;
    for (int i = 0; i < dof; ++i) {
      std::snprintf(buf, sizeof(buf), " %.10f", p.q[i]);
      out += buf;
    }
    out += "\n";
  }
  return out;
}

}  // namespace kinecal::sim
