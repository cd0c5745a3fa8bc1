// End-to-end tests of `kinecal render` and `kinecal simulate --snapshots`: files, exit codes,
// messages.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_run.h"
#include "kinecal/render/png_io.h"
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

TEST(CliRender, OnePngPerCameraAtTheStartPose) {
  const std::string out = OutDir("cli_render_all");
  const auto r = RunKinecalCli("render " + kPaper + " --out " + out + " --size 96x72 --msaa 0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* cam : {"default", "front", "top", "coupler"}) {
    const render::Image im = render::ReadPng(out + "/" + cam + ".png");
    EXPECT_EQ(im.width, 96) << cam;
    EXPECT_EQ(im.height, 72) << cam;
  }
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

}  // namespace
}  // namespace kinecal
