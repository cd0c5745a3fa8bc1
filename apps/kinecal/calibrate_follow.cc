#include "calibrate_follow.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <string>
#include <thread>
#include <utility>

#include "commands.h"
#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"
#include "kinecal/live_pipeline.h"
#include "kinecal/log_tail.h"
#include "kinecal/next_pose.h"
#include "kinecal/uncertainty.h"

namespace kinecal::cli {
namespace {

// The exit code of a run ended by Ctrl-C (128 + SIGINT, as a shell reports it).
constexpr int kExitInterrupted = 130;
// The loop wakes at least this often to see a Ctrl-C [s].
constexpr double kMaxSleepS = 0.05;

// Set by the SIGINT handler, read by the loop: the handler does nothing else.
std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler may only touch lock-free atomics");

extern "C" void OnInterrupt(int) { g_interrupted.store(true); }

// Installs OnInterrupt for SIGINT for its lifetime, then restores the previous handler.
class InterruptHandler {
 public:
  InterruptHandler() {
    g_interrupted.store(false);
    struct sigaction action {};
    action.sa_handler = OnInterrupt;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previous_);
  }
  ~InterruptHandler() { sigaction(SIGINT, &previous_, nullptr); }
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;

 private:
  struct sigaction previous_ {};
};

void CheckPositive(const char* flag, double value, bool zero_allowed) {
  if (value > 0 || (zero_allowed && value == 0)) return;
  throw InputError(flag, 0, "",
                   std::string("must be a number ") + (zero_allowed ? ">= 0" : "> 0") +
                       ", got " + std::to_string(value));
}

// The calibration on the poses so far and its predicted uncertainty.
struct State {
  CalibrationReport report;
  PredictedUncertainty uncertainty;
  bool met = false;
};

State Calibrate(SessionPoses poses, const RobotModel& r1, const RobotModel& r2,
                const PipelineConfig& config, Method method, const FollowOptions& options) {
  State s;
  s.report = CalibrateFromPoses(std::move(poses), r1, r2, config, method);
  if (s.report.ok() && s.report.estimate) {
    s.uncertainty = SummarizeUncertainty(*s.report.estimate, s.report.subsets, config.kinematic);
  }
  s.met = s.uncertainty.ok &&
          MeetsTarget(s.uncertainty, config.model, options.target_mm, options.target_deg);
  return s;
}

// "poses 12: std T_M1_M2 0.0812 mm, 0.00731 deg; relative flange pose 0.0104 mm, 0.00122 deg;
// aligned 0.0210 mm, 0.00190 deg: not yet"
std::string Line(const State& s) {
  const std::string poses = "poses " + std::to_string(s.report.counts.used) + ": ";
  if (!s.uncertainty.ok) {
    return poses + "no predicted std yet (" + StatusName(s.report.status()) + "): not yet";
  }
  std::string line = poses + "std " + DescribeUncertainty(s.uncertainty) + ": " +
                     (s.met ? "target met" : "not yet");
  // When the model does not fit, no std bounds the error and no target is met, however many
  // poses follow.
  return line + MisfitNote(s.uncertainty);
}

void WriteResult(const FollowOptions& options, const State& s) {
  if (options.out.empty()) return;
  WriteFileAtomic(options.out, ToJson(s.report).dump(2) + "\n");
  std::cout << "wrote " << options.out << "\n";
}

}  // namespace

void CheckFollowOptions(const FollowOptions& options) {
  CheckPositive("--target-mm", options.target_mm, false);
  CheckPositive("--target-deg", options.target_deg, false);
  CheckPositive("--poll-s", options.poll_s, false);
  CheckPositive("--idle-s", options.idle_s, true);
}

int RunCalibrateFollow(const FollowOptions& options, const RobotModel& r1, const RobotModel& r2,
                       const PipelineConfig& config, Method method) {
  using Clock = std::chrono::steady_clock;
  CheckFollowOptions(options);
  RtdeLogTail tail1(options.log1), tail2(options.log2);
  LivePipeline live(r1, r2, config);
  const InterruptHandler handler;
  std::cout << "following " << options.log1 << " and " << options.log2 << " (target: "
            << options.target_mm << " mm, " << options.target_deg << " deg";
  if (options.idle_s > 0) std::cout << ", end after " << options.idle_s << " s without growth";
  std::cout << "; Ctrl-C writes the result so far)" << std::endl;
  int reported = 0;  // poses of the last line printed
  Clock::time_point grew = Clock::now();
  while (true) {
    const std::uint64_t bytes = tail1.bytes() + tail2.bytes();
    live.Append1(tail1.Poll());
    live.Append2(tail2.Poll());
    if (tail1.bytes() + tail2.bytes() != bytes) grew = Clock::now();
    SessionPoses poses = live.Poses();
    const int used = poses.counts.used;
    if (used > reported) {
      reported = used;
      const State s = Calibrate(std::move(poses), r1, r2, config, method, options);
      std::cout << Line(s) << std::endl;
      if (options.advise && !s.met && s.report.ok() && s.report.estimate) {
        NextPoseOptions next;
        next.target = {options.target_mm, options.target_deg};
        next.expected_samples = MedianSamples(s.report.subsets);
        const NextPoseAdvice advice =
            AdviseNextPose(*s.report.estimate, s.report.subsets, config.kinematic, next);
        std::cout << "  next: " << (advice.ok ? advice.instruction : advice.message) << std::endl;
      }
      if (s.met) {
        std::cout << "target met with " << used << " poses\n";
        WriteResult(options, s);
        return kExitOk;
      }
    }
    if (g_interrupted.load()) {
      const State s = Calibrate(live.Poses(), r1, r2, config, method, options);
      std::cout << "interrupted: " << Line(s) << std::endl;
      WriteResult(options, s);
      return kExitInterrupted;
    }
    const double idle = std::chrono::duration<double>(Clock::now() - grew).count();
    if (options.idle_s > 0 && idle >= options.idle_s) {
      // The end of input: the last lines and the samples that waited for more data.
      // A last line without its newline may be a write in progress (the recorder paused
      // mid-line for longer than --idle-s): left out with a note rather than parsed.
      const auto finish = [&](RtdeLogTail& tail) {
        JointLog rows = tail.Finish(RtdeLogTail::UnterminatedLine::kLeaveOut);
        if (tail.left_out_bytes() > 0) {
          std::cerr << "kinecal calibrate: note: " << tail.path() << ":" << tail.left_out_line()
                    << ": the last line has no newline after " << options.idle_s
                    << " s without growth (a write in progress?): left out\n";
        }
        return rows;
      };
      live.Append1(finish(tail1));
      live.Append2(finish(tail2));
      const State s = Calibrate(live.Finish(), r1, r2, config, method, options);
      std::cout << "no growth for " << options.idle_s << " s: the end of the logs\n"
                << DescribeTiming(s.report.timing) << DescribeCounts(s.report.counts) << Line(s)
                << std::endl;
      WriteResult(options, s);
      if (s.met) return kExitOk;
      std::cerr << "kinecal calibrate: the logs ended before the target was met"
                << (s.report.ok() ? "" : ": " + StatusName(s.report.status()) + ": " +
                                             s.report.message())
                << "\n";
      return kExitDegenerate;
    }
    // Sleep the poll time, in steps short enough to see a Ctrl-C soon.
    const Clock::time_point wake = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                      std::chrono::duration<double>(options.poll_s));
    while (!g_interrupted.load() && Clock::now() < wake) {
      std::this_thread::sleep_for(std::min(
          wake - Clock::now(), std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(kMaxSleepS))));
    }
  }
}

}  // namespace kinecal::cli
