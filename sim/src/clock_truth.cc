#include "kinecal/sim/clock_truth.h"

#include <stdexcept>

namespace kinecal::sim {

StampLine FitStampLine(const std::vector<Packet>& packets, StampClock clock) {
  if (packets.size() < 2) throw std::invalid_argument("FitStampLine: fewer than two packets");
  // Centred sums: sample times of a long session are large against their spread per step.
  double mean_x = 0, mean_y = 0;
  for (const Packet& p : packets) {
    mean_x += p.sample_time_s;
    mean_y += Stamp(p, clock);
  }
  const double n = static_cast<double>(packets.size());
  mean_x /= n;
  mean_y /= n;
  double sxx = 0, sxy = 0;
  for (const Packet& p : packets) {
    const double x = p.sample_time_s - mean_x;
    const double y = Stamp(p, clock) - mean_y;
    sxx += x * x;
    sxy += x * y;
  }
  if (!(sxx > 0)) throw std::invalid_argument("FitStampLine: all packets sampled at one time");
  StampLine line;
  line.b = sxy / sxx;
  line.a = mean_y - line.b * mean_x;
  return line;
}

ClockMapping TrueClockMapping(const std::vector<Packet>& robot1, const std::vector<Packet>& robot2,
                              StampClock clock, double reference_time_s) {
  const StampLine l1 = FitStampLine(robot1, clock);
  const StampLine l2 = FitStampLine(robot2, clock);
  // The instant robot 1 stamps t_ref, and what robot 2 stamps then.
  const double t = (reference_time_s - l1.a) / l1.b;
  ClockMapping m;
  m.reference_time_s = reference_time_s;
  m.offset_s = l2.a + l2.b * t - reference_time_s;
  m.drift = l2.b / l1.b - 1.0;
  return m;
}

}  // namespace kinecal::sim
