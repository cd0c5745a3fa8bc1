#include "kinecal/sim/sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace kinecal::sim {
namespace {

struct Moments {
  double mean = 0, sd = 0;
};
Moments Stats(const std::vector<double>& x) {
  Moments m;
  for (double v : x) m.mean += v;
  m.mean /= static_cast<double>(x.size());
  for (double v : x) m.sd += (v - m.mean) * (v - m.mean);
  m.sd = std::sqrt(m.sd / static_cast<double>(x.size() - 1));
  return m;
}

// Runs a stream for `seconds` of simulated time on a constant joint vector.
EncoderStream RunStream(const SamplingSpec& spec, double seconds, const Eigen::VectorXd& q) {
  EncoderStream s(spec, static_cast<int>(q.size()), Rng(17, "sampling_test"));
  while (s.next_sample_time() <= seconds) s.Sample(q);
  return s;
}

TEST(EncoderStream, RateDriftAndOffset) {
  SamplingSpec spec;
  spec.rate_hz = 125;
  spec.clock_drift_ppm = 100;
  spec.clock_offset_s = 0.0031;
  const EncoderStream s = RunStream(spec, 100.0, Eigen::VectorXd::Zero(6));
  const auto& p = s.packets();
  // 100 s of simulated time at 125 Hz on a clock running 100 ppm fast.
  EXPECT_NEAR(static_cast<double>(p.size()), 12500 * (1 + 1e-4), 1.0);
  const double period = (p.back().sample_time_s - p.front().sample_time_s) / (p.size() - 1);
  EXPECT_NEAR(period, 0.008 / (1 + 1e-4), 1e-12);
  // The offset sets the phase: the controller clock reads k / rate at its ticks.
  EXPECT_NEAR(p.front().controller_time_s - p.front().sample_time_s * (1 + 1e-4), 0.0031, 1e-12);
  EXPECT_GE(p.front().sample_time_s, 0.0);
}

TEST(EncoderStream, LatencyJitterAndDropsReproduceTheirStatistics) {
  SamplingSpec spec;
  spec.latency_s = 0.010;
  spec.latency_jitter_s = 0.002;
  spec.drop_probability = 0.05;
  const EncoderStream s = RunStream(spec, 400.0, Eigen::VectorXd::Zero(6));
  std::vector<double> delay;
  double last = -1.0;
  for (const Packet& p : s.packets()) {
    delay.push_back(p.arrival_s - p.sample_time_s);
    EXPECT_GT(p.arrival_s, last);
    last = p.arrival_s;
  }
  const Moments m = Stats(delay);
  EXPECT_NEAR(m.mean, 0.010, 1e-4);
  EXPECT_NEAR(m.sd, 0.002, 1e-4);
  const double drop_rate = static_cast<double>(s.stats().dropped) / s.stats().ticks;
  EXPECT_NEAR(drop_rate, 0.05, 0.005);
  EXPECT_EQ(s.stats().ticks - s.stats().dropped, static_cast<long>(s.packets().size()));
}

TEST(EncoderStream, NoiseAndQuantisation) {
  SamplingSpec spec;
  spec.encoder_noise_rad = 2e-5;
  Eigen::VectorXd q(6);
  q << 0.1, -1.2, 2.0, 0.3, -0.4, 1.5;
  const EncoderStream s = RunStream(spec, 100.0, q);
  std::vector<double> err;
  for (const Packet& p : s.packets()) {
    err.push_back(p.q[2] - q[2]);
    ASSERT_EQ(p.q_true.size(), 6);
    EXPECT_EQ(p.q_true, q) << "the true reading is kept beside the noisy one";
  }
  const Moments m = Stats(err);
  EXPECT_NEAR(m.mean, 0.0, 1e-6);
  EXPECT_NEAR(m.sd, 2e-5, 1e-6);

  SamplingSpec quantised;
  quantised.encoder_resolution_rad = 1e-4;
  const EncoderStream sq = RunStream(quantised, 1.0, q);
  for (const Packet& p : sq.packets()) {
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(p.q[i] / 1e-4, std::round(p.q[i] / 1e-4), 1e-6);
      EXPECT_LE(std::abs(p.q[i] - q[i]), 0.5e-4 + 1e-15);
    }
  }
}

TEST(RtdeCsv, HeaderAndColumns) {
  SamplingSpec spec;
  const EncoderStream s = RunStream(spec, 0.02, Eigen::VectorXd::Constant(6, 0.5));
  const std::string csv = RtdeCsv(s.packets());
  std::istringstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header,
            "timestamp controller_timestamp actual_q_0 actual_q_1 actual_q_2 actual_q_3 "
            "actual_q_4 actual_q_5");
  std::getline(in, line);
  EXPECT_EQ(line, "0.000000 0.000000 0.5000000000 0.5000000000 0.5000000000 0.5000000000 "
                  "0.5000000000 0.5000000000");
}

}  // namespace
}  // namespace kinecal::sim
