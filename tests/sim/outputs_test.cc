#include "kinecal/sim/outputs.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "kinecal/atomic_file.h"
#include "sim_testing.h"

namespace kinecal::sim {
namespace {

std::string TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("kinecal_outputs_test_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

const char* const kFiles[] = {"calib_robot1.csv", "calib_robot2.csv", "eval_robot1.csv",
                              "eval_robot2.csv", "truth.json", "true_joints_calib.csv",
                              "true_joints_eval.csv", "scenario.yaml", "scene.xml"};

TEST(Outputs, WritesEveryFileByteIdenticallyForTheSameSeed) {
  const Scenario s = testing::ShortScenario("ideal", 3, 3);
  const SimulationResult a = Simulate(s);
  ASSERT_EQ(a.status, SimStatus::kOk) << a.message;
  const std::string dir_a = TempDir("a"), dir_b = TempDir("b");
  WriteSimulationOutputs(a, dir_a);
  WriteSimulationOutputs(Simulate(s), dir_b);
  for (const char* f : kFiles) {
    SCOPED_TRACE(f);
    const std::string content = ReadFile(dir_a + "/" + f);
    EXPECT_FALSE(content.empty());
    EXPECT_EQ(content, ReadFile(dir_b + "/" + f));
  }
  const nlohmann::json truth = nlohmann::json::parse(ReadFile(dir_a + "/truth.json"));
  const Pose T_M1_M2 = s.robots[0].T_W_M.inverse() * s.robots[1].T_W_M;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      EXPECT_DOUBLE_EQ(truth["T_M1_M2"][i][j].get<double>(), T_M1_M2.matrix()(i, j));
    }
  }
  EXPECT_EQ(truth["stationary_intervals"]["calibration"].size(), 3u);
  EXPECT_TRUE(truth["dh_deviations"]["robot1"].is_null());
  // The resolved scenario repeats the run.
  const Scenario again = LoadScenario(dir_a + "/scenario.yaml");
  EXPECT_EQ(again.seed, s.seed);
  EXPECT_EQ(again.op.calibration.poses, 3);
  std::filesystem::remove_all(dir_a);
  std::filesystem::remove_all(dir_b);
}

}  // namespace
}  // namespace kinecal::sim
