// End-to-end tests of `kinecal advise`: the advice on stdout and in JSON, exit codes.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_testing.h"
#include "kinecal_testing.h"
#include "synthetic_cell.h"
#include "synthetic_session.h"

namespace kinecal {
namespace {

std::string Ur10Urdf() { return testing::SourcePath("models/ur10/ur10.urdf"); }

// A synthetic recorded session of `poses` poses written as two RTDE logs; returns the
// --robot1/2 --log1/2 arguments.
std::string SessionArgs(int poses, const std::string& stem) {
  const RobotModel ur10 = RobotModel::FromUrdfFile(Ur10Urdf());
  testing::SessionSpec spec;
  spec.distinct_poses = poses;
  spec.returns = 0;
  spec.seed = 41;
  const testing::SyntheticSession s =
      testing::MakeSession(ur10, ur10, {testing::TrueT_M1_M2(), testing::TrueT_E1_E2()}, spec);
  std::ofstream(testing::Tmp(stem + "1.txt")) << testing::ToRtdeText(s.log1);
  std::ofstream(testing::Tmp(stem + "2.txt")) << testing::ToRtdeText(s.log2);
  return " --robot1 " + Ur10Urdf() + " --robot2 " + Ur10Urdf() + " --log1 " +
         testing::Tmp(stem + "1.txt") + " --log2 " + testing::Tmp(stem + "2.txt");
}

TEST(CliAdviseTest, SaysWhereToGoNextInWordsJointsAndJson) {
  const std::string out = testing::Tmp("advice.json");
  std::remove(out.c_str());
  const testing::RunResult r =
      testing::RunCli("advise" + SessionArgs(6, "advise") + " --candidates 60 --target-mm 0.005 --target-deg 0.0005 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("next pose (best of"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("robot 1 joints [deg]"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("not yet"), std::string::npos) << r.output;
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["ok"], true);
  EXPECT_EQ(j["poses"], 6);
  EXPECT_EQ(j["model"], "rigid");
  EXPECT_EQ(j["q1_deg"].size(), 6u);
  EXPECT_EQ(j["q2_deg"].size(), 6u);
  EXPECT_FALSE(j["instruction"].get<std::string>().empty());
  EXPECT_LT(j["after"]["T_M1_M2_mm"].get<double>(), j["before"]["T_M1_M2_mm"].get<double>());
  EXPECT_EQ(j["candidates"]["drawn"], 60);
  // The same seed gives the same advice.
  const std::string again = testing::Tmp("advice2.json");
  ASSERT_EQ(testing::RunCli("advise" + SessionArgs(6, "advise") + " --candidates 60 --target-mm 0.005 --target-deg 0.0005 --out " + again).exit_code, 0);
  std::ifstream in2(again);
  EXPECT_EQ(nlohmann::json::parse(in2), j);
}

TEST(CliAdviseTest, TooFewPosesIsExit3AndBadInputExit2) {
  const std::string out = testing::Tmp("advice_few.json");
  std::remove(out.c_str());
  const testing::RunResult few = testing::RunCli("advise" + SessionArgs(2, "few") + " --out " + out);
  EXPECT_EQ(few.exit_code, 3) << few.output;
  EXPECT_NE(few.output.find("do not give a calibration to advise from"), std::string::npos) << few.output;
  EXPECT_FALSE(testing::Exists(out));
  const testing::RunResult bad =
      testing::RunCli("advise" + SessionArgs(6, "bad") + " --model stiff --out " + out);
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--model"), std::string::npos) << bad.output;
  EXPECT_EQ(testing::RunCli("advise" + SessionArgs(6, "bad") + " --target-mm -1").exit_code, 2);
  EXPECT_FALSE(testing::Exists(out));
}

}  // namespace
}  // namespace kinecal
