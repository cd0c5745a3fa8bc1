// End-to-end tests of studies on a short scenario: --jobs independence, failed trials as rows,
// resume after a kill, shards + merge, the error budget, and sweep errors. Each trial is a real
// simulated experiment (a fraction of a second), so the counts are kept small.
#include "kinecal/study/study.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "h5_testing.h"
#include "kinecal/atomic_file.h"
#include "kinecal/base/seed.h"
#include "kinecal/input_error.h"
#include "kinecal/output_lock.h"
#include "study_testing.h"

namespace kinecal::study {
namespace {

namespace fs = std::filesystem;
constexpr int kTrials = 2;

// Two points: the default filter, and one asking for more poses than the script has, so every
// trial of point 1 fails as degenerate.
StudySpec Spec(const std::string& scenario) {
  StudySpec spec;
  spec.scenario_path = scenario;
  spec.trials = kTrials;
  spec.sweeps = {base::ParseSweepArg("pipeline.solve.min_poses=6,50")};
  return spec;
}

StudyOptions Options(const std::string& dir, int jobs) {
  StudyOptions o;
  o.jobs = jobs;
  o.out_dir = dir;
  o.report.plots = false;
  return o;
}

// results.csv without the wall-time columns.
std::string Comparable(const std::string& dir) {
  const std::vector<TrialRow> rows = ReadTrialsCsv(dir + "/results.csv", CsvHeader({"pipeline.solve.min_poses"}), 1);
  std::string out;
  for (const TrialRow& r : rows) out += CsvLineWithoutWallTime(r);
  return out;
}

// A full disk while the study is finished (here: a child process whose files may not grow
// beyond 8 kB, so study.json and trials.csv fit and results.h5 does not) is an OutputError
// naming results.h5 and the reason; results.csv is not left without results.h5, no temporary
// is left, and the study resumes with space without running its trials again.
TEST(Study, AFullDiskWhileFinishingIsAnOutputErrorAndTheStudyResumes) {
  const std::string dir = testing::FreshDir("full");
  const std::string scenario = testing::ShortPaperScenario(dir);
  StudySpec spec;
  spec.scenario_path = scenario;
  spec.trials = 1;
  const int child = testing::InChildWithFileSizeLimit(8192, [&] {
    try {
      RunStudy(spec, Options(dir + "/s", 1));
    } catch (const OutputError& e) {
      const std::string what = e.what();
      return what.rfind(dir + "/s/results.h5: HDF5: ", 0) == 0 &&
                     what.find("failed: File too large") != std::string::npos
                 ? 0
                 : 2;
    }
    return 1;
  });
  EXPECT_EQ(child, 0) << "0: OutputError naming results.h5 with the reason";
  EXPECT_TRUE(fs::exists(dir + "/s/trials.csv"));
  EXPECT_FALSE(fs::exists(dir + "/s/results.h5"));
  EXPECT_FALSE(fs::exists(dir + "/s/results.csv"));
  for (const auto& e : fs::directory_iterator(dir + "/s")) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
  const StudyOutcome resumed = RunStudy(spec, Options(dir + "/s", 1));
  EXPECT_EQ(resumed.run, 0u);
  EXPECT_EQ(resumed.skipped, 1u);
  EXPECT_TRUE(fs::exists(dir + "/s/results.h5"));
  EXPECT_TRUE(fs::exists(dir + "/s/results.csv"));
}

// A home neither robot reaches is the scenario's fault: status bad_scenario (it was error).
TEST(Study, AnUnreachableHomeIsABadScenarioRow) {
  const std::string dir = testing::FreshDir("unreachable");
  StudySpec spec;
  spec.scenario_path = testing::ShortPaperScenario(dir);
  spec.trials = 1;
  spec.sets = {base::ParseSetArg("operator.home.translation_m=[3.7, 0, 0.5]")};
  const StudyOutcome out = RunStudy(spec, Options(dir + "/s", 1));
  ASSERT_EQ(out.finished.rows.size(), 1u);
  EXPECT_EQ(out.finished.rows[0].status, "bad_scenario");
  EXPECT_NE(out.finished.rows[0].message.find("operator.home"), std::string::npos);
}

TEST(Study, SameResultsWithOneAndTwoJobsAndFailedTrialsAreRows) {
  const std::string dir = testing::FreshDir("jobs");
  const std::string scenario = testing::ShortPaperScenario(dir);
  const StudyOutcome one = RunStudy(Spec(scenario), Options(dir + "/j1", 1));
  const StudyOutcome two = RunStudy(Spec(scenario), Options(dir + "/j2", 2));
  EXPECT_EQ(one.run, 4u);
  EXPECT_EQ(two.run, 4u);
  EXPECT_TRUE(one.finished.complete);
  EXPECT_EQ(Comparable(dir + "/j1"), Comparable(dir + "/j2"));
  EXPECT_EQ(ReadFile(dir + "/j1/summary.json"), ReadFile(dir + "/j2/summary.json"));
  const auto h5_one = testing::ReadTrialsH5(dir + "/j1/results.h5", {"sim_wall_s", "trial_wall_s"});
  EXPECT_EQ(h5_one.size(), 2u + 1u + 3u + kNumberColumns);  // point, trial, key, seed/status/message
  EXPECT_EQ(h5_one, testing::ReadTrialsH5(dir + "/j2/results.h5", {"sim_wall_s", "trial_wall_s"}));
  const std::vector<TrialRow>& rows = one.finished.rows;
  ASSERT_EQ(rows.size(), 4u);
  const std::uint64_t seed = PlanStudy(Spec(scenario)).seed;
  for (const TrialRow& r : rows) {
    EXPECT_EQ(r.seed, base::TrialSeed(seed, r.point, r.trial));
    if (r.point == 0) {
      EXPECT_EQ(r.status, "ok") << r.message;
      EXPECT_GT(r.numbers[NumberColumn("err_M_mm")], 0.0);
      EXPECT_GT(r.numbers[NumberColumn("std_x_mm")], 0.0);
    } else {
      EXPECT_EQ(r.status, "degenerate");
      EXPECT_NE(r.message.find("pose"), std::string::npos) << r.message;
      EXPECT_GT(r.numbers[NumberColumn("calib_used")], 0.0);
    }
  }
  // Different seeds give different errors.
  EXPECT_NE(rows[0].numbers[0], rows[1].numbers[0]);
  EXPECT_EQ(one.finished.points[1].failures.at("degenerate"), kTrials);
  for (const char* f : {"study.json", "trials.csv", "results.csv", "results.h5", "summary.json",
                        "report.md", "timing.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/j2/" + f)) << f;
  }
}

TEST(Study, ResumeAfterAKillGivesTheFullDuplicateFreeTable) {
  const std::string dir = testing::FreshDir("resume");
  const std::string scenario = testing::ShortPaperScenario(dir);
  RunStudy(Spec(scenario), Options(dir + "/s", 2));
  const std::string full = Comparable(dir + "/s");
  // Simulate a kill during the third row's write: keep the header, two rows and half a line.
  const std::string csv = ReadFile(dir + "/s/trials.csv");
  std::size_t cut = 0;
  for (int line = 0; line < 3; ++line) cut = csv.find('\n', cut) + 1;
  WriteFileAtomic(dir + "/s/trials.csv", csv.substr(0, cut + (csv.find('\n', cut) - cut) / 2));
  fs::remove(dir + "/s/results.csv");
  const StudyOutcome again = RunStudy(Spec(scenario), Options(dir + "/s", 2));
  EXPECT_EQ(again.skipped, 2u);
  EXPECT_EQ(again.run, 2u);
  EXPECT_EQ(Comparable(dir + "/s"), full);
  const std::string trials = ReadFile(dir + "/s/trials.csv");
  EXPECT_EQ(std::count(trials.begin(), trials.end(), '\n'), 5);  // header + 4 rows
  // Once more: nothing left to do, nothing appended.
  const StudyOutcome done = RunStudy(Spec(scenario), Options(dir + "/s", 2));
  EXPECT_EQ(done.run, 0u);
  EXPECT_EQ(ReadFile(dir + "/s/trials.csv"), trials);
}

TEST(Study, ShardsMergeIntoTheUnshardedStudy) {
  const std::string dir = testing::FreshDir("shards");
  const std::string scenario = testing::ShortPaperScenario(dir);
  RunStudy(Spec(scenario), Options(dir + "/whole", 2));
  for (int i = 0; i < 2; ++i) {
    StudySpec spec = Spec(scenario);
    spec.shard_index = i;
    spec.shard_count = 2;
    const StudyOutcome o = RunStudy(spec, Options(dir + "/shard" + std::to_string(i), 1));
    EXPECT_EQ(o.total, 2u);
  }
  ReportOptions report;
  report.plots = false;
  const FinishedStudy merged = MergeStudies({dir + "/shard1", dir + "/shard0"}, dir + "/merged", report);
  EXPECT_TRUE(merged.complete);
  EXPECT_EQ(Comparable(dir + "/merged"), Comparable(dir + "/whole"));
  EXPECT_EQ(ReadFile(dir + "/merged/summary.json"), ReadFile(dir + "/whole/summary.json"));
  EXPECT_EQ(testing::ReadTrialsH5(dir + "/merged/results.h5", {"sim_wall_s", "trial_wall_s"}),
            testing::ReadTrialsH5(dir + "/whole/results.h5", {"sim_wall_s", "trial_wall_s"}));
  // One shard alone is incomplete; a shard of another study is refused.
  EXPECT_FALSE(MergeStudies({dir + "/shard0"}, dir + "/half", report).complete);
  EXPECT_THROW(MergeStudies({dir + "/shard0", dir + "/shard0"}, dir + "/twice", report), InputError);
  // An input is never the output (it replaced shard 0 by the merged study), however it is
  // spelt.
  const std::string shard0 = ReadFile(dir + "/shard0/trials.csv");
  try {
    MergeStudies({dir + "/shard0", dir + "/shard1"}, dir + "/./shard1/../shard0/", report);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "--out");
    EXPECT_NE(std::string(e.what()).find("is the input study " + dir + "/shard0"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(ReadFile(dir + "/shard0/trials.csv"), shard0);
  EXPECT_FALSE(fs::exists(dir + "/shard0/results.h5.tmp"));
}

// Two processes on one --out both ran every trial and duplicated the rows of trials.csv: the
// second is refused while the first holds the study's lock, naming the holder.
TEST(Study, AStudyFolderAnotherWriterHoldsIsRefused) {
  const std::string dir = testing::FreshDir("locked");
  const std::string scenario = testing::ShortPaperScenario(dir);
  fs::create_directories(dir + "/s");
  {
    const OutputLock other((fs::path(dir) / "s" / kStudyLockFile).string());
    try {
      RunStudy(Spec(scenario), Options(dir + "/s", 1));
      ADD_FAILURE() << "expected InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("held by pid " + std::to_string(::getpid()) + " on host"),
                std::string::npos)
          << e.what();
    }
    EXPECT_FALSE(fs::exists(dir + "/s/trials.csv"));
  }
  StudySpec one = Spec(scenario);
  one.trials = 1;
  one.sweeps.clear();
  EXPECT_EQ(RunStudy(one, Options(dir + "/s", 1)).run, 1u);  // released: runs
  EXPECT_FALSE(fs::exists(fs::path(dir) / "s" / kStudyLockFile));
}

TEST(Study, BudgetRunsEachSourceAloneAndReportsShares) {
  const std::string dir = testing::FreshDir("budget");
  StudySpec spec;
  spec.scenario_path = testing::ShortPaperScenario(dir);
  spec.trials = 1;
  spec.budget = true;
  const StudyOutcome o = RunStudy(spec, Options(dir + "/b", 2));
  EXPECT_EQ(o.total, BudgetPointNames().size());
  const nlohmann::json& b = o.finished.summary.at("budget");
  ASSERT_EQ(b.at("sources").size(), ErrorSources().size());
  EXPECT_FALSE(b.at("sources")[3].at("present").get<bool>());  // the paper has no payload error
  double share = 0;
  for (const auto& s : b.at("sources")) share += s.at("share_mm").get<double>();
  EXPECT_NEAR(share, 1.0, 1e-9);
  EXPECT_NE(ReadFile(dir + "/b/report.md").find("## Error budget"), std::string::npos);
  spec.sweeps = {base::ParseSweepArg("operator.dwell_s=0.6,0.8")};
  EXPECT_THROW(PlanStudy(spec), InputError);
}

TEST(Study, SweepErrorsNameTheKeyBeforeAnyTrial) {
  const std::string dir = testing::FreshDir("sweep_errors");
  StudySpec spec;
  spec.scenario_path = testing::ShortPaperScenario(dir);
  auto error_of = [&](const std::string& sweep) -> std::string {
    spec.sweeps = {base::ParseSweepArg(sweep)};
    try {
      PlanStudy(spec);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  std::string e = error_of("robots.*.sampling.encoder_nosie_rad=1e-5");
  EXPECT_NE(e.find("encoder_nosie_rad"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
  e = error_of("robots.*.sampling.latency_s=0.01,-1");
  EXPECT_NE(e.find("latency_s"), std::string::npos) << e;
  EXPECT_NE(e.find("outside"), std::string::npos) << e;
  e = error_of("method=park-martin,nonsense");
  EXPECT_NE(e.find("nonsense"), std::string::npos) << e;
  e = error_of("pipeline.clustering.radius=0.01");
  EXPECT_NE(e.find("radius"), std::string::npos) << e;
  e = error_of("robots.3.sampling.latency_s=0.01");
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  e = error_of("seed=1,2");
  EXPECT_NE(e.find("cannot be swept"), std::string::npos) << e;
}

TEST(Study, WhatAStudyMayAskForIsBoundedBeforeAnyWork) {
  const std::string dir = testing::FreshDir("study_bounds");
  StudySpec spec;
  spec.scenario_path = testing::ShortPaperScenario(dir);
  auto error_of = [&](const StudySpec& s) -> std::string {
    try {
      PlanStudy(s);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  StudySpec many = spec;
  many.trials = kMaxTrialsPerPoint + 1;
  std::string e = error_of(many);
  EXPECT_NE(e.find("at most " + std::to_string(kMaxTrialsPerPoint)), std::string::npos) << e;
  // 100^5 points: refused by counting, not by planning 10^10 scenarios.
  StudySpec grid = spec;
  std::vector<std::string> values;
  for (int i = 0; i < 100; ++i) values.push_back(std::to_string(0.5 + 0.001 * i));
  for (const char* key : {"operator.dwell_s", "operator.hold_s", "robots.*.sampling.latency_s",
                          "robots.*.sampling.encoder_noise_rad", "robots.*.sampling.latency_jitter_s"}) {
    grid.sweeps.push_back({key, values});
  }
  e = error_of(grid);
  EXPECT_NE(e.find("at most " + std::to_string(kMaxSweepPoints) + " sweep points"), std::string::npos) << e;
  StudySpec total = spec;
  total.sweeps = {{"operator.dwell_s", std::vector<std::string>(100, "0.9")}};
  total.trials = static_cast<int>(kMaxStudyTrials / 100) + 1;
  e = error_of(total);
  EXPECT_NE(e.find("trials in a study"), std::string::npos) << e;
  EXPECT_FALSE(std::filesystem::exists(dir + "/trials.csv"));
}

TEST(Study, AnotherStudyInTheSameDirectoryIsRefused) {
  const std::string dir = testing::FreshDir("other_study");
  const std::string scenario = testing::ShortPaperScenario(dir);
  fs::create_directories(dir + "/s");
  WriteFileAtomic(dir + "/s/study.json", StudyJson(PlanStudy(Spec(scenario))).dump(2));
  StudySpec other = Spec(scenario);
  other.trials = 3;
  EXPECT_THROW(RunStudy(other, Options(dir + "/s", 1)), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir + "/s/trials.csv"));
}

}  // namespace
}  // namespace kinecal::study
