// Benchmark of every kinecal solver on 37 synthetic pose pairs (two UR-10s, sigma = 1e-4 rad
// joint noise), optionally side by side with OpenCV's calibrateHandEye (Park) and
// calibrateRobotWorldHandEye (Shah) on the same data. Each benchmark reports the error of
// T_M1_M2 against the truth as counters (err_mm, err_deg).
//
//   build/bench/solver_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// BM_AllPairs/<method>/<n>: the all-pairs methods (n(n-1)/2 motions) on n = 200, 2 000 and 20 000
// samples of the same kind, beside OpenCV's calibrateHandEye with the same method (OpenCV forms
// the motions itself from the absolute poses), with counters heap_MB (peak heap held through
// operator new during the solve, tests/testing/heap_counter.h) and maxrss_MB (the process's peak
// resident set so far, getrusage). The 20 000-sample rows take about a minute each and are left
// out unless a filter names them:
//
//   build/bench/solver_bench --benchmark_filter='AllPairs/.*/20000'
//
// OpenCV has no 20 000 row: it holds every motion (2 x 10^8 of them).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cstring>
#include <map>
#include <new>
#include <string>
#include <vector>

#include "heap_counter.h"
#include "kinecal/robot_model.h"
#include "kinecal/solver.h"
#include "synthetic_cell.h"

#ifdef KINECAL_BENCH_WITH_OPENCV
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#endif

namespace {

using namespace kinecal;
namespace kt = kinecal::testing;

// n synthetic pose pairs (generated once per n; the first n of a longer set are the same).
const std::vector<PosePair>& Data(int n = 37) {
  static std::map<int, std::vector<PosePair>> data;
  auto it = data.find(n);
  if (it != data.end()) return it->second;
  const RobotModel model =
      RobotModel::FromUrdfFile(std::string(KINECAL_SOURCE_DIR) + "/models/ur10/ur10.urdf");
  const auto samples =
      kt::MakeCoupledSamples(model, model, kt::TrueT_M1_M2(), kt::TrueT_E1_E2(), n, 2018);
  return data.emplace(n, kt::PairsFromSamples(model, model, samples, 1e-4, 7)).first->second;
}

constexpr double kMB = 1024.0 * 1024.0;

double MaxRssMB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) * 1024.0 / kMB;  // ru_maxrss is in kB on Linux
}

// Measures the peak heap of the timed loop into counters heap_MB and maxrss_MB.
class MemoryCounters {
 public:
  MemoryCounters() : before_(kt::HeapBytesInUse()) { kt::ResetHeapPeak(); }
  void Report(benchmark::State& state) const {
    state.counters["heap_MB"] = static_cast<double>(kt::HeapPeakBytes() - before_) / kMB;
    state.counters["maxrss_MB"] = MaxRssMB();
  }

 private:
  std::size_t before_;
};

void ReportError(benchmark::State& state, const Pose& T_M1_M2) {
  const PoseError e = PoseDistance(T_M1_M2, kt::TrueT_M1_M2());
  state.counters["err_mm"] = e.translation_m * 1e3;
  state.counters["err_deg"] = e.rotation_rad * 180.0 / M_PI;
}

// `method` on the first n samples (37 for BM_Kinecal, the argument for BM_AllPairs).
void BM_Kinecal(benchmark::State& state, Method method, int n) {
  const auto& pairs = Data(n);
  const MemoryCounters memory;
  SolveResult r;
  try {
    for (auto _ : state) {
      r = Solve(pairs, method);
      benchmark::DoNotOptimize(r);
    }
  } catch (const std::bad_alloc&) {
    state.SkipWithError("std::bad_alloc");
    return;
  }
  if (!r.ok()) state.SkipWithError(r.message.c_str());
  ReportError(state, r.T_M1_M2);
  memory.Report(state);
}

#ifdef KINECAL_BENCH_WITH_OPENCV
void ToCv(const Pose& T, cv::Mat* R, cv::Mat* t) {
  Eigen::Matrix3d Rm = T.rotation();
  Eigen::Vector3d tv = T.translation();
  cv::eigen2cv(Rm, *R);
  cv::eigen2cv(tv, *t);
}
Pose FromCv(const cv::Mat& R, const cv::Mat& t) {
  Eigen::Matrix3d Rm;
  Eigen::Vector3d tv;
  cv::cv2eigen(R, Rm);
  cv::cv2eigen(t, tv);
  return Pose::FromProjected(Rm, tv);
}

// Mapping (../shared/notes/solvers.md): calibrateHandEye with gripper2base = T_M1_E1 and
// target2cam = inverse(T_M2_E2) gives cam2gripper = T_E1_E2; T_M1_M2 is then recovered as
// T_M1_E1 T_E1_E2 inverse(T_M2_E2), averaged (what kinecal does for AX=XB methods).
void BM_OpenCvHandEye(benchmark::State& state, cv::HandEyeCalibrationMethod method, int n) {
  const auto& pairs = Data(n);
  std::vector<cv::Mat> R_g2b, t_g2b, R_t2c, t_t2c;
  for (const auto& p : pairs) {
    cv::Mat R, t;
    ToCv(p.T_M1_E1, &R, &t);
    R_g2b.push_back(R.clone());
    t_g2b.push_back(t.clone());
    ToCv(p.T_M2_E2.inverse(), &R, &t);
    R_t2c.push_back(R.clone());
    t_t2c.push_back(t.clone());
  }
  const MemoryCounters memory;
  cv::Mat R_c2g, t_c2g;
  Pose X;
  try {
    for (auto _ : state) {
      cv::calibrateHandEye(R_g2b, t_g2b, R_t2c, t_t2c, R_c2g, t_c2g, method);
      const Pose Y = FromCv(R_c2g, t_c2g);
      std::vector<Eigen::Matrix3d> Rs;
      Eigen::Vector3d t = Eigen::Vector3d::Zero();
      for (const auto& p : pairs) {
        const Pose Xn = p.T_M1_E1 * Y * p.T_M2_E2.inverse();
        Rs.push_back(Xn.rotation());
        t += Xn.translation();
      }
      X = Pose(ChordalMean(Rs), t / static_cast<double>(pairs.size()));
      benchmark::DoNotOptimize(X);
    }
  } catch (const std::exception& e) {  // cv::Exception (out of memory) or std::bad_alloc
    state.SkipWithError(e.what());
    return;
  }
  ReportError(state, X);
  memory.Report(state);
}
void BM_OpenCvParkHandEye(benchmark::State& state) {
  BM_OpenCvHandEye(state, cv::CALIB_HAND_EYE_PARK, 37);
}

// calibrateRobotWorldHandEye solves A X = Z B: world2cam = T_M1_E1, base2gripper = T_M2_E2;
// base2world = T_E1_E2 and gripper2cam = T_M1_M2.
void BM_OpenCvShahRobotWorld(benchmark::State& state) {
  const auto& pairs = Data();
  std::vector<cv::Mat> R_w2c, t_w2c, R_b2g, t_b2g;
  for (const auto& p : pairs) {
    cv::Mat R, t;
    ToCv(p.T_M1_E1, &R, &t);
    R_w2c.push_back(R.clone());
    t_w2c.push_back(t.clone());
    ToCv(p.T_M2_E2, &R, &t);
    R_b2g.push_back(R.clone());
    t_b2g.push_back(t.clone());
  }
  cv::Mat R_b2w, t_b2w, R_g2c, t_g2c;
  for (auto _ : state) {
    cv::calibrateRobotWorldHandEye(R_w2c, t_w2c, R_b2g, t_b2g, R_b2w, t_b2w, R_g2c, t_g2c,
                                   cv::CALIB_ROBOT_WORLD_HAND_EYE_SHAH);
    benchmark::DoNotOptimize(R_g2c);
  }
  ReportError(state, FromCv(R_g2c, t_g2c));
}
BENCHMARK(BM_OpenCvParkHandEye)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OpenCvShahRobotWorld)->Unit(benchmark::kMicrosecond);

// OpenCV's calibrateHandEye method for each of kinecal's all-pairs methods.
const std::map<Method, cv::HandEyeCalibrationMethod>& OpenCvMethods() {
  static const std::map<Method, cv::HandEyeCalibrationMethod> kMethods = {
      {Method::kParkMartinPairs, cv::CALIB_HAND_EYE_PARK},
      {Method::kTsaiLenz, cv::CALIB_HAND_EYE_TSAI},
      {Method::kHoraud, cv::CALIB_HAND_EYE_HORAUD},
      {Method::kAndreff, cv::CALIB_HAND_EYE_ANDREFF},
      {Method::kDaniilidis, cv::CALIB_HAND_EYE_DANIILIDIS}};
  return kMethods;
}
#endif

const int kRegistered = [] {
  for (Method m : AllMethods()) {
    benchmark::RegisterBenchmark(("BM_Kinecal/" + MethodName(m)).c_str(),
                                 [m](benchmark::State& s) { BM_Kinecal(s, m, 37); })
        ->Unit(benchmark::kMicrosecond);
  }
  for (Method m : {Method::kParkMartinPairs, Method::kTsaiLenz, Method::kHoraud, Method::kAndreff,
                   Method::kDaniilidis}) {
    benchmark::RegisterBenchmark(
        ("BM_AllPairs/" + MethodName(m)).c_str(),
        [m](benchmark::State& s) { BM_Kinecal(s, m, static_cast<int>(s.range(0))); })
        ->Arg(200)
        ->Arg(2000)
        ->Arg(20000)
        ->Unit(benchmark::kMillisecond);
#ifdef KINECAL_BENCH_WITH_OPENCV
    const cv::HandEyeCalibrationMethod cv_method = OpenCvMethods().at(m);
    benchmark::RegisterBenchmark(("BM_AllPairs/opencv-" + MethodName(m)).c_str(),
                                 [cv_method](benchmark::State& s) {
                                   BM_OpenCvHandEye(s, cv_method, static_cast<int>(s.range(0)));
                                 })
        ->Arg(200)
        ->Arg(2000)
        ->Unit(benchmark::kMillisecond);
#endif
  }
  return 0;
}();

}  // namespace

// As BENCHMARK_MAIN, but without a --benchmark_filter the 20 000-sample rows are left out.
int main(int argc, char** argv) {
  std::vector<char*> args(argv, argv + argc);
  bool filtered = false;
  for (int i = 1; i < argc; ++i) filtered |= std::strncmp(argv[i], "--benchmark_filter", 18) == 0;
  std::string default_filter = "--benchmark_filter=-/20000$";
  if (!filtered) args.push_back(default_filter.data());
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
