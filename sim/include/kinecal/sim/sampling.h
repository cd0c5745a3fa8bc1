// The controller side of the data path: each robot's controller reads its encoders on its own
// clock, adds noise and quantisation, and streams packets to the recording PC, which stamps their
// arrival time. Writes the RTDE CSV logs that `kinecal calibrate` reads.
//
// Clocks: the controller's clock reads c(t) = (1 + drift) t + offset at simulated time t; it
// samples when c crosses k / rate. A packet sampled at t arrives at t + latency + jitter (never
// before an earlier packet: the stream is TCP); dropped packets never arrive.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "kinecal/sim/random.h"
#include "kinecal/sim/scenario.h"

namespace kinecal::sim {

/// One RTDE packet as recorded by the PC.
struct Packet {
  double arrival_s = 0.0;          ///< PC clock (= simulated time) when it arrived
  double controller_time_s = 0.0;  ///< the controller's own clock at sampling
  double sample_time_s = 0.0;      ///< true simulated time of the reading (not in the log)
  Eigen::VectorXd q;               ///< measured joint values [rad]
  Eigen::VectorXd q_true;          ///< true joint values at sample_time_s (not in the log)
};

struct StreamStats {
  long ticks = 0;       ///< samples taken
  long dropped = 0;     ///< packets lost
};

/// A controller's sample clock and packet stream.
class EncoderStream {
 public:
  EncoderStream(const SamplingSpec& spec, int dof, Rng rng);
  /// Simulated time of the next sample.
  double next_sample_time() const { return next_sample_time_; }
  /// Takes the sample due at next_sample_time() with true joint values q_true and advances.
  void Sample(const Eigen::VectorXd& q_true);
  /// Starts a new session: clears packets, keeps the clock.
  void ClearPackets() { packets_.clear(); }
  const std::vector<Packet>& packets() const { return packets_; }
  const StreamStats& stats() const { return stats_; }
  const SamplingSpec& spec() const { return spec_; }

 private:
  double SampleTimeOfTick(long k) const;
  SamplingSpec spec_;
  int dof_;
  Rng rng_;
  long tick_ = 0;
  double next_sample_time_ = 0.0;
  double last_arrival_ = -1.0;
  std::vector<Packet> packets_;
  StreamStats stats_;
};

/// The RTDE CSV text: header "timestamp controller_timestamp actual_q_0 ... actual_q_5",
/// space-separated, one packet per line, timestamps in s, joint values in rad.
std::string RtdeCsv(const std::vector<Packet>& packets);

}  // namespace kinecal::sim
