// End-to-end tests of `kinecal calibrate`: exit codes, output files, stdout and stderr.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>
#include <nlohmann/json.hpp>

#include "cli_testing.h"
#include "kinecal/log_merge.h"
#include "kinecal_testing.h"
#include "synthetic_cell.h"
#include "synthetic_session.h"

namespace kinecal {
namespace {

constexpr std::uint64_t kCalibrationSeed = 31;
constexpr std::uint64_t kEvaluationSeed = 32;
constexpr double kNoise = 2e-5;

std::string Ur10Urdf() { return testing::SourcePath("models/ur10/ur10.urdf"); }

testing::SyntheticSession Session(std::uint64_t seed, testing::SessionSpec spec = {}) {
  const RobotModel ur10 = RobotModel::FromUrdfFile(Ur10Urdf());
  spec.noise_rad = kNoise;
  spec.seed = seed;
  return testing::MakeSession(ur10, ur10, {testing::TrueT_M1_M2(), testing::TrueT_E1_E2()}, spec);
}

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// Writes a session as two RTDE logs (robot 1 space-, robot 2 comma-separated); returns the
// command-line arguments naming them.
std::string WriteRtdePair(const testing::SyntheticSession& s, const std::string& stem,
                          const std::string& flag_prefix) {
  Write(testing::Tmp(stem + "1.txt"), testing::ToRtdeText(s.log1));
  Write(testing::Tmp(stem + "2.csv"), testing::ToRtdeText(s.log2, true));
  return " --" + flag_prefix + "log1 " + testing::Tmp(stem + "1.txt") + " --" + flag_prefix + "log2 " +
         testing::Tmp(stem + "2.csv");
}

std::string Robots() { return " --robot1 " + Ur10Urdf() + " --robot2 " + Ur10Urdf(); }

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

Pose PoseOf(const nlohmann::json& rows) {
  Eigen::Matrix4d M;
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 4; ++k) M(i, k) = rows[i][k];
  }
  return Pose::FromMatrix(M);
}

TEST(CliCalibrateTest, TwoLogsWithEvaluationWriteTheResultAndTable1) {
  const std::string out = testing::Tmp("calibrate.json");
  std::remove(out.c_str());
  const std::string logs = WriteRtdePair(Session(kCalibrationSeed), "calib", "") +
                           WriteRtdePair(Session(kEvaluationSeed), "eval", "eval-");
  const testing::RunResult r = testing::RunCli("calibrate" + Robots() + logs + " --method park-martin --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("Table 1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("stationary"), std::string::npos) << r.output;
  const nlohmann::json j = ReadJson(out);
  for (const char* key :
       {"method", "status", "message", "T_M1_M2", "T_E1_E2", "residuals", "pipeline", "evaluation"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["method"], "park-martin");
  EXPECT_EQ(j["status"], "ok");
  EXPECT_TRUE(testing::PoseNear(PoseOf(j["T_M1_M2"]), testing::TrueT_M1_M2(), 1e-4, 5e-5));
  EXPECT_TRUE(testing::PoseNear(PoseOf(j["T_E1_E2"]), testing::TrueT_E1_E2(), 1e-4, 5e-5));
  EXPECT_EQ(j["pipeline"]["used"], testing::SessionSpec().distinct_poses);
  const nlohmann::json& e = j["evaluation"];
  EXPECT_EQ(e["samples"], testing::SessionSpec().distinct_poses);
  for (const char* part : {"mean", "std"}) {
    for (const char* key : {"x_mm", "y_mm", "z_mm", "rx_deg", "ry_deg", "rz_deg"}) {
      EXPECT_TRUE(e[part].contains(key)) << part << "." << key;
    }
  }
  EXPECT_NEAR(e["mean"]["z_mm"].get<double>(), 25.82, 0.05);
  EXPECT_NEAR(std::abs(e["mean"]["rx_deg"].get<double>()), 179.95, 0.005);
  EXPECT_LT(e["std"]["rx_deg"].get<double>(), 0.005);
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// --ros: robot 2's base_link in robot 1's base_link, composed through the URDF's half turn
// between base_link and base (the chain's root, where T_M1_M2 is); with --root base_link the
// chains start there and nothing is composed.
TEST(CliCalibrateTest, RosOutputConnectsTheBaseLinksThroughTheUrdfs) {
  const std::string urdf = testing::Tmp("ur10_base_link.urdf");
  Write(urdf, testing::Ur10UrdfWithBaseLink());
  const std::string robots = " --robot1 " + urdf + " --robot2 " + urdf;
  const std::string logs = WriteRtdePair(Session(kCalibrationSeed), "ros", "");
  const std::string out = testing::Tmp("ros.json"), ros = testing::Tmp("ros.txt");
  const Pose half_turn = Pose::RotZ(M_PI);  // T_base_link_base
  for (const std::string root : {"base", "base_link"}) {
    std::remove(out.c_str());
    std::remove(ros.c_str());
    const testing::RunResult r = testing::RunCli("calibrate" + robots + logs + " --root " + root +
                                                 " --out " + out + " --ros " + ros);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::string text = ReadText(ros);
    EXPECT_NE(r.output.find(text), std::string::npos) << r.output;  // printed as written
    EXPECT_NE(text.find(" --frame-id robot1/base_link --child-frame-id robot2/base_link\n"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("<joint name=\"robot1_to_robot2\" type=\"fixed\">\n  <parent "
                        "link=\"robot1/base_link\"/>\n  <child link=\"robot2/base_link\"/>"),
              std::string::npos)
        << text;
    const Pose T_M1_M2 = PoseOf(ReadJson(out)["T_M1_M2"]);
    const Pose T_BL1_BL2 =
        root == "base" ? half_turn * T_M1_M2 * half_turn.inverse() : T_M1_M2;  // the printed one
    EXPECT_TRUE(testing::PoseNear(testing::PoseFromStaticTransformCommand(text), T_BL1_BL2, 1e-9,
                                  1e-9))
        << root << "\n" << text;
    // Either way it is the true base_link relation.
    EXPECT_TRUE(testing::PoseNear(T_BL1_BL2, half_turn * testing::TrueT_M1_M2() * half_turn.inverse(),
                                  1e-4, 5e-5))
        << root;
  }
  // The shipped URDF has no base_link: the base frames, T_M1_M2 as it is, other prefixes.
  std::remove(ros.c_str());
  const testing::RunResult r = testing::RunCli("calibrate" + Robots() + logs + " --out " + out +
                                               " --ros " + ros +
                                               " --ros-prefix1 left_ --ros-prefix2 '' --ros-joint mount");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string text = ReadText(ros);
  EXPECT_NE(text.find(" --frame-id left_base --child-frame-id base\n"), std::string::npos) << text;
  EXPECT_NE(text.find("<joint name=\"mount\" type=\"fixed\">"), std::string::npos) << text;
  EXPECT_TRUE(testing::PoseNear(testing::PoseFromStaticTransformCommand(text),
                                PoseOf(ReadJson(out)["T_M1_M2"]), 1e-9, 1e-9))
      << text;
}

// A name that would need quoting in the command line or escaping in the XML is exit 2 naming
// the option, before anything is computed; nothing is written.
TEST(CliCalibrateTest, RosNamesThatNeedQuotingAreRefused) {
  const std::string logs = WriteRtdePair(Session(kCalibrationSeed), "rosbad", "");
  const std::string out = testing::Tmp("rosbad.json"), ros = testing::Tmp("rosbad.txt");
  const struct {
    std::string args, expected;
  } cases[] = {
      {" --ros-prefix1 'robot 1/'", "--ros-prefix1: 'robot 1/': 1 to 256 of the letters"},
      {" --ros-prefix2 /robot2/", "--ros-prefix2: '/robot2/'"},
      {" --ros-joint 'a\"b'", "--ros-joint: 'a\"b'"},
      {" --ros-frame 'base<link>'", "--ros-frame: 'base<link>'"},
      {" --ros-frame \"it's\"", "--ros-frame: 'it's'"},
      {" --ros-frame 'a&amp;b'", "--ros-frame: 'a&amp;b'"},
      {" --ros-frame base_link", "'base_link' not found"},  // valid, but not in the shipped URDF
  };
  for (const auto& c : cases) {
    std::remove(out.c_str());
    std::remove(ros.c_str());
    const testing::RunResult r =
        testing::RunCli("calibrate" + Robots() + logs + " --out " + out + " --ros " + ros + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_EQ(r.output.find("stationary"), std::string::npos) << "computed: " << c.args;
    EXPECT_FALSE(testing::Exists(out)) << c.args;
    EXPECT_FALSE(testing::Exists(ros)) << c.args;
  }
  const testing::RunResult follow =
      testing::RunCli("calibrate" + Robots() + logs + " --follow --ros " + ros);
  EXPECT_EQ(follow.exit_code, 2) << follow.output;
  EXPECT_NE(follow.output.find("does not write the ROS output"), std::string::npos) << follow.output;
}

// Without any --ros* option, links ROS cannot name do not stop a calibration: it runs, exit 0,
// and says why the ROS output is left out; asked for with --ros, the same URDF is exit 2.
TEST(CliCalibrateTest, UnnameableLinksLeaveOutTheRosOutputUnlessItIsAskedFor) {
  std::string xml = ReadText(Ur10Urdf());
  for (size_t at = xml.find("\"base\""); at != std::string::npos; at = xml.find("\"base\"", at)) {
    xml.replace(at, 6, "\"base&amp;1\"");  // the link named base&1
  }
  const std::string urdf = testing::Tmp("ur10_odd_base.urdf");
  Write(urdf, xml);
  const std::string robots = " --robot1 " + urdf + " --robot2 " + urdf + " --root 'base&1'";
  const std::string logs = WriteRtdePair(Session(kCalibrationSeed), "rosodd", "");
  const testing::RunResult r = testing::RunCli("calibrate" + robots + logs);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("no ROS output: "), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("static_transform_publisher"), std::string::npos) << r.output;
  const std::string ros = testing::Tmp("rosodd.txt");
  std::remove(ros.c_str());
  const testing::RunResult asked = testing::RunCli("calibrate" + robots + logs + " --ros " + ros);
  EXPECT_EQ(asked.exit_code, 2) << asked.output;
  EXPECT_FALSE(testing::Exists(ros));
}

TEST(CliCalibrateTest, MergedLogsAndAConfigFile) {
  const testing::SyntheticSession calib = Session(kCalibrationSeed);
  const testing::SyntheticSession eval = Session(kEvaluationSeed);
  Write(testing::Tmp("calib_merged.txt"),
        testing::ToMergedText(MergeLogs(calib.log1, calib.log2, MergeOptions()).log));
  Write(testing::Tmp("eval_merged.txt"),
        testing::ToMergedText(MergeLogs(eval.log1, eval.log2, MergeOptions()).log));
  Write(testing::Tmp("pipeline.yaml"), "stationary:\n  min_dwell_s: 1.5\nclustering:\n  min_samples: 20\n");
  const std::string out = testing::Tmp("merged.json");
  std::remove(out.c_str());
  const testing::RunResult r = testing::RunCli("calibrate" + Robots() + " --log " + testing::Tmp("calib_merged.txt") +
                             " --eval-log " + testing::Tmp("eval_merged.txt") + " --config " +
                             testing::Tmp("pipeline.yaml") + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = ReadJson(out);
  EXPECT_EQ(j["pipeline"]["raw_robot1"], j["pipeline"]["merged"]);
  EXPECT_TRUE(testing::PoseNear(PoseOf(j["T_M1_M2"]), testing::TrueT_M1_M2(), 1e-4, 5e-5));
}

// pipeline.timing: estimate finds robot 2's clock 40 ms ahead (the session's 8 ms lag and 32 ms
// more) and reports it beside the counts and in result.json; the options it cannot go with exit 2.
TEST(CliCalibrateTest, TimingEstimateIsReportedBesideTheCountsAndInTheJson) {
  testing::SyntheticSession s = Session(kCalibrationSeed);
  for (double& t : s.log2.t) t += 0.032;
  const std::string logs = WriteRtdePair(s, "skewed", "");
  const std::string config = testing::Tmp("timing.yaml");
  Write(config, "timing: estimate\n");
  const std::string out = testing::Tmp("timing.json");
  std::remove(out.c_str());
  const testing::RunResult r =
      testing::RunCli("calibrate" + Robots() + logs + " --config " + config + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("  timing           estimate: robot 2's clock is 40"), std::string::npos)
      << r.output;
  const nlohmann::json j = ReadJson(out);
  EXPECT_EQ(j["timing"]["mode"], "estimate");
  EXPECT_NEAR(j["timing"]["offset_s"].get<double>(), 0.040, 0.5e-3);
  EXPECT_EQ(j["timing"]["estimate"]["status"], "ok");

  Write(testing::Tmp("timing_merged.txt"),
        testing::ToMergedText(MergeLogs(s.log1, s.log2, MergeOptions()).log));
  std::remove(out.c_str());
  const testing::RunResult merged = testing::RunCli("calibrate" + Robots() + " --log " +
                                                    testing::Tmp("timing_merged.txt") +
                                                    " --config " + config + " --out " + out);
  EXPECT_EQ(merged.exit_code, 2) << merged.output;
  EXPECT_NE(merged.output.find("needs the two controllers' logs"), std::string::npos) << merged.output;
  const testing::RunResult follow =
      testing::RunCli("calibrate" + Robots() + logs + " --follow --config " + config + " --out " + out);
  EXPECT_EQ(follow.exit_code, 2) << follow.output;
  EXPECT_NE(follow.output.find("cannot estimate the clocks of logs still being recorded"),
            std::string::npos)
      << follow.output;
  EXPECT_FALSE(testing::Exists(out));
  Write(config, "merge: {max_gap_s: 0.05}\ntiming:\n  mode: given\n  drift_ppm: fast\n");
  const testing::RunResult bad =
      testing::RunCli("calibrate" + Robots() + logs + " --config " + config + " --out " + out);
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find(config + ":4: field 'timing.drift_ppm'"), std::string::npos) << bad.output;
  EXPECT_FALSE(testing::Exists(out));
}

// Each class of bad input: exit 2, "file:line:" on stderr, and no output file.
TEST(CliCalibrateTest, BadInputExitsTwoWithFileLineAndNoOutput) {
  const std::string good = WriteRtdePair(Session(kCalibrationSeed), "good", "");
  const std::string header =
      "timestamp actual_q_0 actual_q_1 actual_q_2 actual_q_3 actual_q_4 actual_q_5\n"
      "0.0 0 1 2 3 4 5\n";
  const struct {
    const char* name;
    std::string text;
    std::string expected;
  } cases[] = {
      {"short_row", header + "0.008 0 1 2 3\n", ":3: field 'actual_q_4': short row"},
      {"non_number", header + "0.008 0 1 x 3 4 5\n", ":3: field 'actual_q_2': not a number"},
      {"nan", header + "0.008 0 1 2 nan 4 5\n", ":3: field 'actual_q_3': not a finite number"},
      {"backwards", header + "-0.008 0 1 2 3 4 5\n", ":3: field 'timestamp': timestamps go backwards"},
      {"missing_column", "timestamp actual_q_0\n0 1\n", ":1: field 'actual_q_1': missing column"},
  };
  const std::string out = testing::Tmp("bad.json");
  for (const auto& c : cases) {
    const std::string bad = testing::Tmp(std::string("bad_") + c.name + ".txt");
    Write(bad, c.text);
    std::remove(out.c_str());
    // As the evaluation log: nothing is computed or written before every input is checked.
    const testing::RunResult r = testing::RunCli("calibrate" + Robots() + good + " --eval-log1 " + bad +
                               " --eval-log2 " + bad + " --out " + out);
    EXPECT_EQ(r.exit_code, 2) << c.name << "\n" << r.output;
    EXPECT_NE(r.output.find(bad + c.expected), std::string::npos) << c.name << "\n" << r.output;
    EXPECT_FALSE(testing::Exists(out)) << c.name;
  }
  Write(testing::Tmp("bad.yaml"), "stationary:\n  max_speed: 0.1\n");
  const testing::RunResult r = testing::RunCli("calibrate" + Robots() + good + " --config " + testing::Tmp("bad.yaml") +
                             " --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(testing::Tmp("bad.yaml") + ":2: field 'stationary.max_speed': unknown key"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(testing::Exists(out));
  // A directory as --config was read as an empty file: the defaults, exit 0.
  const testing::RunResult dir_config = testing::RunCli(
      "calibrate" + Robots() + good + " --config " + ::testing::TempDir() + " --out " + out);
  EXPECT_EQ(dir_config.exit_code, 2) << dir_config.output;
  EXPECT_NE(dir_config.output.find(::testing::TempDir() + ": is a directory, not a file"),
            std::string::npos)
      << dir_config.output;
  EXPECT_FALSE(testing::Exists(out));
  EXPECT_EQ(testing::RunCli("calibrate" + Robots()).exit_code, 2);
  EXPECT_EQ(testing::RunCli("calibrate" + Robots() + good + " --method nope").exit_code, 2);
  EXPECT_EQ(testing::RunCli("calibrate" + Robots() + " --log1 " + testing::Tmp("good1.txt")).exit_code, 2);
}

// Output that cannot be written (here: the disk is full) is exit 1 with the path and the reason.
TEST(CliCalibrateTest, AResultThatCannotBeWrittenIsExitOne) {
  const std::string logs = WriteRtdePair(Session(kCalibrationSeed), "full", "");
  const std::string out = testing::Tmp("full.json");
  std::remove(out.c_str());
  // Files of the process may not grow beyond 200 bytes: the result does not fit.
  const testing::RunResult r =
      testing::RunCliWithFileSizeLimit("calibrate" + Robots() + logs + " --out " + out, 200);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(out + ": cannot write: File too large"), std::string::npos) << r.output;
  EXPECT_FALSE(testing::Exists(out));
}

// A solver that does not converge (here: one Levenberg-Marquardt iteration allowed) is exit 3
// with the reason on stderr, as degenerate data; the JSON says not-converged. It was exit 1
// with nothing on stderr.
TEST(CliCalibrateTest, ASolverThatDoesNotConvergeIsExit3WithTheReason) {
  const std::string logs = WriteRtdePair(Session(kCalibrationSeed), "nc", "");
  Write(testing::Tmp("one_iteration.yaml"), "solve:\n  max_iterations: 1\n");
  const std::string out = testing::Tmp("nc.json");
  std::remove(out.c_str());
  const testing::RunResult r = testing::RunCli("calibrate" + Robots() + logs + " --config " +
                                               testing::Tmp("one_iteration.yaml") + " --out " + out);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("kinecal calibrate: not-converged: Levenberg-Marquardt did not converge"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("solver: refined: max-iterations, iterations 1, initial cost "),
            std::string::npos)
      << r.output;
  ASSERT_TRUE(testing::Exists(out));
  EXPECT_EQ(ReadJson(out)["status"], "not-converged");
}

TEST(CliCalibrateTest, TooShortDwellsExitThreeSayingHowLongToHold) {
  testing::SessionSpec spec;
  spec.dwell_s = 0.6;
  const std::string out = testing::Tmp("short.json");
  std::remove(out.c_str());
  const testing::RunResult r = testing::RunCli("calibrate" + Robots() +
                             WriteRtdePair(Session(kCalibrationSeed, spec), "short", "") +
                             " --out " + out);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("found 0 stationary poses"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("hold each pose still for at least 1 s"), std::string::npos) << r.output;
  ASSERT_TRUE(testing::Exists(out));
  EXPECT_EQ(ReadJson(out)["status"], "degenerate");
  EXPECT_GT(ReadJson(out)["pipeline"]["short_dwells"].get<int>(), 0);
  // The data lost are named as a warning, on stderr and in result.json.
  EXPECT_NE(r.output.find("kinecal calibrate: warning: calibration session: "), std::string::npos)
      << r.output;
  const nlohmann::json warnings = ReadJson(out)["warnings"];
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].get<std::string>().find("stationary.min_dwell_s: 0."), std::string::npos)
      << warnings[0];
}

TEST(CliCalibrateTest, RotationAboutOneAxisExitsThree) {
  testing::SessionSpec spec;
  spec.rotation_axis = Eigen::Vector3d::UnitZ();
  const testing::RunResult r = testing::RunCli("calibrate" + Robots() +
                             WriteRtdePair(Session(kCalibrationSeed, spec), "axis", "") +
                             " --method park-martin");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("more than one axis"), std::string::npos) << r.output;
}

// --- The kinematic model (issue 15) on logs of robots whose kinematics deviate ---

DhDeltas Deviations(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  return testing::DrawUrDeviations(0.4e-3, 0.8e-3, rng);
}

testing::SyntheticSession DeviatedSession(std::uint64_t seed) {
  const RobotModel ur10 = RobotModel::FromUrdfFile(Ur10Urdf());
  testing::SessionSpec spec;
  spec.noise_rad = kNoise;
  spec.seed = seed;
  spec.distinct_poses = 30;
  spec.returns = 0;
  spec.pose_spread_m = 0.15;
  spec.pose_spread_rad = 0.6;
  return testing::MakeSession(ur10.WithDhDeltas(Deviations(101)), ur10.WithDhDeltas(Deviations(102)),
                              {testing::TrueT_M1_M2(), testing::TrueT_E1_E2()}, spec);
}

TEST(CliCalibrateTest, KinematicModelIdentifiesDeviationsAndWritesUrCalibrations) {
  const std::string dir = testing::FreshTempDir("kinematic_calibration");
  const std::string logs = WriteRtdePair(DeviatedSession(41), "kin_calib", "") +
                           WriteRtdePair(DeviatedSession(42), "kin_eval", "eval-");
  const testing::RunResult rigid =
      testing::RunCli("calibrate" + Robots() + logs + " --out " + dir + "/rigid.json");
  ASSERT_EQ(rigid.exit_code, 0) << rigid.output;
  const testing::RunResult kin =
      testing::RunCli("calibrate" + Robots() + logs + " --model kinematic --write-calibration " +
                      dir + " --out " + dir + "/kinematic.json");
  ASSERT_EQ(kin.exit_code, 0) << kin.output;
  EXPECT_NE(kin.output.find("not observable from joint data"), std::string::npos) << kin.output;
  EXPECT_NE(kin.output.find("robot1.calibration.conf"), std::string::npos) << kin.output;
  const nlohmann::json r = ReadJson(dir + "/rigid.json");
  const nlohmann::json k = ReadJson(dir + "/kinematic.json");
  EXPECT_EQ(r["model"], "rigid");
  EXPECT_EQ(k["model"], "kinematic");
  EXPECT_EQ(k["status"], "ok");
  EXPECT_EQ(k["rigid_start"]["method"], "refined");
  ASSERT_EQ(k["kinematics"]["robot2"].size(), 24u);
  EXPECT_EQ(r["covariance"]["T_M1_M2"].size(), 6u);  // every model has a covariance
  // The held-out closure: the kinematic model's spread is far below the rigid one's.
  const double rigid_std = r["evaluation"]["std"]["y_mm"].get<double>() +
                           r["evaluation"]["std"]["x_mm"].get<double>();
  const double kin_std = k["evaluation"]["std"]["y_mm"].get<double>() +
                         k["evaluation"]["std"]["x_mm"].get<double>();
  EXPECT_LT(kin_std * 10, rigid_std) << kin_std << " vs " << rigid_std;
  // Round trip: the written calibrations, read back as --calibration1/2, make the rigid model's
  // closure as consistent as the kinematic model's.
  ASSERT_TRUE(testing::Exists(dir + "/robot1.calibration.conf"));
  ASSERT_TRUE(testing::Exists(dir + "/robot2.calibration.conf"));
  const testing::RunResult back = testing::RunCli(
      "calibrate" + Robots() + logs + " --calibration1 " + dir + "/robot1.calibration.conf" +
      " --calibration2 " + dir + "/robot2.calibration.conf --out " + dir + "/back.json");
  ASSERT_EQ(back.exit_code, 0) << back.output;
  const nlohmann::json b = ReadJson(dir + "/back.json");
  EXPECT_NEAR(b["residuals"]["translation_rms_mm"].get<double>(),
              k["residuals"]["translation_rms_mm"].get<double>(), 2e-3);
  EXPECT_LT(b["residuals"]["translation_rms_mm"].get<double>() * 10,
            r["residuals"]["translation_rms_mm"].get<double>());
  // The corrected URDF, read with no calibration file, gives the same closure.
  ASSERT_TRUE(testing::Exists(dir + "/robot2.urdf"));
  const testing::RunResult urdf_back = testing::RunCli(
      "calibrate --robot1 " + dir + "/robot1.urdf --robot2 " + dir + "/robot2.urdf" + logs +
      " --out " + dir + "/urdf_back.json");
  ASSERT_EQ(urdf_back.exit_code, 0) << urdf_back.output;
  EXPECT_NEAR(ReadJson(dir + "/urdf_back.json")["residuals"]["translation_rms_mm"].get<double>(),
              b["residuals"]["translation_rms_mm"].get<double>(), 1e-6);
  // kinecal fk reads the written file too.
  const testing::RunResult fk = testing::RunCli("fk --urdf " + Ur10Urdf() + " --calibration " + dir +
                                                "/robot1.calibration.conf --joints 0,0,0,0,0,0");
  EXPECT_EQ(fk.exit_code, 0) << fk.output;
}

TEST(CliCalibrateTest, KinematicOptionsAreCheckedBeforeAnythingIsComputed) {
  const std::string logs = WriteRtdePair(Session(kCalibrationSeed), "kin_bad", "");
  const testing::RunResult bad_model = testing::RunCli("calibrate" + Robots() + logs + " --model elastic");
  EXPECT_EQ(bad_model.exit_code, 2);
  EXPECT_NE(bad_model.output.find("--model"), std::string::npos) << bad_model.output;
  EXPECT_NE(bad_model.output.find("rigid or kinematic"), std::string::npos) << bad_model.output;
  const testing::RunResult rigid_write =
      testing::RunCli("calibrate" + Robots() + logs + " --write-calibration " + ::testing::TempDir());
  EXPECT_EQ(rigid_write.exit_code, 2);
  EXPECT_NE(rigid_write.output.find("needs the kinematic model"), std::string::npos) << rigid_write.output;
  const testing::RunResult no_dir = testing::RunCli("calibrate" + Robots() + logs +
                                                    " --model kinematic --write-calibration /nonexistent/dir");
  EXPECT_EQ(no_dir.exit_code, 2);
  EXPECT_NE(no_dir.output.find("not an existing directory"), std::string::npos) << no_dir.output;
  // A pipeline config with a bad model section names file, line and field.
  const std::string cfg = testing::Tmp("kin_bad.yaml");
  Write(cfg, "model:\n  type: kinematic\n  loss: tukey\n");
  const testing::RunResult bad_loss = testing::RunCli("calibrate" + Robots() + logs + " --config " + cfg);
  EXPECT_EQ(bad_loss.exit_code, 2);
  EXPECT_NE(bad_loss.output.find(cfg + ":3"), std::string::npos) << bad_loss.output;
  EXPECT_NE(bad_loss.output.find("model.loss"), std::string::npos) << bad_loss.output;
}

// Too few poses for the kinematic model's unknowns: exit 3 with the count and the advice.
TEST(CliCalibrateTest, KinematicModelWithTooFewPosesIsDegenerate) {
  testing::SessionSpec spec;
  spec.distinct_poses = 8;
  spec.returns = 0;
  const std::string logs = WriteRtdePair(Session(kCalibrationSeed, spec), "kin_few", "");
  const testing::RunResult r = testing::RunCli("calibrate" + Robots() + logs + " --model kinematic");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("8 poses give 48 closure equations for 60 unknowns"), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace kinecal
