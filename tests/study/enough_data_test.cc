#include "kinecal/study/enough_data.h"

#include <gtest/gtest.h>

#include "kinecal/input_error.h"
#include "kinecal/sim/scenario.h"
#include "kinecal_testing.h"

namespace kinecal::study {
namespace {

using kinecal::testing::SourcePath;

sim::Scenario Ideal() { return sim::LoadScenario(SourcePath("scenarios/ideal.yaml")); }

EnoughDataOptions Small() {
  EnoughDataOptions o;
  o.seeds = 2;
  o.max_poses = 8;
  o.paper_poses = 6;
  o.advised_candidates = 8;
  // Reachable within 8 poses in the ideal cell (noise only).
  o.target = {0.05, 0.005};
  return o;
}

TEST(EnoughDataStudy, StopsAtTheFirstPoseCountThatMeetsTheTargetAndReportsTheTruth) {
  const EnoughDataReport r = RunEnoughDataStudy(Ideal(), Small());
  ASSERT_EQ(r.runs.size(), 4u);
  for (const EnoughDataRun& run : r.runs) {
    SCOPED_TRACE(run.strategy + " seed " + std::to_string(run.seed));
    ASSERT_EQ(run.status, "ok");
    EXPECT_GE(run.poses, 7);
    ASSERT_EQ(run.ratio.size(), static_cast<std::size_t>(run.poses));
    ASSERT_GT(run.poses_needed, 2) << "needs at least three poses to solve";
    // The first count at or below 1, and none before it.
    EXPECT_LE(run.ratio[run.poses_needed - 1], 1.0);
    for (int k = 0; k + 1 < run.poses_needed; ++k) EXPECT_GT(run.ratio[k], 1.0) << k;
    EXPECT_GT(run.session_s, 0);
    EXPECT_GT(run.true_mm, 0);
    EXPECT_EQ(run.covered, run.true_mm <= 0.05 && run.true_deg <= 0.005);
  }
  // Paired runs share a seed (the same world), random first.
  EXPECT_EQ(r.runs[0].seed, r.runs[1].seed);
  EXPECT_EQ(r.runs[0].strategy, "random");
  EXPECT_EQ(r.runs[1].strategy, "advised");
  ASSERT_EQ(r.summary.size(), 2u);
  EXPECT_EQ(r.summary[0].runs, 2);
  EXPECT_NE(DescribeEnoughData(r).find("advised / random median poses"), std::string::npos);
}

TEST(EnoughDataStudy, ResultsDoNotDependOnTheThreadCount) {
  EnoughDataOptions one = Small(), two = Small();
  one.seeds = two.seeds = 1;
  one.jobs = 1;
  two.jobs = 2;
  EXPECT_EQ(ToJson(RunEnoughDataStudy(Ideal(), one)).dump(), ToJson(RunEnoughDataStudy(Ideal(), two)).dump());
}

TEST(EnoughDataStudy, ExplicitTargetsAreRefusedNamingTheField) {
  sim::Scenario s = Ideal();
  s.op.calibration.targets = {s.op.T_W_E1_home};
  try {
    RunEnoughDataStudy(s, Small());
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "operator.calibration.targets");
  }
}

}  // namespace
}  // namespace kinecal::study
