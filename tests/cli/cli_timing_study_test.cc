// End-to-end tests of `kinecal timing-study`: the clock-alignment study's table, JSON and errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../study/study_testing.h"
#include "sim_cli_testing.h"

namespace kinecal::testing {
namespace {

TEST(CliTimingStudy, PrintsTheTableAndWritesTheRuns) {
  const std::string dir = FreshDir("cli_timing");
  const std::string scenario = ShortPaperScenario(dir);
  const std::string json = dir + "/timing.json";
  const RunResult r = RunCli("timing-study " + scenario +
                             " --seeds 1 --skews-ms 8,40 --json " + json);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("controller timestamps, 1 seeds per skew"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("|err| median"), std::string::npos) << r.output;
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j["runs"].size(), 2u);
  for (const auto& run : j["runs"]) {
    EXPECT_EQ(run["status"], "ok");
    EXPECT_LT(std::abs(run["error_ms"].get<double>()), 1.0) << run.dump();
  }
}

TEST(CliTimingStudy, BadOptionsExitTwo) {
  const std::string scenario = SourcePath("scenarios/ideal.yaml");
  EXPECT_EQ(RunCli("timing-study " + scenario + " --clock sundial").exit_code, 2);
  EXPECT_EQ(RunCli("timing-study " + scenario + " --seeds 0").exit_code, 2);
  EXPECT_EQ(RunCli("timing-study " + scenario + " --skews-ms 8,x").exit_code, 2);
  EXPECT_EQ(RunCli("timing-study " + scenario + " --skews-ms 8,nan").exit_code, 2);
  EXPECT_EQ(RunCli("timing-study " + scenario + " --drift-ppm nan").exit_code, 2);
  for (const char* misgiven : {"nan", "inf", "1e9", "-500", "8ms"}) {
    const RunResult r = RunCli("timing-study " + scenario + " --misgiven-ms " + misgiven);
    EXPECT_EQ(r.exit_code, 2) << misgiven << ": " << r.output;
    EXPECT_NE(r.output.find("--misgiven-ms"), std::string::npos) << r.output;
  }
  const RunResult missing = RunCli("timing-study " + SourcePath("scenarios/none.yaml"));
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
}

}  // namespace
}  // namespace kinecal::testing
