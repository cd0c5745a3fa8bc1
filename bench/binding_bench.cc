// The C++ side of bench/python_bench.py: forward kinematics of one configuration, of a batch, and
// the refined solve, on the inputs python_bench.py builds the same way (BindingInputs below), so
// that the Python module's cost per call can be read as a ratio against the C++ call. Run through
//   /usr/bin/python3 bench/python_bench.py --build build
// or alone: build/bench/binding_bench.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "kinecal/robot_model.h"
#include "kinecal/solver.h"

namespace kinecal {
namespace {

const RobotModel& Ur10() {
  static const RobotModel model =
      RobotModel::FromUrdfFile(std::string(KINECAL_SOURCE_DIR) + "/models/ur10/ur10.urdf");
  return model;
}

// Row i of the inputs, as python_bench.py builds it: home + 0.4 sin(1.7 i + j) per joint j.
Eigen::VectorXd Row(int i) {
  const double home[6] = {2.862, -1.518, 1.815, -0.314, 1.292, -1.571};
  Eigen::VectorXd q(6);
  for (int j = 0; j < 6; ++j) q(j) = home[j] + 0.4 * std::sin(1.7 * i + j);
  return q;
}

std::vector<PosePair> Pairs(int n) {
  const Pose X(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
               Eigen::Vector3d(1.4, 0.0, 0.0));
  const Pose Y(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix(),
               Eigen::Vector3d(0.0, 0.0, 0.0258));
  std::vector<PosePair> pairs;
  for (int i = 0; i < n; ++i) {
    const Pose A = Ur10().Fk(Row(i));
    pairs.push_back({A, X.inverse() * A * Y});
  }
  return pairs;
}

void BM_Fk(benchmark::State& state) {
  const Eigen::VectorXd q = Row(3);
  for (auto _ : state) benchmark::DoNotOptimize(Ur10().Fk(q));
}
BENCHMARK(BM_Fk);

void BM_FkBatch(benchmark::State& state) {
  std::vector<Eigen::VectorXd> rows;
  for (int i = 0; i < state.range(0); ++i) rows.push_back(Row(i));
  std::vector<Pose> out(rows.size());
  for (auto _ : state) {
    for (size_t i = 0; i < rows.size(); ++i) out[i] = Ur10().Fk(rows[i]);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_FkBatch)->Arg(1000);

void BM_SolveRefined(benchmark::State& state) {
  const std::vector<PosePair> pairs = Pairs(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(Solve(pairs, Method::kRefined));
}
BENCHMARK(BM_SolveRefined)->Arg(37)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace kinecal

BENCHMARK_MAIN();
