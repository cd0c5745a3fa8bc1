// End-to-end tests of `kinecal render` and `kinecal simulate --snapshots`: files, exit codes,
// messages.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>

#include "cli_run.h"
#include "cli_testing.h"
#include "kinecal/atomic_file.h"
#include "kinecal/render/png_io.h"
#include "kinecal/sim/simulate.h"
#include "kinecal_testing.h"

namespace kinecal {
namespace {

namespace fs = std::filesystem;
using testing::RunKinecalCli;

const std::string kPaper = testing::SourcePath("scenarios/paper_ur10_pair.yaml");

std::string OutDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/" + name;
  fs::remove_all(dir);
  return dir;
}

std::string PaperScenarioText() {
  return testing::ScenarioTextWithAbsoluteModels("paper_ur10_pair.yaml");
}

TEST(CliRender, OnePngPerCameraAtTheStartPose) {
  const std::string out = OutDir("cli_render_all");
  const auto r = RunKinecalCli("render " + kPaper + " --out " + out + " --size 96x72 --msaa 0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* cam : {"default", "front", "top", "coupler"}) {
    const render::Image im = render::ReadPng(out + "/" + cam + ".png");
    EXPECT_EQ(im.width, 96) << cam;
    EXPECT_EQ(im.height, 72) << cam;
    // Beside each picture, its camera's pinhole model.
    const nlohmann::json model =
        nlohmann::json::parse(kinecal::ReadFile(out + "/" + cam + ".camera.json"));
    EXPECT_EQ(model["camera"], cam);
    EXPECT_EQ(model["width"], 96);
    EXPECT_EQ(model["K"][0][2].get<double>(), 47.5) << cam;
    EXPECT_EQ(model["K"][1][2].get<double>(), 35.5) << cam;
    EXPECT_EQ(model["K"][0][0].get<double>(), model["K"][1][1].get<double>()) << cam;
    Eigen::Matrix4d T;
    for (int row = 0; row < 4; ++row) {
      for (int col = 0; col < 4; ++col) T(row, col) = model["T_W_C"][row][col].get<double>();
    }
    EXPECT_TRUE((T.topLeftCorner<3, 3>() * T.topLeftCorner<3, 3>().transpose())
                    .isApprox(Eigen::Matrix3d::Identity(), 1e-12)) << cam;
    EXPECT_EQ(T.row(3), Eigen::RowVector4d(0, 0, 0, 1)) << cam;
  }
  // The front camera looks at its lookat point (scenario: [0.7, 0, 0.5]) along its view axis.
  const nlohmann::json front =
      nlohmann::json::parse(kinecal::ReadFile(out + "/front.camera.json"));
  Eigen::Vector3d z, p;
  for (int row = 0; row < 3; ++row) {
    z[row] = front["T_W_C"][row][2].get<double>();
    p[row] = front["T_W_C"][row][3].get<double>();
  }
  const Eigen::Vector3d to_lookat = Eigen::Vector3d(0.7, 0.0, 0.5) - p;
  EXPECT_NEAR(to_lookat.normalized().dot(z), 1.0, 1e-12);
}

TEST(CliRender, StationaryPoseKAndSilhouette) {
  const std::string out = OutDir("cli_render_pose");
  auto r = RunKinecalCli("render " + kPaper + " --out " + out +
                         " --size 64x48 --msaa 0 --camera coupler --pose 1 --session evaluation");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out + "/evaluation_pose01_coupler.png"));
  r = RunKinecalCli("render " + kPaper + " --out " + out + " --size 64x48 --camera front --silhouette");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out + "/front_silhouette.png"));
}

// The paper scenario with 3 + 3 short poses (3 is the least a session may have), resolved (absolute paths) into a temporary file.
std::string ShortPaper(const std::string& name) {
  sim::Scenario s = sim::LoadScenario(kPaper);
  s.op.calibration.poses = 3;
  s.op.evaluation.poses = 3;
  s.op.move_s = 0.6;
  s.op.hold_s = 0.1;
  s.op.dwell_s = 0.6;
  const std::string path = ::testing::TempDir() + "/" + name + ".yaml";
  WriteFileAtomic(path, sim::ScenarioToYaml(s, {sim::TrueDeltas(s, 0, 6), sim::TrueDeltas(s, 1, 6)}));
  return path;
}

TEST(CliRender, SimulateAndRunTakeSnapshotsAtEveryStationaryPose) {
  const std::string scenario = ShortPaper("cli_render_short");
  for (const std::string command : {"simulate", "run"}) {
    const std::string out = OutDir("cli_render_" + command);
    const auto r = RunKinecalCli(command + " " + scenario + " --out " + out +
                                 " --snapshots --size 64x48 --camera coupler --camera front");
    // `run` may find 3 poses too few to calibrate (exit 3); the pictures are taken regardless.
    ASSERT_TRUE(r.exit_code == 0 || (command == "run" && r.exit_code == 3)) << r.output;
    EXPECT_NE(r.output.find("pictures: 6 snapshots"), std::string::npos) << r.output;
    for (const char* cam : {"coupler", "front"}) {
      EXPECT_TRUE(fs::exists(out + "/snapshots/calibration_pose02_" + cam + ".png")) << command;
      EXPECT_TRUE(fs::exists(out + "/snapshots/evaluation_pose02_" + cam + ".png")) << command;
    }
  }
}

TEST(CliRender, BadInputExitsWithTwoAndSaysWhy) {
  const std::string out = OutDir("cli_render_bad");
  auto r = RunKinecalCli("render " + kPaper + " --out " + out + " --camera side");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown camera 'side'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out + "/side.png"));
  r = RunKinecalCli("render " + kPaper + " --out " + out + " --size 640");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--size"), std::string::npos) << r.output;
  r = RunKinecalCli("render " + kPaper + " --out " + out + " --pose 37");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("poses 0..36"), std::string::npos) << r.output;
  r = RunKinecalCli("simulate " + kPaper + " --out " + out + " --snapshots --camera side");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown camera 'side'"), std::string::npos) << r.output;
}

// `scenario` with its cameras: section replaced by `cameras_yaml`, as NAME.yaml.
std::string WithCameras(const std::string& scenario, const std::string& cameras_yaml,
                        const std::string& name) {
  std::string text = ReadFile(scenario);
  const std::size_t start = text.find("\ncameras:");
  if (start != std::string::npos) {
    std::size_t end = start + 1;
    while ((end = text.find('\n', end)) != std::string::npos && end + 1 < text.size() &&
           (text[end + 1] == ' ' || text[end + 1] == '-')) {
      ++end;
    }
    text.erase(start + 1, end == std::string::npos ? std::string::npos : end - start);
  }
  const std::string path = ::testing::TempDir() + "/" + name + ".yaml";
  WriteFileAtomic(path, text + cameras_yaml);
  return path;
}

// A camera name becomes file names: one that leads out of --out is exit 2 naming the field, for
// render, simulate --snapshots and --frames, and nothing is written anywhere.
TEST(CliRender, ACameraNameCannotWriteOutsideOut) {
  const std::string root = OutDir("cli_render_escape");
  const std::string out = root + "/a/b/out";
  fs::create_directories(root + "/a/b");
  const std::string scenario = WithCameras(
      ShortPaper("cli_render_escape_base"),
      "cameras:\n  ../../escaped_cam: {lookat_m: [0.7, 0, 0.5], distance_m: 2}\n", "cli_render_escape");
  for (const std::string& command :
       {"render " + scenario + " --out " + out + " --size 32x24 --msaa 0",
        "simulate " + scenario + " --out " + out + " --snapshots --size 32x24",
        "simulate " + scenario + " --out " + out + " --frames 2 --size 32x24"}) {
    const auto r = RunKinecalCli(command);
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.output;
    EXPECT_NE(r.output.find("cameras.../../escaped_cam"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("file name"), std::string::npos) << r.output;
    for (const auto& e : fs::recursive_directory_iterator(root)) {
      EXPECT_EQ(e.path().filename().string().find("escaped_cam"), std::string::npos) << e.path();
    }
  }
}

TEST(CliRender, FramesPerSecondAreBounded) {
  const std::string out = OutDir("cli_render_frames");
  const auto r = RunKinecalCli("simulate " + kPaper + " --out " + out + " --frames 100000");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--frames"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("at most 60 frames per simulated second"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out + "/frames"));
}

// A scenario that diverges on the way to --pose is exit 4 (it was 1), as for simulate and run.
TEST(CliRender, ADivergingSimulationIsExit4) {
  const std::string out = OutDir("cli_render_diverged");
  std::string text = PaperScenarioText();
  const std::string path = OutDir("cli_render_diverged.yaml");
  kinecal::WriteFileAtomic(path, text + "physics: {max_closure_error_mm: 1.0e-6}\n");
  const auto r = RunKinecalCli("render " + path + " --out " + out + " --pose 1 --size 64x48 --msaa 0");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("kinecal render: simulation diverged: simulating to pose 1: "),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
}

// A camera that tracks a body the scene does not have is exit 2 naming the scenario's line and
// field, and no picture is drawn (it was exit 1 after the other cameras' pictures were written).
TEST(CliRender, ACameraTrackingAnUnknownBodyIsExit2BeforeAnyPicture) {
  const std::string out = OutDir("cli_render_bad_body");
  std::string text = PaperScenarioText();
  const int line = testing::LineOf(text, "lookat_body: r1_coupler");
  ASSERT_GT(line, 0);
  text.replace(text.find("lookat_body: r1_coupler"), 23, "lookat_body: r1_couplr");
  const std::string path = OutDir("cli_render_bad_body.yaml");
  kinecal::WriteFileAtomic(path, text);
  const std::string expected = path + ":" + std::to_string(line) +
                               ": field 'cameras.coupler.lookat_body': the generated scene has no "
                               "body 'r1_couplr'";
  const auto r = RunKinecalCli("render " + path + " --out " + out + " --size 64x48 --msaa 0");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(expected), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  // simulate / run --snapshots: the same, before the simulation (it was exit 1 from the render
  // thread after the whole simulation had run).
  for (const char* command : {"simulate", "run"}) {
    const auto s = RunKinecalCli(std::string(command) + " " + path + " --out " + out +
                                 " --snapshots --camera coupler --size 64x48 --msaa 0");
    EXPECT_EQ(s.exit_code, 2) << command << ": " << s.output;
    EXPECT_NE(s.output.find(expected), std::string::npos) << command << ": " << s.output;
    EXPECT_EQ(s.output.find("simulated"), std::string::npos) << command << ": " << s.output;
    EXPECT_FALSE(fs::exists(out)) << command;
  }
}

// Output that cannot be written is exit 1 (it was 2) naming the path and the reason, and no
// picture is left half-written.
TEST(CliRender, OutputThatCannotBeWrittenIsExit1WithThePathAndTheReason) {
  const std::string file = OutDir("cli_render_out_file");
  kinecal::WriteFileAtomic(file, "x");
  auto r = RunKinecalCli("render " + kPaper + " --out " + file + " --size 96x72 --msaa 0");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(file + ": cannot create directory: Not a directory"), std::string::npos)
      << r.output;
  const std::string out = OutDir("cli_render_full");
  const testing::RunResult full = testing::RunCliWithFileSizeLimit(
      "render " + kPaper + " --out " + out + " --size 96x72 --msaa 0 --camera front", 256);
  EXPECT_EQ(full.exit_code, 1) << full.output;
  EXPECT_NE(full.output.find(out + "/front.png: cannot write: File too large"), std::string::npos)
      << full.output;
  EXPECT_TRUE(fs::is_empty(out));
}

}  // namespace
}  // namespace kinecal
