// The kinematic self-calibration against the rigid `refined` solve on the same poses (issue 15:
// 37 poses in <= 50 ms, 1 000 poses in <= 2 s). Run:
//   build/bench/kinematic_bench --benchmark_repetitions=3
// Poses: two UR-10s with DH deviations of 0.5 mm / 1 mrad, coupled through the truth's inverse
// kinematics, encoder noise 2e-5 rad.
#include <benchmark/benchmark.h>

#include <map>
#include <random>

#include "kinecal/kinematic_calibration.h"
#include "kinecal/robot_model.h"

namespace kinecal {
namespace {

struct Data {
  RobotModel nominal;
  std::vector<PoseSubset> poses;
  std::vector<PosePair> pairs;
};

DhDeltas Draw(std::mt19937_64& rng) {
  std::normal_distribution<double> L(0, 0.5e-3), A(0, 1e-3);
  DhDeltas d;
  for (int i = 0; i < 6; ++i) {
    d.delta_theta.push_back(A(rng));
    d.delta_a.push_back(i < 5 ? L(rng) : 0);
    d.delta_d.push_back(L(rng));
    d.delta_alpha.push_back(i < 5 ? A(rng) : 0);
  }
  return d;
}

const Data& Poses(int n) {
  static std::map<int, Data> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  Data d;
  d.nominal = RobotModel::FromUrdfFile(std::string(KINECAL_SOURCE_DIR) + "/models/ur10/ur10.urdf");
  std::mt19937_64 rng(7);
  const RobotModel t1 = d.nominal.WithDhDeltas(Draw(rng));
  const RobotModel t2 = d.nominal.WithDhDeltas(Draw(rng));
  const Pose X(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
               Eigen::Vector3d(1.4, 0.0, 0.0));
  Vector6d q1h, q2h;
  q1h << 0.2, -1.2, 1.6, -1.9, -1.5, 0.3;
  q2h << -0.1, -1.9, 1.7, -1.2, -1.6, -0.4;
  const Pose Y = t1.Fk(q1h).inverse() * X * t2.Fk(q2h);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  std::normal_distribution<double> noise(0, 2e-5);
  while (static_cast<int>(d.poses.size()) < n) {
    PoseSubset s;
    for (int i = 0; i < 6; ++i) s.q1[i] = q1h[i] + u(rng);
    const IkResult ik = SolveIk(t2, X.inverse() * t1.Fk(s.q1) * Y, q2h, 500);
    if (!ik.converged) continue;
    s.q2 = ik.q;
    for (int i = 0; i < 6; ++i) s.q1[i] += noise(rng), s.q2[i] += noise(rng);
    s.samples = 1;
    d.poses.push_back(s);
    d.pairs.push_back({d.nominal.Fk(s.q1), d.nominal.Fk(s.q2)});
  }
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

BENCHMARK(BM_Refined)->Arg(37)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RigidWithCovariance)->Arg(37)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Kinematic)->Arg(37)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace kinecal

BENCHMARK_MAIN();
