// End-to-end tests of `kinecal dataset`: the file does not depend on --jobs, a stopped run
// resumes, bad ranges are exit 2 naming file, line and field with no output written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_testing.h"
#include "kinecal/atomic_file.h"
#include "kinecal_testing.h"

namespace kinecal::testing {
namespace {

namespace fs = std::filesystem;

std::string Scenario() { return SourcePath("scenarios/dataset_ur10_pair.yaml"); }

std::string ScenarioText() { return ScenarioTextWithAbsoluteModels("dataset_ur10_pair.yaml"); }

TEST(CliDataset, TheFileIsTheSameWhateverJobsIs) {
  const std::string dir = FreshTempDir("cli_dataset_jobs");
  const std::string base = "dataset " + Scenario() + " --episodes 3 --quiet";
  const RunResult one = RunCli(base + " --jobs 1 --out " + dir + "/j1.h5");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_NE(one.output.find("3 episodes run (0 failed), 0 already done"), std::string::npos)
      << one.output;
  const RunResult two = RunCli(base + " --jobs 2 --out " + dir + "/j2.h5");
  ASSERT_EQ(two.exit_code, 0) << two.output;
  const std::string a = ReadFile(dir + "/j1.h5"), b = ReadFile(dir + "/j2.h5");
  EXPECT_GT(a.size(), 10000u);
  EXPECT_TRUE(a == b) << "--jobs 1 and --jobs 2 give different bytes";
  EXPECT_FALSE(fs::exists(dir + "/j2.h5.parts"));
  // Rerun: nothing to do.
  const RunResult again = RunCli(base + " --jobs 2 --out " + dir + "/j2.h5");
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("nothing to do"), std::string::npos) << again.output;
}

// Runs `base` (a dataset command without --jobs and --out) with --jobs 1 and --jobs 2 into dir
// and returns the first file's bytes, or "" (with a failure) when they differ.
std::string SameBytesWhateverJobs(const std::string& base, const std::string& dir) {
  const RunResult one = RunCli(base + " --jobs 1 --out " + dir + "/j1.h5");
  EXPECT_EQ(one.exit_code, 0) << one.output;
  const RunResult two = RunCli(base + " --jobs 2 --out " + dir + "/j2.h5");
  EXPECT_EQ(two.exit_code, 0) << two.output;
  const std::string bytes = ReadFile(dir + "/j1.h5");
  if (bytes == ReadFile(dir + "/j2.h5")) return bytes;
  ADD_FAILURE() << base << ": --jobs 1 and 2 give different bytes";
  return "";
}

TEST(CliDataset, PicturesAreTheSameWhateverJobsIs) {
#ifndef KINECAL_TEST_HAVE_RENDER
  GTEST_SKIP() << "built without rendering";
#endif
  const std::string dir = FreshTempDir("cli_dataset_images");
  const std::string with =
      SameBytesWhateverJobs("dataset " + Scenario() + " --episodes 2 --images --quiet", dir);
  // The pictures are in the file: it is larger than the same dataset without them.
  const RunResult plain = RunCli("dataset " + Scenario() + " --episodes 2 --quiet --out " + dir + "/p.h5");
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_GT(with.size(), ReadFile(dir + "/p.h5").size() + 50000);
}

// Depth, segmentation and keypoints (scenarios/dataset_ur10_vision.yaml: two cameras), with the
// look drawn per episode (lighting, shadows, colours, distractors, seeded sensor noise), do not
// depend on --jobs either.
TEST(CliDataset, LabelsAreTheSameWhateverJobsIs) {
#ifndef KINECAL_TEST_HAVE_RENDER
  GTEST_SKIP() << "built without rendering";
#endif
  const std::string with = SameBytesWhateverJobs(
      "dataset " + SourcePath("scenarios/dataset_ur10_vision.yaml") + " --episodes 3 --images --quiet",
      FreshTempDir("cli_dataset_labels"));
  EXPECT_NE(with.find("front_segmentation"), std::string::npos);
  EXPECT_NE(with.find("oblique_keypoint_visibility"), std::string::npos);
  EXPECT_NE(with.find("appearance.light.shadows"), std::string::npos);  // a drawn parameter
  EXPECT_NE(with.find("distractor/1"), std::string::npos);              // a segment name
}

TEST(CliDataset, AStoppedRunExitsSixAndTheSameCommandFinishesIt) {
  const std::string dir = FreshTempDir("cli_dataset_resume");
  const std::string base = "dataset " + Scenario() + " --episodes 2 --jobs 1 --quiet --out " + dir + "/d.h5";
  const RunResult stopped = RunCli(base + " --stop-after 1");
  EXPECT_EQ(stopped.exit_code, 6) << stopped.output;
  EXPECT_FALSE(fs::exists(dir + "/d.h5"));
  const RunResult resumed = RunCli(base);
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("1 episodes run (0 failed), 1 already done"), std::string::npos)
      << resumed.output;
  EXPECT_TRUE(fs::exists(dir + "/d.h5"));
}

// A full disk (here: files may not grow beyond 900 kB, so the episodes' parts fit and the
// assembled file does not) is exit 1 with the file and the reason, not a segfault in HDF5;
// nothing is left under the final name or a temporary one, and the same command with space
// resumes from the parts.
TEST(CliDataset, OutputThatCannotBeWrittenIsExit1AndTheSameCommandResumes) {
  const std::string dir = FreshTempDir("cli_dataset_full");
  const std::string cmd = "dataset " + Scenario() + " --episodes 2 --jobs 1 --quiet --out " + dir + "/d.h5";
  RunResult r = RunCliWithFileSizeLimit(cmd, 900000);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(dir + "/d.h5: cannot write: File too large"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir + "/d.h5"));
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
  r = RunCli(cmd);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("0 episodes run (0 failed), 2 already done"), std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::exists(dir + "/d.h5"));
  // Not even an episode's part fits: exit 1 as well.
  r = RunCliWithFileSizeLimit(cmd + "x", 10000);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("episode_000000.h5: HDF5: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("failed: File too large"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/d.h5x"));
}

// The scenario is checked whole, whatever the command: images.cameras naming no camera was
// accepted without --images, an unknown method: by dataset although run refuses it.
TEST(CliDataset, EverySectionOfTheScenarioIsCheckedWithoutImagesToo) {
  const std::string dir = FreshTempDir("cli_dataset_whole");
  const std::string text = ScenarioText();
  const int line = LineOf(text, "cameras: [front]");
  ASSERT_GT(line, 0);
  std::string cameras = text;
  cameras.replace(cameras.find("cameras: [front]"), 16, "cameras: [frnt]");
  WriteFileAtomic(dir + "/cameras.yaml", cameras);
  RunResult r = RunCli("dataset " + dir + "/cameras.yaml --episodes 1 --out " + dir + "/c.h5");
  EXPECT_EQ(r.exit_code, 2) << r.output;
#ifdef KINECAL_TEST_HAVE_RENDER
  EXPECT_NE(r.output.find(dir + "/cameras.yaml:" + std::to_string(line) +
                          ": field 'dataset.images.cameras': unknown camera 'frnt'"),
            std::string::npos)
      << r.output;
#endif
  EXPECT_FALSE(fs::exists(dir + "/c.h5.parts"));
  WriteFileAtomic(dir + "/method.yaml", text + "method: bogus\n");
  r = RunCli("dataset " + dir + "/method.yaml --episodes 1 --out " + dir + "/m.h5");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(": field 'method': unknown method 'bogus'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/m.h5.parts"));
}

// --stop-after N wrote N+1 episodes with two jobs (the other thread's episode in flight).
TEST(CliDataset, StopAfterNWritesExactlyNEpisodesWithTwoJobs) {
  const std::string dir = FreshTempDir("cli_dataset_stop_after");
  const std::string base = "dataset " + Scenario() + " --episodes 3 --jobs 2 --quiet --out " + dir + "/d.h5";
  const RunResult stopped = RunCli(base + " --stop-after 1");
  EXPECT_EQ(stopped.exit_code, 6) << stopped.output;
  EXPECT_NE(stopped.output.find("1 episodes run (0 failed), 0 already done"), std::string::npos)
      << stopped.output;
  int parts = 0;
  for (const auto& e : fs::directory_iterator(dir + "/d.h5.parts")) {
    parts += e.path().extension() == ".h5" ? 1 : 0;
  }
  EXPECT_EQ(parts, 1);
}

TEST(CliDataset, BadRangesAreExitTwoWithFileLineAndField) {
  const std::string dir = FreshTempDir("cli_dataset_bad");
  std::string text = ScenarioText();
  const std::string good = "robots.*.sampling.encoder_noise_rad: {uniform: [0, 1.0e-4]}";
  ASSERT_NE(text.find(good), std::string::npos);
  const std::size_t at = text.find(good);
  const int line = static_cast<int>(std::count(text.begin(), text.begin() + at, '\n')) + 1;
  text.replace(at, good.size(), "robots.*.sampling.encoder_noise_rad: {uniform: [1.0e-4, 0]}");
  WriteFileAtomic(dir + "/bad.yaml", text);
  const RunResult r = RunCli("dataset " + dir + "/bad.yaml --episodes 2 --out " + dir + "/d.h5");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(dir + "/bad.yaml:" + std::to_string(line) + ":"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("dataset.ranges.robots.*.sampling.encoder_noise_rad.uniform': lo > hi"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir + "/d.h5"));
  EXPECT_FALSE(fs::exists(dir + "/d.h5.parts"));
  // A bad value of the look, drawn by a range (kinecal/sim/appearance.h): the same.
  std::string look = ScenarioText();
  look.replace(look.find(good), good.size(), "appearance.light.diffuse: {uniform: [0.5, 1.5]}");
  WriteFileAtomic(dir + "/look.yaml", look);
  const RunResult l = RunCli("dataset " + dir + "/look.yaml --episodes 2 --out " + dir + "/l.h5");
  EXPECT_EQ(l.exit_code, 2) << l.output;
  EXPECT_NE(l.output.find(dir + "/look.yaml:" + std::to_string(line) + ": field "
                          "'dataset.ranges.appearance.light.diffuse': cannot be applied"),
            std::string::npos)
      << l.output;
  EXPECT_NE(l.output.find("to the scenario: field 'appearance.light.diffuse'"), std::string::npos)
      << l.output;
  EXPECT_FALSE(fs::exists(dir + "/l.h5"));
  EXPECT_FALSE(fs::exists(dir + "/l.h5.parts"));
  const RunResult zero = RunCli("dataset " + Scenario() + " --episodes 0 --out " + dir + "/z.h5");
  EXPECT_EQ(zero.exit_code, 2) << zero.output;
  const RunResult negative =
      RunCli("dataset " + Scenario() + " --episodes -1 --out " + dir + "/n.h5");
  EXPECT_EQ(negative.exit_code, 2) << negative.output;
  EXPECT_NE(negative.output.find("needs at least 1"), std::string::npos) << negative.output;
  EXPECT_FALSE(fs::exists(dir + "/n.h5.parts"));
  // --episode -1 wrote every episode (-1 is the library's "all").
  const RunResult episode =
      RunCli("dataset " + Scenario() + " --episodes 2 --episode -1 --out " + dir + "/e.h5");
  EXPECT_EQ(episode.exit_code, 2) << episode.output;
  EXPECT_NE(episode.output.find("--episode: expected an episode index"), std::string::npos)
      << episode.output;
  EXPECT_FALSE(fs::exists(dir + "/e.h5"));
  EXPECT_FALSE(fs::exists(dir + "/e.h5.parts"));
  const RunResult jobs =
      RunCli("dataset " + Scenario() + " --episodes 1 --jobs -1 --out " + dir + "/j.h5");
  EXPECT_EQ(jobs.exit_code, 2) << jobs.output;
  EXPECT_FALSE(fs::exists(dir + "/j.h5.parts"));
  const RunResult seed =
      RunCli("dataset " + Scenario() + " --episodes 1 --seed -1 --out " + dir + "/s.h5");
  EXPECT_EQ(seed.exit_code, 2) << seed.output;
  EXPECT_FALSE(fs::exists(dir + "/s.h5.parts"));
  // --export-coco needs pictures with the segmentation and keypoints labels: refused before
  // anything is simulated or written (scenarios/dataset_ur10_pair.yaml has no labels).
  for (const std::string images : {"", " --images"}) {
    const RunResult coco = RunCli("dataset " + Scenario() + " --episodes 1" + images +
                                  " --export-coco " + dir + "/coco --out " + dir + "/c.h5");
    EXPECT_EQ(coco.exit_code, 2) << coco.output;
    EXPECT_NE(coco.output.find("--export-coco: needs --images and the labels"), std::string::npos)
        << coco.output;
    EXPECT_FALSE(fs::exists(dir + "/c.h5"));
    EXPECT_FALSE(fs::exists(dir + "/c.h5.parts"));
    EXPECT_FALSE(fs::exists(dir + "/coco"));
  }
}

}  // namespace
}  // namespace kinecal::testing
