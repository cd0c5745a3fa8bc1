#include "kinecal/sim/clock_truth.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "kinecal/sim/random.h"

namespace kinecal::sim {
namespace {

std::vector<Packet> Stream(const SamplingSpec& spec, double seconds, const char* name) {
  EncoderStream s(spec, 6, Rng(5, name));
  while (s.next_sample_time() <= seconds) s.Sample(Eigen::VectorXd::Zero(6));
  return s.packets();
}

// Controller clocks are exact lines of the sample time: the mapping is the clocks' own.
TEST(ClockTruth, ControllerClocksGiveTheirOffsetAndDrift) {
  SamplingSpec a, b;
  a.clock_offset_s = 0.0013;
  a.clock_drift_ppm = 20;
  b.clock_offset_s = 0.0851;
  b.clock_drift_ppm = -80;
  const std::vector<Packet> p1 = Stream(a, 60.0, "robot1"), p2 = Stream(b, 60.0, "robot2");
  const StampLine l1 = FitStampLine(p1, StampClock::kController);
  EXPECT_NEAR(l1.b, 1 + 20e-6, 1e-12);
  EXPECT_NEAR(l1.a, 0.0013, 1e-9);
  const double t_ref = 30.0;
  const ClockMapping m = TrueClockMapping(p1, p2, StampClock::kController, t_ref);
  const double s = (t_ref - 0.0013) / (1 + 20e-6);  // the instant robot 1 reads t_ref
  EXPECT_NEAR(m.offset_s, (1 - 80e-6) * s + 0.0851 - t_ref, 1e-9);
  EXPECT_NEAR(m.drift, (1 - 80e-6) / (1 + 20e-6) - 1, 1e-12);
  EXPECT_EQ(m.reference_time_s, t_ref);
  // It maps robot 2's stamp of an instant onto robot 1's stamp of it.
  EXPECT_NEAR(m.ToRobot1(p2[4000].controller_time_s),
              (1 + 20e-6) * p2[4000].sample_time_s + 0.0013, 1e-9);
}

// Arrival stamps: robot 2's extra latency is the offset, the jitter averages out, no drift.
TEST(ClockTruth, ArrivalStampsGiveTheLatencyDifference) {
  SamplingSpec a, b;
  a.latency_s = 0.005;
  b.latency_s = 0.013;
  a.latency_jitter_s = b.latency_jitter_s = 0.001;
  a.clock_drift_ppm = 100;  // the controller clock does not enter the arrival stamps
  const std::vector<Packet> p1 = Stream(a, 60.0, "robot1"), p2 = Stream(b, 60.0, "robot2");
  const ClockMapping m = TrueClockMapping(p1, p2, StampClock::kArrival, 20.0);
  EXPECT_NEAR(m.offset_s, 0.008, 1e-4);
  EXPECT_NEAR(m.drift, 0.0, 5e-6);
}

TEST(ClockTruth, TooFewPacketsAreRefused) {
  const std::vector<Packet> one(1);
  EXPECT_THROW(FitStampLine(one, StampClock::kArrival), std::invalid_argument);
  std::vector<Packet> same(3);  // all sampled at t = 0
  EXPECT_THROW(FitStampLine(same, StampClock::kController), std::invalid_argument);
}

}  // namespace
}  // namespace kinecal::sim
