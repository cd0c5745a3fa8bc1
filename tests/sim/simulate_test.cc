#include "kinecal/sim/simulate.h"

#include <gtest/gtest.h>

#include <map>
#include <utility>
#include <vector>

#include "kinecal/sim/outputs.h"
#include "sim_testing.h"

namespace kinecal::sim {
namespace {

// Floors of the issue: closure error below 5 um while guiding and below 1 um at rest.
constexpr double kMaxClosureMoving_m = 5e-6;
constexpr double kMaxClosureRest_m = 1e-6;

class ShortRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // The paper's moves take 1.2 s; shortened to 0.8 s over its wide workspace they would be
    // faster than a person guides and beyond the weld's closure floor while moving.
    scenario_ = new Scenario(testing::ShortScenario("paper_ur10_pair", 6, 4));
    scenario_->op.move_s = 1.2;
    result_ = new SimulationResult(Simulate(*scenario_));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete scenario_;
  }
  static Scenario* scenario_;
  static SimulationResult* result_;
};
Scenario* ShortRun::scenario_ = nullptr;
SimulationResult* ShortRun::result_ = nullptr;

TEST_F(ShortRun, CompletesWithClosureWithinFloors) {
  ASSERT_EQ(result_->status, SimStatus::kOk) << result_->message;
  for (const SessionResult* s : {&result_->calibration, &result_->evaluation}) {
    SCOPED_TRACE(s->name);
    EXPECT_LT(s->max_closure_moving_m, kMaxClosureMoving_m);
    EXPECT_LT(s->max_closure_rest_m, kMaxClosureRest_m);
    EXPECT_GT(s->max_closure_moving_m, 0.0);
    RecordProperty(s->name + "_closure_moving_um", std::to_string(s->max_closure_moving_m * 1e6));
    RecordProperty(s->name + "_closure_rest_um", std::to_string(s->max_closure_rest_m * 1e6));
  }
}

TEST_F(ShortRun, EveryTargetGivesAStationaryInterval) {
  ASSERT_EQ(result_->status, SimStatus::kOk) << result_->message;
  EXPECT_EQ(result_->calibration.stationary.size(), 6u);
  EXPECT_EQ(result_->evaluation.stationary.size(), 4u);
  for (const StationaryInterval& i : result_->calibration.stationary) {
    EXPECT_GT(i.end_s - i.start_s, 0.25) << "target " << i.target;
  }
}

// The operator reaches each target: at the end of its dwell the coupler is near the target. The
// hand is compliant and the joints have friction, so "near" is millimetres and a few degrees.
constexpr double kReachTolerance_m = 1e-2;
constexpr double kReachTolerance_rad = 0.05;
TEST_F(ShortRun, OperatorReachesTargets) {
  ASSERT_EQ(result_->status, SimStatus::kOk) << result_->message;
  const SessionResult& s = result_->calibration;
  const Cell cell = BuildCell(*scenario_);
  for (const StationaryInterval& i : s.stationary) {
    // The last trajectory sample of the interval.
    const TrajectorySample* last = nullptr;
    for (const TrajectorySample& x : s.trajectory) {
      if (x.t <= i.end_s + 1e-9) last = &x;
    }
    ASSERT_NE(last, nullptr);
    const Pose T_W_E1 = scenario_->robots[0].T_W_M * cell.truth[0].Fk(last->q1);
    const PoseError e = PoseDistance(T_W_E1, s.targets[i.target].T_W_E1);
    EXPECT_LT(e.translation_m, kReachTolerance_m) << "target " << i.target;
    EXPECT_LT(e.rotation_rad, kReachTolerance_rad) << "target " << i.target;
  }
}

// The operator plans targets whose joint values keep operator.joint_limit_margin from the limits
// (MuJoCo only enforces the limits themselves): at rest on every target both arms keep at least
// half of that margin (the rest is the reach tolerance).
TEST_F(ShortRun, ArmsAtRestKeepThePlannedMarginFromTheJointLimits) {
  ASSERT_EQ(result_->status, SimStatus::kOk) << result_->message;
  const Cell cell = BuildCell(*scenario_);
  const double margin = 0.5 * scenario_->op.joint_limit_margin_rad;
  ASSERT_GT(margin, 0.0);
  int checked = 0;
  for (const SessionResult* s : {&result_->calibration, &result_->evaluation}) {
    for (const StationaryInterval& i : s->stationary) {
      const TrajectorySample* last = nullptr;
      for (const TrajectorySample& x : s->trajectory) {
        if (x.t <= i.end_s + 1e-9) last = &x;
      }
      ASSERT_NE(last, nullptr);
      EXPECT_TRUE(WithinLimits(cell.truth[0], last->q1, margin)) << s->name << " target " << i.target;
      EXPECT_TRUE(WithinLimits(cell.truth[1], last->q2, margin)) << s->name << " target " << i.target;
      ++checked;
    }
  }
  EXPECT_GT(checked, 2);
}

TEST_F(ShortRun, LogsHaveTheConfiguredRateAndLatency) {
  ASSERT_EQ(result_->status, SimStatus::kOk) << result_->message;
  for (int r = 0; r < 2; ++r) {
    const std::vector<Packet>& p = result_->calibration.packets[r];
    ASSERT_GT(p.size(), 100u);
    const double rate = (p.size() - 1) / (p.back().sample_time_s - p.front().sample_time_s);
    EXPECT_NEAR(rate, 125.0, 0.5);
    double mean_delay = 0;
    for (const Packet& x : p) mean_delay += x.arrival_s - x.sample_time_s;
    EXPECT_NEAR(mean_delay / p.size(), scenario_->robots[r].sampling.latency_s, 3e-4);
  }
}

// Same scenario and seed: identical logs; another seed: different ones.
TEST_F(ShortRun, Deterministic) {
  ASSERT_EQ(result_->status, SimStatus::kOk) << result_->message;
  const SimulationResult again = Simulate(*scenario_);
  ASSERT_EQ(again.status, SimStatus::kOk);
  for (int r = 0; r < 2; ++r) {
    EXPECT_EQ(RtdeCsv(again.calibration.packets[r]), RtdeCsv(result_->calibration.packets[r]));
    EXPECT_EQ(RtdeCsv(again.evaluation.packets[r]), RtdeCsv(result_->evaluation.packets[r]));
  }
  EXPECT_EQ(TruthJson(again).dump(), TruthJson(*result_).dump());
  Scenario other = *scenario_;
  other.seed += 1;
  const SimulationResult different = Simulate(other);
  EXPECT_NE(RtdeCsv(different.calibration.packets[0]), RtdeCsv(result_->calibration.packets[0]));
}

TEST(Simulate, ClosureBeyondTheBoundIsDivergence) {
  Scenario s = testing::ShortScenario("ideal", 3, 3);
  s.physics.max_closure_error_m = 1e-9;
  const SimulationResult r = Simulate(s);
  EXPECT_EQ(r.status, SimStatus::kDiverged);
  EXPECT_NE(r.message.find("closure error"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("t = "), std::string::npos) << r.message;
}

TEST(Simulate, DeviationsAreDrawnFromTheSeed) {
  const Scenario s = testing::ShortScenario("paper_ur10_pair");
  const DhDeltas a = TrueDeltas(s, 0, 6), b = TrueDeltas(s, 0, 6), c = TrueDeltas(s, 1, 6);
  EXPECT_EQ(a.delta_a, b.delta_a);
  EXPECT_NE(a.delta_a, c.delta_a);
  double sum2 = 0;
  for (double x : a.delta_d) sum2 += x * x;
  EXPECT_LT(std::sqrt(sum2 / 6), 1e-3);
  EXPECT_GT(std::sqrt(sum2 / 6), 3e-5);
  EXPECT_TRUE(TrueDeltas(testing::ShortScenario("ideal"), 0, 6).empty());
}

// The shorthand draws exactly what the four kinds set to its values draw (the stream takes
// theta, a, d, alpha joint by joint, whatever the sigmas), and a kind with sigma 0 stays 0.
TEST(Simulate, DeviationKindsDrawFromOneStream) {
  Scenario s = testing::ShortScenario("kinematic_errors");
  DeviationSpec& d = s.robots[0].deviations;
  const DhDeltas shorthand = TrueDeltas(s, 0, 6);
  d.sigma_theta_rad = d.sigma_alpha_rad = std::vector<double>(6, 1e-3);
  d.sigma_a_m = d.sigma_d_m = std::vector<double>(6, 1e-3);
  const DhDeltas kinds = TrueDeltas(s, 0, 6);
  EXPECT_EQ(kinds.delta_theta, shorthand.delta_theta);
  EXPECT_EQ(kinds.delta_d, shorthand.delta_d);
  d.sigma_a_m.assign(6, 0.0);
  d.sigma_theta_rad[2] = 4e-3;
  const DhDeltas changed = TrueDeltas(s, 0, 6);
  EXPECT_EQ(changed.delta_a, std::vector<double>(6, 0.0));
  EXPECT_EQ(changed.delta_d, shorthand.delta_d);
  EXPECT_DOUBLE_EQ(changed.delta_theta[2], 4 * shorthand.delta_theta[2]);
  EXPECT_EQ(changed.delta_theta[1], shorthand.delta_theta[1]);
}

// What a renderer builds its scene from is what the simulator runs: same text, same true robots.
TEST(Simulate, DescribeCellIsTheCellBuildCellBuilds) {
  const Scenario s = testing::ShortScenario("paper_ur10_pair");
  const CellModels described = DescribeCell(s);
  const Cell built = BuildCell(s);
  EXPECT_EQ(described.mjcf, built.mjcf);
  const Eigen::VectorXd q = built.home.q1;
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(described.true_deltas[i].delta_a, built.true_deltas[i].delta_a);
    EXPECT_TRUE(described.truth[i].Fk(q).matrix().isApprox(built.truth[i].Fk(q).matrix(), 1e-15));
    EXPECT_FALSE(described.truth[i].Fk(q).matrix().isApprox(described.nominal[i].Fk(q).matrix(),
                                                             1e-9));  // deviations applied
  }
  Scenario other = s;
  other.seed += 1;
  EXPECT_NE(DescribeCell(other).mjcf, described.mjcf);  // the deviations follow the seed
}

// The observers kinecal::render uses for --snapshots and --frames.
TEST(Simulate, ObserversSeeEveryStationaryPoseAndFramesAtTheirRate) {
  const Scenario s = testing::ShortScenario("ideal", 3, 2);
  constexpr double kFps = 4.0;
  std::vector<std::pair<std::string, int>> stationary;
  std::map<std::string, int> frames;
  SimulateOptions options;
  options.on_stationary = [&](const SessionState& st) {
    EXPECT_EQ(st.q1->size(), 6);
    EXPECT_EQ(st.q2->size(), 6);
    stationary.emplace_back(*st.session, st.pose);
  };
  options.frame_rate_hz = kFps;
  options.on_frame = [&](const SessionState& st) { ++frames[*st.session]; };
  const SimulationResult r = Simulate(s, options);
  ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
  std::vector<std::pair<std::string, int>> expected;
  for (const StationaryInterval& i : r.calibration.stationary) expected.emplace_back("calibration", i.target);
  for (const StationaryInterval& i : r.evaluation.stationary) expected.emplace_back("evaluation", i.target);
  EXPECT_EQ(stationary, expected);
  // One at the session start, then one every 1 / kFps of simulated time.
  EXPECT_EQ(frames["calibration"], static_cast<int>(r.calibration.sim_time_s * kFps + 1e-9) + 1);
  EXPECT_EQ(frames["evaluation"], static_cast<int>(r.evaluation.sim_time_s * kFps + 1e-9) + 1);
  // Observers do not change the run.
  const SimulationResult plain = Simulate(s);
  EXPECT_EQ(plain.calibration.packets[0].size(), r.calibration.packets[0].size());
  EXPECT_EQ(plain.calibration.trajectory.back().q1, r.calibration.trajectory.back().q1);
}

TEST(Simulate, PlanScenarioSessionPlansWhatSimulateRuns) {
  const Scenario s = testing::ShortScenario("ideal", 3, 2);
  const Cell cell = BuildCell(s);
  const PlanResult plan = PlanScenarioSession(cell, s, "evaluation");
  ASSERT_TRUE(plan.ok) << plan.message;
  const SimulationResult r = Simulate(s);
  ASSERT_EQ(plan.targets.size(), r.evaluation.targets.size());
  for (std::size_t i = 0; i < plan.targets.size(); ++i) {
    EXPECT_EQ(plan.targets[i].q1, r.evaluation.targets[i].q1);
  }
  EXPECT_THROW(PlanScenarioSession(cell, s, "warm-up"), std::invalid_argument);
}

}  // namespace
}  // namespace kinecal::sim
