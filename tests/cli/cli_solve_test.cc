// End-to-end tests of `kinecal solve` and `kinecal fk`: exit codes, outputs, messages.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "kinecal/pose_pairs_io.h"
#include "cli_testing.h"
#include "kinecal_testing.h"
#include "synthetic_cell.h"

namespace kinecal {
namespace {

using testing::Exists;
using testing::RunCli;
using testing::RunResult;
using testing::Tmp;

// Writes consistent pose pairs of two UR-10s (12 samples, seed 5) to Tmp(name); returns the path.
std::string WriteSyntheticPairs(const std::string& name) {
  const RobotModel model = RobotModel::FromUrdfFile(testing::SourcePath("models/ur10/ur10.urdf"));
  const auto samples = testing::MakeCoupledSamples(model, model, testing::TrueT_M1_M2(),
                                                   testing::TrueT_E1_E2(), 12, 5);
  std::ofstream(Tmp(name)) << FormatPosePairsCsv(testing::PairsFromSamples(model, model, samples, 0, 1));
  return Tmp(name);
}

// Consistent pairs rotating about one axis only: degenerate data.
std::vector<PosePair> PlanarPairs() {
  std::vector<PosePair> pairs;
  for (int i = 0; i < 6; ++i) {
    const Pose T(Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                 Eigen::Vector3d(0.5, 0.1 * i, 0.2));
    pairs.push_back({T, testing::TrueT_M1_M2().inverse() * T * testing::TrueT_E1_E2()});
  }
  return pairs;
}

TEST(CliSolveTest, SolvesSyntheticPairsAndWritesJson) {
  const std::string csv = WriteSyntheticPairs("pairs.csv"), out = Tmp("result.json");
  std::remove(out.c_str());
  const RunResult r = RunCli("solve " + csv + " --method park-martin --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("<origin xyz="), std::string::npos);
  EXPECT_NE(r.output.find("\nsolver: park-martin: closed-form, iterations 0, initial cost "),
            std::string::npos)
      << r.output;
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["method"], "park-martin");
  EXPECT_EQ(j["status"], "ok");
  Eigen::Matrix4d M;
  for (int i = 0; i < 4; ++i) for (int k = 0; k < 4; ++k) M(i, k) = j["T_M1_M2"][i][k];
  EXPECT_TRUE(testing::PoseNear(Pose::FromMatrix(M), testing::TrueT_M1_M2(), 1e-9, 1e-9));
  EXPECT_TRUE(j["residuals"].contains("translation_rms_mm"));
}

// --ros without URDFs: the frames are the pairs' own, named by --ros-link, T_M1_M2 as solved;
// a degenerate solve writes no ROS file; a name that needs quoting is exit 2.
TEST(CliSolveTest, RosOutputNamesThePairsFramesAndIsWrittenOnlyWhenOk) {
  const std::string csv = WriteSyntheticPairs("ros_pairs.csv"), out = Tmp("ros_result.json");
  const std::string ros = Tmp("ros.txt");
  std::remove(ros.c_str());
  RunResult r = RunCli("solve " + csv + " --out " + out + " --ros " + ros);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(ros);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(r.output.find(text), std::string::npos) << r.output;
  EXPECT_NE(text.find(" --frame-id robot1/base --child-frame-id robot2/base\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find("no URDF"), std::string::npos) << text;
  std::ifstream json_in(out);
  const nlohmann::json j = nlohmann::json::parse(json_in);
  Eigen::Matrix4d M;
  for (int i = 0; i < 4; ++i) for (int k = 0; k < 4; ++k) M(i, k) = j["T_M1_M2"][i][k];
  EXPECT_TRUE(testing::PoseNear(testing::PoseFromStaticTransformCommand(text), Pose::FromMatrix(M),
                                1e-9, 1e-9))
      << text;
  r = RunCli("solve " + csv + " --ros-link base_link --ros-prefix1 left/ --ros-prefix2 right/");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(" --frame-id left/base_link --child-frame-id right/base_link\n"),
            std::string::npos)
      << r.output;
  std::remove(ros.c_str());
  r = RunCli("solve " + csv + " --ros " + ros + " --ros-link 'base link'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--ros-link: 'base link': 1 to 256 of the letters"), std::string::npos)
      << r.output;
  EXPECT_FALSE(Exists(ros));

  std::ofstream(Tmp("ros_planar.csv")) << FormatPosePairsCsv(PlanarPairs());
  r = RunCli("solve " + Tmp("ros_planar.csv") + " --ros " + ros);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find(ros + " not written: the solve is not ok"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("static_transform_publisher"), std::string::npos) << r.output;
  EXPECT_FALSE(Exists(ros));
}

TEST(CliSolveTest, BadInputExitsTwoWithFileLineAndNoOutput) {
  const std::string csv = Tmp("bad.csv"), out = Tmp("bad.json");
  std::ofstream(csv) << "x1,y1,z1,qx1,qy1,qz1,qw1,x2,y2,z2,qx2,qy2,qz2,qw2\n0,0,0,0,0,0,1,0,0,0,0,0,0,x\n";
  std::remove(out.c_str());
  const RunResult r = RunCli("solve " + csv + " --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(csv + ":2:"), std::string::npos) << r.output;
  EXPECT_FALSE(Exists(out));
  EXPECT_EQ(RunCli("solve /no/such/file.csv").exit_code, 2);
  EXPECT_EQ(RunCli("solve " + csv + " --method nope").exit_code, 2);
}

// Output that cannot be written is exit 1 naming the path and the system's reason; nothing is
// left under the output's name.
TEST(CliSolveTest, OutputThatCannotBeWrittenIsExitOneWithThePathAndTheReason) {
  const std::string csv = WriteSyntheticPairs("pairs_out.csv");
  const std::string missing = Tmp("no_such_dir") + "/result.json";
  RunResult r = RunCli("solve " + csv + " --out " + missing);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(missing + ": cannot write: No such file or directory"), std::string::npos)
      << r.output;
  const std::string full = Tmp("full_result.json");
  std::remove(full.c_str());
  r = testing::RunCliWithFileSizeLimit("solve " + csv + " --out " + full, 100);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(full + ": cannot write: File too large"), std::string::npos) << r.output;
  EXPECT_FALSE(Exists(full));
}

// (main.cc) The version is CMake's project version, not a copy of it.
TEST(CliSolveTest, VersionIsTheProjectVersion) {
  const RunResult r = RunCli("--version");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, std::string("kinecal ") + KINECAL_VERSION + "\n");
}

// (main.cc) An unknown subcommand said only "A subcommand is required".
TEST(CliSolveTest, AnUnknownSubcommandIsNamedWithTheKnownOnes) {
  const RunResult r = RunCli("slove pairs.csv");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("kinecal: unknown subcommand 'slove'; one of: solve, fk, calibrate"),
            std::string::npos)
      << r.output;
}

TEST(CliSolveTest, DegenerateDataExitsThreeWithReason) {
  const std::string csv = Tmp("planar.csv");
  std::ofstream(csv) << FormatPosePairsCsv(PlanarPairs());
  const RunResult r = RunCli("solve " + csv);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("one axis"), std::string::npos) << r.output;
}

TEST(CliFkTest, JsonPoseMatchesLibrary) {
  const RunResult r =
      RunCli("fk --urdf " + testing::SourcePath("models/ur10/ur10.urdf") + " --joints 0.1,-1,1,0.2,0.3,0.4 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  const RobotModel model = RobotModel::FromUrdfFile(testing::SourcePath("models/ur10/ur10.urdf"));
  Eigen::VectorXd q(6);
  q << 0.1, -1, 1, 0.2, 0.3, 0.4;
  const Eigen::Matrix4d expect = model.Fk(q).matrix();
  for (int i = 0; i < 4; ++i) for (int k = 0; k < 4; ++k) EXPECT_NEAR(j["pose"][i][k].get<double>(), expect(i, k), 1e-12);
  EXPECT_EQ(RunCli("fk --urdf " + testing::SourcePath("models/ur10/ur10.urdf") + " --joints 1,2").exit_code, 2);
  EXPECT_EQ(RunCli("fk --urdf /none.urdf --joints 1,2,3,4,5,6").exit_code, 2);
}

}  // namespace
}  // namespace kinecal
