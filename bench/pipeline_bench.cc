// Benchmark of the whole calibration pipeline on a pair of 10-minute RTDE logs of two coupled
// UR-10s (synthetic: 2 s dwells joined by 1 s moves, robot 2 lagging 8 ms, 1% dropped packets,
// 1e-4 rad encoder noise): parse both files + merge + stationary filter + clusters + FK + solve.
// The floors: < 1 s at 125 Hz (75 000 samples per log), < 4 s at 500 Hz, on one core.
// Rows at 125, 500 and 2 000 Hz (1x, 4x and 16x the samples of the same session): the counter
// samples_per_s stays flat while the cost grows linearly with the samples.
//
//   taskset -c 0 build/bench/pipeline_bench --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "kinecal/atomic_file.h"
#include "kinecal/pipeline.h"
#include "synthetic_cell.h"
#include "synthetic_session.h"

namespace {

using namespace kinecal;
namespace kt = kinecal::testing;

constexpr double kSessionSeconds = 600.0;
constexpr std::uint64_t kSeed = 600;

struct LogFiles {
  std::string log1, log2;
};

const RobotModel& Ur10() {
  static const RobotModel model =
      RobotModel::FromUrdfFile(std::string(KINECAL_SOURCE_DIR) + "/models/ur10/ur10.urdf");
  return model;
}

// Writes (once per rate) a 10-minute session's two RTDE logs to the temporary directory.
const LogFiles& Files(int rate_hz) {
  static std::map<int, LogFiles> files;
  auto it = files.find(rate_hz);
  if (it != files.end()) return it->second;
  kt::SessionSpec spec;
  spec.rate1_hz = spec.rate2_hz = rate_hz;
  spec.noise_rad = 1e-4;
  spec.seed = kSeed;
  spec.distinct_poses =
      static_cast<int>((kSessionSeconds + spec.move_s) / (spec.dwell_s + spec.move_s)) - spec.returns;
  const kt::SyntheticSession s =
      kt::MakeSession(Ur10(), Ur10(), {kt::TrueT_M1_M2(), kt::TrueT_E1_E2()}, spec);
  const std::string stem = (std::filesystem::temp_directory_path() /
                            ("kinecal_pipeline_bench_" + std::to_string(rate_hz)))
                               .string();
  LogFiles f{stem + "_robot1.txt", stem + "_robot2.txt"};
  WriteFileAtomic(f.log1, kt::ToRtdeText(s.log1));
  WriteFileAtomic(f.log2, kt::ToRtdeText(s.log2));
  return files.emplace(rate_hz, f).first->second;
}

// Samples of both logs handled per second of the timed loop.
void ReportSampleRate(benchmark::State& state, double samples) {
  state.counters["samples_per_s"] =
      benchmark::Counter(samples, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Pipeline(benchmark::State& state, Method method) {
  const int rate_hz = static_cast<int>(state.range(0));
  const LogFiles& f = Files(rate_hz);
  const PipelineConfig config;
  CalibrationReport report;
  for (auto _ : state) {
    const JointLog log1 = ReadRtdeLog(f.log1);
    const JointLog log2 = ReadRtdeLog(f.log2);
    report = RunCalibration(log1, log2, Ur10(), Ur10(), config, method);
    benchmark::DoNotOptimize(report);
  }
  if (!report.ok()) {
    state.SkipWithError(report.solve.message.c_str());
    return;
  }
  const PoseError e = PoseDistance(report.solve.T_M1_M2, kt::TrueT_M1_M2());
  state.counters["samples1"] = report.counts.raw_robot1;
  state.counters["samples2"] = report.counts.raw_robot2;
  state.counters["poses"] = report.counts.used;
  state.counters["err_mm"] = e.translation_m * 1e3;
  state.counters["err_deg"] = e.rotation_rad * 180.0 / M_PI;
  ReportSampleRate(state, report.counts.raw_robot1 + report.counts.raw_robot2);
}

// Parsing alone (both files), to see its share of the total.
void BM_ParseBothLogs(benchmark::State& state) {
  const LogFiles& f = Files(static_cast<int>(state.range(0)));
  std::size_t samples = 0;
  for (auto _ : state) {
    const JointLog log1 = ReadRtdeLog(f.log1);
    const JointLog log2 = ReadRtdeLog(f.log2);
    benchmark::DoNotOptimize(log1.t.data());
    benchmark::DoNotOptimize(log2.t.data());
    samples = log1.size() + log2.size();
  }
  ReportSampleRate(state, static_cast<double>(samples));
}

BENCHMARK_CAPTURE(BM_Pipeline, refined, Method::kRefined)
    ->Arg(125)->Arg(500)->Arg(2000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Pipeline, park_martin, Method::kParkMartin)
    ->Arg(125)->Arg(500)->Arg(2000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ParseBothLogs)->Arg(125)->Arg(500)->Arg(2000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
