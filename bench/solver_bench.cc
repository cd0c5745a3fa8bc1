// Benchmark of every kinecal solver on 37 synthetic pose pairs (two UR-10s, sigma = 1e-4 rad
// joint noise), optionally side by side with OpenCV's calibrateHandEye (Park) and
// calibrateRobotWorldHandEye (Shah) on the same data. Each benchmark reports the error of
// T_M1_M2 against the truth as counters (err_mm, err_deg).
//
//   build/bench/solver_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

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

const std::vector<PosePair>& Data() {
  static const std::vector<PosePair> pairs = [] {
    const RobotModel model =
        RobotModel::FromUrdfFile(std::string(KINECAL_SOURCE_DIR) + "/models/ur10/ur10.urdf");
    const auto samples = kt::MakeCoupledSamples(model, model, kt::TrueT_M1_M2(),
                                                     kt::TrueT_E1_E2(), 37, 2018);
    return kt::PairsFromSamples(model, model, samples, 1e-4, 7);
  }();
  return pairs;
}

void ReportError(benchmark::State& state, const Pose& T_M1_M2) {
  const PoseError e = PoseDistance(T_M1_M2, kt::TrueT_M1_M2());
  state.counters["err_mm"] = e.translation_m * 1e3;
  state.counters["err_deg"] = e.rotation_rad * 180.0 / M_PI;
}

void BM_Kinecal(benchmark::State& state, Method method) {
  const auto& pairs = Data();
  SolveResult r;
  for (auto _ : state) {
    r = Solve(pairs, method);
    benchmark::DoNotOptimize(r);
  }
  if (!r.ok()) state.SkipWithError(r.message.c_str());
  ReportError(state, r.T_M1_M2);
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
void BM_OpenCvParkHandEye(benchmark::State& state) {
  const auto& pairs = Data();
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
  cv::Mat R_c2g, t_c2g;
  Pose X;
  for (auto _ : state) {
    cv::calibrateHandEye(R_g2b, t_g2b, R_t2c, t_t2c, R_c2g, t_c2g, cv::CALIB_HAND_EYE_PARK);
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
  ReportError(state, X);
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
#endif

const int kRegistered = [] {
  for (Method m : AllMethods()) {
    benchmark::RegisterBenchmark(("BM_Kinecal/" + MethodName(m)).c_str(),
                                 [m](benchmark::State& s) { BM_Kinecal(s, m); })
        ->Unit(benchmark::kMicrosecond);
  }
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
