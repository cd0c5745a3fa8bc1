// The true clock of robot 2 against robot 1 in a simulated session: what an estimate of the
// offset and drift (kinecal/time_alignment.h) is compared with (`kinecal timing-study`, the
// dataset's `clock/` labels).
#pragma once

#include <vector>

#include "kinecal/sim/sampling.h"
#include "kinecal/time_alignment.h"

namespace kinecal::sim {

/// Which of a packet's stamps a log carries: the PC's arrival time (the simulator's RTDE
/// `timestamp`, what `kinecal run` reads) or the controller's own clock (`controller_timestamp`).
enum class StampClock { kArrival, kController };

/// The stamp `clock` gives packet `p`.
inline double Stamp(const Packet& p, StampClock clock) {
  return clock == StampClock::kArrival ? p.arrival_s : p.controller_time_s;
}

/// The least-squares line stamp = a + b * sample_time_s of one robot's packets (b = 1 + the
/// clock's rate error). Needs two packets with different sample times (std::invalid_argument).
struct StampLine {
  double a = 0.0, b = 1.0;
};
StampLine FitStampLine(const std::vector<Packet>& packets, StampClock clock);

/// Robot 2's stamps against robot 1's in the convention of kinecal/time_alignment.h,
/// t2 - t_ref = (1 + drift)(t1 - t_ref) + offset, with t_ref = reference_time_s on robot 1's
/// clock: from the two robots' stamp lines, so latency jitter and drops average out and a
/// constant latency counts as offset.
ClockMapping TrueClockMapping(const std::vector<Packet>& robot1, const std::vector<Packet>& robot2,
                              StampClock clock, double reference_time_s);

}  // namespace kinecal::sim
