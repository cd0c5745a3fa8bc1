// End-to-end tests of `kinecal simulate`: exit codes, output files, messages.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "kinecal/atomic_file.h"
#include "kinecal_testing.h"

namespace kinecal {
namespace {

struct CliRun {
  int exit_code;
  std::string output;  // stdout and stderr
};

CliRun RunKinecal(const std::string& args) {
  const std::string cmd = std::string(KINECAL_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

// ideal.yaml, shortened (3 + 3 poses, short moves), written where the test can see it.
std::string ShortIdeal(const std::string& name, const std::string& extra = "") {
  std::string text = ReadFile(testing::SourcePath("scenarios/ideal.yaml"));
  const std::string models = testing::SourcePath("models");
  for (int i = 0; i < 3; ++i) text = Replace(text, "../models", models);
  text = Replace(text, "calibration: 37", "calibration: 3");
  text = Replace(text, "evaluation: 21", "evaluation: 3");
  text = Replace(text, "move_s: 1.2", "move_s: 0.6");
  text = Replace(text, "dwell_s: 0.8", "dwell_s: 0.4");
  const std::string path = ::testing::TempDir() + "/" + name;
  WriteFileAtomic(path, text + extra);
  return path;
}

TEST(CliSimulate, WritesLogsAndTruthIdenticallyForTheSameSeed) {
  const std::string scenario = ShortIdeal("cli_sim_short.yaml");
  const std::string a = ::testing::TempDir() + "/cli_sim_a", b = ::testing::TempDir() + "/cli_sim_b";
  const CliRun ra = RunKinecal("simulate " + scenario + " --out " + a + " --seed 9");
  ASSERT_EQ(ra.exit_code, 0) << ra.output;
  EXPECT_NE(ra.output.find("closure"), std::string::npos) << ra.output;
  const CliRun rb = RunKinecal("simulate " + scenario + " --out " + b + " --seed 9");
  ASSERT_EQ(rb.exit_code, 0) << rb.output;
  for (const char* f : {"calib_robot1.csv", "calib_robot2.csv", "eval_robot1.csv",
                        "eval_robot2.csv", "truth.json", "scenario.yaml"}) {
    SCOPED_TRACE(f);
    EXPECT_EQ(ReadFile(a + "/" + f), ReadFile(b + "/" + f));
  }
  const nlohmann::json truth = nlohmann::json::parse(ReadFile(a + "/truth.json"));
  EXPECT_EQ(truth["seed"].get<int>(), 9);
  EXPECT_EQ(ReadFile(a + "/calib_robot1.csv").rfind("timestamp ", 0), 0u);
  // The resolved scenario repeats the run without --seed.
  const std::string c = ::testing::TempDir() + "/cli_sim_c";
  const CliRun rc = RunKinecal("simulate " + a + "/scenario.yaml --out " + c);
  ASSERT_EQ(rc.exit_code, 0) << rc.output;
  EXPECT_EQ(ReadFile(a + "/calib_robot2.csv"), ReadFile(c + "/calib_robot2.csv"));
}

TEST(CliSimulate, BadScenarioIsExit2WithFileAndLine) {
  const std::string path = ::testing::TempDir() + "/cli_sim_bad.yaml";
  WriteFileAtomic(path, Replace(ReadFile(ShortIdeal("cli_sim_tmp.yaml")), "rate_hz: 125}", "rate_hz: -5}"));
  const std::string out = ::testing::TempDir() + "/cli_sim_bad_out";
  const CliRun r = RunKinecal("simulate " + path + " --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(path + ":"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("robots[0].sampling.rate_hz"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliSimulate, DivergenceIsExit4WithWhatAndWhen) {
  const std::string path = ShortIdeal("cli_sim_diverge.yaml", "physics: {max_closure_error_mm: 1.0e-6}\n");
  const CliRun r = RunKinecal("simulate " + path + " --out " + ::testing::TempDir() + "/cli_sim_div");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("closure error"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("t = "), std::string::npos) << r.output;
}

}  // namespace
}  // namespace kinecal
