// End-to-end tests of `kinecal run`: simulate + calibrate + compare, exit codes, report.json.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "sim_cli_testing.h"

namespace kinecal::testing {
namespace {

TEST(CliRun, IdealWritesReportWithTruthEstimateAndError) {
  const std::string out = Tmp("cli_run_ideal");
  const RunResult r = RunCli("run " + ShortScenarioFile("ideal", 8, 6) + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("paper"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("true error / spread"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\nsolver: "), std::string::npos) << r.output;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out + "/report.json"));
  for (const char* key : {"truth", "estimate", "error", "evaluation", "pipeline", "sim"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_LT(j["error"]["T_M1_M2"]["translation_mm"].get<double>(), 0.01);
  EXPECT_TRUE(Exists(out + "/calib_robot1.csv"));
  EXPECT_TRUE(Exists(out + "/truth.json"));
}

TEST(CliRun, DegenerateScriptIsExit3WithTheReason) {
  const std::string out = Tmp("cli_run_degenerate");
  const RunResult r = RunCli("run " + ShortScenarioFile("degenerate_planar", 8, 4) + " --out " + out);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("one axis"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(": degenerate (data rejected: all rotations are about one axis"),
            std::string::npos)
      << r.output;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out + "/report.json"));
  EXPECT_EQ(j["status"].get<std::string>(), "degenerate");
}

// Output that cannot be written is exit 1 (it was 2, bad input) naming the path and the reason.
TEST(CliRun, OutputThatCannotBeWrittenIsExit1WithThePathAndTheReason) {
  const std::string scenario = ShortScenarioFile("ideal", 8, 6);
  const std::string file = Tmp("cli_run_out_file");
  WriteFileAtomic(file, "x");
  RunResult r = RunCli("run " + scenario + " --out " + file);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(file + ": cannot create directory: Not a directory"), std::string::npos)
      << r.output;
  const std::string out = Tmp("cli_run_full");
  std::filesystem::remove_all(out);
  r = RunCliWithFileSizeLimit("run " + scenario + " --out " + out, 4096);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(": cannot write: File too large"), std::string::npos) << r.output;
  EXPECT_FALSE(Exists(out + "/report.json"));
  EXPECT_FALSE(Exists(out + "/calib_robot1.csv"));
}

}  // namespace
}  // namespace kinecal::testing
