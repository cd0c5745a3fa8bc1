// End-to-end tests of `kinecal montecarlo` and `kinecal merge`: exit codes of --compare, bad
// sweep keys, the printed summary.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_testing.h"
#include "kinecal/atomic_file.h"
#include "../study/study_testing.h"

namespace kinecal::testing {
namespace {

TEST(CliMontecarlo, CompareExitsZeroWhenEqualAndFiveWhenWorse) {
  const std::string dir = FreshDir("cli_compare");
  const std::string scenario = ShortPaperScenario(dir);
  const std::string base = "montecarlo " + scenario + " --trials 2 --jobs 2 --no-plots --out " + dir + "/s";
  RunResult r = RunCli(base + " --write-baseline " + dir + "/baseline.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("point 0: 2/2 ok"), std::string::npos) << r.output;
  // The same study against its own baseline (resumed: no trial runs again).
  r = RunCli(base + " --compare " + dir + "/baseline.json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("0 trials run"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("0 of "), std::string::npos) << r.output;
  // A baseline ten times better: the study is worse, exit 5.
  nlohmann::json b = nlohmann::json::parse(ReadFile(dir + "/baseline.json"));
  for (auto& p : b["points"]) {
    for (auto& [name, q] : p["errors"].items()) {
      for (const char* k : {"median", "p90", "p99"}) q[k] = q[k].get<double>() * 0.1;
    }
  }
  WriteFileAtomic(dir + "/better.json", b.dump(2));
  r = RunCli(base + " --compare " + dir + "/better.json");
  EXPECT_EQ(r.exit_code, 5) << r.output;
  EXPECT_NE(r.output.find("WORSE"), std::string::npos) << r.output;
  // A baseline of another study is bad input.
  r = RunCli("montecarlo " + scenario + " --trials 3 --no-plots --out " + dir + "/other --compare " +
             dir + "/baseline.json --shard 0/3");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

// Trials whose pipeline dropped rests (a minimum dwell longer than the script's rests) warn:
// on stderr, in summary.json and report.md, and again when the study is resumed from its table.
TEST(CliMontecarlo, TrialsThatDroppedDataWarn) {
  const std::string dir = FreshDir("cli_warn");
  const std::string scenario = ShortPaperScenario(dir);
  const std::string run = "montecarlo " + scenario +
                          " --trials 2 --jobs 2 --no-plots --set pipeline.stationary.min_dwell_s=1.0"
                          " --out " + dir + "/s";
  for (int pass = 0; pass < 2; ++pass) {
    SCOPED_TRACE(pass);
    const RunResult r = RunCli(run);
    EXPECT_NE(r.output.find("kinecal montecarlo: warning: point 0: 2 of 2 trials dropped data: "
                            "calibration session: "),
              std::string::npos)
        << r.output;
    const nlohmann::json summary = nlohmann::json::parse(ReadFile(dir + "/s/summary.json"));
    EXPECT_EQ(summary["points"][0]["warnings"]["trials"], 2) << summary.dump(2);
    EXPECT_NE(summary["points"][0]["warnings"]["first"].get<std::string>().find(
                  "stationary.min_dwell_s = 1 s"),
              std::string::npos);
    EXPECT_NE(ReadFile(dir + "/s/report.md").find("## Warnings"), std::string::npos);
  }
}

TEST(CliMontecarlo, BadSweepKeyIsExitTwoNamingTheKey) {
  const std::string dir = FreshDir("cli_badkey");
  const std::string scenario = ShortPaperScenario(dir);
  RunResult r = RunCli("montecarlo " + scenario + " --trials 1 --out " + dir + "/s --sweep operator.dwel_s=0.5,0.6");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("operator.dwel_s"), std::string::npos) << r.output;
  r = RunCli("montecarlo " + scenario + " --trials 1 --out " + dir + "/s --sweep operator.dwell_s");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = RunCli("montecarlo " + scenario + " --trials 1 --out " + dir + "/s --shard 2/2");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = RunCli("merge " + dir + "/nothing --out " + dir + "/m");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = RunCli("montecarlo " + scenario + " --trials 1 --jobs -2 --out " + dir + "/j");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--jobs"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/j"));
}

// Output that cannot be written is exit 1 naming the path and the reason (a full disk while the
// study is finished: study_test.cc; the MPI runtime of montecarlo cannot start under a small
// file size limit, so it is not tested through the CLI).
TEST(CliMontecarlo, AnOutputFolderThatCannotBeMadeIsExit1) {
  const std::string dir = FreshDir("cli_out_file");
  const std::string scenario = ShortPaperScenario(dir);
  const RunResult r = RunCli("montecarlo " + scenario + " --trials 1 --no-plots --out " + scenario);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(scenario + ": cannot create directory: Not a directory"),
            std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace kinecal::testing
