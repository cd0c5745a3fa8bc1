// The kinematic self-calibration against the rigid `refined` solve on the same poses (issue 15:
// 37 poses in <= 50 ms, 1 000 poses in <= 2 s), and the predicted uncertainty and next-pose
// advice on top of a calibration (issue 16). Run:
//   build/bench/kinematic_bench --benchmark_repetitions=3
// Poses: two UR-10s with DH deviations of 0.5 mm / 1 mrad, coupled through the truth's inverse
// kinematics, encoder noise 2e-5 rad.
#include <benchmark/benchmark.h>

#include <map>
#include <random>

#include "kinecal/kinematic_calibration.h"
#include "kinecal/next_pose.h"
#include "kinecal/robot_model.h"
#include "synthetic_cell.h"

namespace kinecal {
namespace {

struct Data {
  RobotModel nominal;
  std::vector<PoseSubset> poses;
  std::vector<PosePair> pairs;
};

const Data& Poses(int n) {
  static std::map<int, Data> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  Data d;
  d.nominal = RobotModel::FromUrdfFile(std::string(KINECAL_SOURCE_DIR) + "/models/ur10/ur10.urdf");
  std::mt19937_64 rng(7);
  const RobotModel t1 = d.nominal.WithDhDeltas(testing::DrawUrDeviations(0.5e-3, 1e-3, rng));
  const RobotModel t2 = d.nominal.WithDhDeltas(testing::DrawUrDeviations(0.5e-3, 1e-3, rng));
  const Pose X(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
               Eigen::Vector3d(1.4, 0.0, 0.0));
  Vector6d q1h, q2h;
  q1h << 0.2, -1.2, 1.6, -1.9, -1.5, 0.3;
  q2h << -0.1, -1.9, 1.7, -1.2, -1.6, -0.4;
  const Pose Y = t1.Fk(q1h).inverse() * X * t2.Fk(q2h);
  d.poses = testing::CoupledSubsets(t1, t2, X, Y, q1h, q2h, n, 0.4, 2e-5, rng);
  for (const PoseSubset& s : d.poses) d.pairs.push_back({d.nominal.Fk(s.q1), d.nominal.Fk(s.q2)});
  return cache.emplace(n, std::move(d)).first->second;
}

void BM_Refined(benchmark::State& state) {
  const Data& d = Poses(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(Solve(d.pairs, Method::kRefined));
}

void BM_RigidWithCovariance(benchmark::State& state) {
  const Data& d = Poses(static_cast<int>(state.range(0)));
  const SolveResult start = Solve(d.pairs, Method::kRefined);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        CalibrateKinematics(d.poses, d.nominal, d.nominal, start, CalibrationModel::kRigid));
  }
}

void BM_Kinematic(benchmark::State& state) {
  const Data& d = Poses(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    // What the pipeline does: the rigid start, then the kinematic model.
    const SolveResult start = Solve(d.pairs, Method::kRefined);
    const KinematicCalibrationResult r =
        CalibrateKinematics(d.poses, d.nominal, d.nominal, start, CalibrationModel::kKinematic);
    if (!r.ok()) state.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(r);
  }
}

// What `kinecal advise` / `calibrate --follow --advise` add after a calibration: the predicted
// uncertainty, and the advice over 100 candidates (arg 0: rigid model, 1: kinematic), on 37 poses.
KinematicCalibrationResult Estimate(const Data& d, CalibrationModel model) {
  return CalibrateKinematics(d.poses, d.nominal, d.nominal, Solve(d.pairs, Method::kRefined), model);
}
CalibrationModel ModelOf(const benchmark::State& state) {
  return state.range(0) == 0 ? CalibrationModel::kRigid : CalibrationModel::kKinematic;
}
void BM_SummarizeUncertainty(benchmark::State& state) {
  const Data& d = Poses(37);
  const KinematicCalibrationResult r = Estimate(d, ModelOf(state));
  for (auto _ : state) benchmark::DoNotOptimize(SummarizeUncertainty(r, d.poses));
}
void BM_AdviseNextPose(benchmark::State& state) {
  const Data& d = Poses(37);
  const KinematicCalibrationResult r = Estimate(d, ModelOf(state));
  NextPoseOptions o;
  o.candidates = 100;
  for (auto _ : state) {
    const NextPoseAdvice a = AdviseNextPose(r, d.poses, {}, o);
    if (!a.ok) state.SkipWithError(a.message.c_str());
    benchmark::DoNotOptimize(a);
  }
}

BENCHMARK(BM_SummarizeUncertainty)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AdviseNextPose)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Refined)->Arg(37)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RigidWithCovariance)->Arg(37)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Kinematic)->Arg(37)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace kinecal

BENCHMARK_MAIN();
