#include "kinecal/render/snapshots.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"
#include "kinecal/render/png_io.h"
#include "kinecal/render/render_error.h"
#include "render_testing.h"

namespace kinecal::render {
namespace {

namespace fs = std::filesystem;

// The paper scenario shortened to a few poses (like tests/sim's ShortScenario).
sim::Scenario ShortPaper() {
  sim::Scenario s = sim::LoadScenario(testing::PaperScenarioPath());
  s.op.calibration.poses = 2;
  s.op.evaluation.poses = 1;
  s.op.move_s = 0.6;
  s.op.hold_s = 0.1;
  s.op.dwell_s = 0.4;
  return s;
}

// Small pictures from the default camera into a fresh temporary directory.
SnapshotOptions SmallPictures(const sim::Scenario& s, const std::string& dir_name) {
  SnapshotOptions o;
  o.dir = ::testing::TempDir() + "/" + dir_name;
  fs::remove_all(o.dir);
  o.cameras = {DefaultCamera(s)};
  o.render.width = testing::kTestWidth;
  o.render.height = testing::kTestHeight;
  o.render.samples = 0;
  return o;
}

// Simulates `s` with `recorder` attached (no trajectory: the pictures are what is tested).
sim::SimulationResult SimulateWith(const sim::Scenario& s, SnapshotRecorder* recorder) {
  sim::SimulateOptions options;
  options.record_trajectory = false;
  recorder->Attach(&options);
  return sim::Simulate(s, options);
}

TEST(Snapshots, FileNames) {
  EXPECT_EQ(SnapshotFileName("calibration", 3, "front"), "calibration_pose03_front.png");
  EXPECT_EQ(SnapshotFileName("evaluation", 20, "top"), "evaluation_pose20_top.png");
}

TEST(Snapshots, OnePictureAtEveryStationaryPoseAndAFrameSequence) {
  const sim::Scenario s = ShortPaper();
  SnapshotOptions o = SmallPictures(s, "snapshots_test");
  constexpr double kFps = 2.0;
  o.frame_rate_hz = kFps;
  setenv("PATH", "/nonexistent", 1);  // no ffmpeg: frames only, and a note saying so
  SnapshotRecorder recorder(s, o);
  const sim::SimulationResult result = SimulateWith(s, &recorder);
  ASSERT_EQ(result.status, sim::SimStatus::kOk) << result.message;
  const SnapshotSummary summary = recorder.Finish();
  const int stationary =
      static_cast<int>(result.calibration.stationary.size() + result.evaluation.stationary.size());
  EXPECT_EQ(stationary, 3);
  EXPECT_EQ(summary.snapshots, stationary);
  for (const sim::StationaryInterval& i : result.calibration.stationary) {
    const Image im =
        ReadPng(o.dir + "/snapshots/" + SnapshotFileName("calibration", i.target, "default"));
    EXPECT_EQ(im.width, testing::kTestWidth);
  }
  EXPECT_TRUE(fs::exists(o.dir + "/snapshots/" + SnapshotFileName("evaluation", 0, "default")));
  // Frames at the session start and every 1 / kFps of simulated time after it.
  const int expected_frames = static_cast<int>(result.calibration.sim_time_s * kFps + 1e-9) + 1 +
                              static_cast<int>(result.evaluation.sim_time_s * kFps + 1e-9) + 1;
  EXPECT_EQ(summary.frames, expected_frames);
  EXPECT_TRUE(fs::exists(o.dir + "/frames/calibration/default/frame_00000.png"));
  EXPECT_TRUE(summary.videos.empty());
  EXPECT_NE(summary.video_note.find("ffmpeg"), std::string::npos);
  EXPECT_EQ(FindFfmpeg(), "");
}

TEST(Snapshots, ImageSizeIsCheckedAtOnce) {
  const sim::Scenario s = ShortPaper();
  SnapshotOptions o = SmallPictures(s, "snapshots_size_test");
  o.render.width = CellRenderer::kMaxImageSide + 1;
  EXPECT_THROW(SnapshotRecorder(s, o), std::invalid_argument);
}

// A camera that tracks a body the scene does not have is bad input of the scenario, found before
// the simulation runs (it was a RenderError from Finish, after the whole simulation).
TEST(Snapshots, ACameraTrackingAnUnknownBodyIsInputErrorBeforeAnythingRuns) {
  const sim::Scenario s = ShortPaper();
  SnapshotOptions o = SmallPictures(s, "snapshots_bad_body_test");
  o.cameras[0].name = "tracker";
  o.cameras[0].line = 42;
  o.cameras[0].lookat_body = "no_such_body";
  try {
    SnapshotRecorder recorder(s, o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 42);
    EXPECT_EQ(e.field(), "cameras.tracker.lookat_body");
    EXPECT_NE(std::string(e.what()).find("no body 'no_such_body'"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(o.dir));
}

// What goes wrong on the render thread (here: a snapshot's name is taken by a directory, so its
// PNG cannot be written) comes back from Finish, and the simulation is not disturbed.
TEST(Snapshots, ErrorsOfTheRenderThreadAreRethrownByFinish) {
  const sim::Scenario s = ShortPaper();
  SnapshotOptions o = SmallPictures(s, "snapshots_render_error_test");
  for (int pose = 0; pose < s.op.calibration.poses; ++pose) {
    fs::create_directories(o.dir + "/snapshots/" + SnapshotFileName("calibration", pose, "default"));
  }
  SnapshotRecorder recorder(s, o);
  ASSERT_EQ(SimulateWith(s, &recorder).status, sim::SimStatus::kOk);
  try {
    recorder.Finish();
    FAIL() << "expected an error from the render thread";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("calibration_pose0"), std::string::npos) << e.what();
  }
}

// With an ffmpeg on PATH the frame sequences become MP4s: a stand-in ffmpeg that records its
// arguments and writes the output file checks the call without needing the real one.
TEST(Snapshots, FrameSequencesAreEncodedWhenFfmpegIsOnPath) {
  const std::string bin = ::testing::TempDir() + "/snapshots_fake_bin";
  fs::create_directories(bin);
  const std::string fake = bin + "/ffmpeg";
  std::ofstream(fake) << "#!/bin/sh\necho \"$@\" > \"$(dirname \"$0\")/args\"\n"
                         "for last in \"$@\"; do :; done\necho mp4 > \"$last\"\n";
  fs::permissions(fake, fs::perms::owner_all);
  setenv("PATH", (bin + ":/usr/bin:/bin").c_str(), 1);
  EXPECT_EQ(FindFfmpeg(), fake);

  const sim::Scenario s = ShortPaper();
  SnapshotOptions o = SmallPictures(s, "snapshots_video_test");
  o.stationary = false;
  o.frame_rate_hz = 1.0;
  SnapshotRecorder recorder(s, o);
  ASSERT_EQ(SimulateWith(s, &recorder).status, sim::SimStatus::kOk);
  const SnapshotSummary summary = recorder.Finish();
  EXPECT_EQ(summary.snapshots, 0);
  EXPECT_FALSE(fs::exists(o.dir + "/snapshots"));
  ASSERT_EQ(summary.videos.size(), 2u) << summary.video_note;
  EXPECT_EQ(summary.videos[0], o.dir + "/frames/calibration_default.mp4");
  EXPECT_TRUE(fs::exists(summary.videos[1]));
  std::ifstream args(bin + "/args");
  std::string line;
  std::getline(args, line);
  EXPECT_NE(line.find("-framerate 1 -i " + o.dir + "/frames/evaluation/default/frame_%05d.png"),
            std::string::npos)
      << line;
}

// The real ffmpeg (scripts/install-deps installs it): the frame sequences become H.264 MP4s
// with one video frame per PNG.
TEST(Snapshots, FrameSequencesBecomePlayableMp4sWithTheRealFfmpeg) {
  if (FindFfmpeg().empty()) GTEST_SKIP() << "ffmpeg is not on PATH";
  const sim::Scenario s = ShortPaper();
  SnapshotOptions o = SmallPictures(s, "snapshots_real_ffmpeg_test");
  o.stationary = false;
  o.frame_rate_hz = 4.0;
  SnapshotRecorder recorder(s, o);
  ASSERT_EQ(SimulateWith(s, &recorder).status, sim::SimStatus::kOk);
  const SnapshotSummary summary = recorder.Finish();
  ASSERT_EQ(summary.videos.size(), 2u) << summary.video_note;
  const std::string video = o.dir + "/frames/calibration_default.mp4";
  const std::string bytes = ReadFile(video);
  ASSERT_GT(bytes.size(), 12u);
  EXPECT_EQ(bytes.substr(4, 4), "ftyp");  // an ISO base media (MP4) file
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(o.dir + "/frames/calibration/default")) {
    pngs += e.path().extension() == ".png";
  }
  const std::string probe = "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                            "stream=codec_name,width,height,nb_read_frames -of csv=p=0 " +
                            video + " 2>&1";
  FILE* pipe = popen(probe.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char line[256] = "";
  const bool got = fgets(line, sizeof line, pipe) != nullptr;
  pclose(pipe);
  ASSERT_TRUE(got) << "no output from: " << probe;
  EXPECT_EQ(std::string(line), "h264," + std::to_string(testing::kTestWidth) + "," +
                                   std::to_string(testing::kTestHeight) + "," +
                                   std::to_string(pngs) + "\n");
}

}  // namespace
}  // namespace kinecal::render
