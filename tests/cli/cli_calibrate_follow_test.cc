// End-to-end tests of `kinecal calibrate --follow`: a writer appends a session's two RTDE logs
// at an accelerated 125 Hz pace while kinecal follows them.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "cli_testing.h"
#include "kinecal/pipeline_config.h"
#include "kinecal/uncertainty.h"
#include "kinecal_testing.h"
#include "synthetic_cell.h"
#include "synthetic_session.h"

namespace kinecal {
namespace {

constexpr std::uint64_t kSeed = 1601;
// The writer appends this many rows' worth of bytes per robot every kWriterPeriod: 25 rows per
// 10 ms is 20 times the recorder's 125 Hz.
constexpr std::size_t kRowsPerWrite = 25;
constexpr std::chrono::milliseconds kWriterPeriod{10};

std::string Ur10Urdf() { return testing::SourcePath("models/ur10/ur10.urdf"); }
std::string Robots() { return " --robot1 " + Ur10Urdf() + " --robot2 " + Ur10Urdf(); }

struct Texts {
  std::string log1, log2;
};

const Texts& SessionTexts() {
  static const Texts texts = [] {
    const RobotModel ur10 = RobotModel::FromUrdfFile(Ur10Urdf());
    testing::SessionSpec spec;
    spec.seed = kSeed;
    const testing::SyntheticSession s =
        testing::MakeSession(ur10, ur10, {testing::TrueT_M1_M2(), testing::TrueT_E1_E2()}, spec);
    return Texts{testing::ToRtdeText(s.log1), testing::ToRtdeText(s.log2, true)};
  }();
  return texts;
}

void WriteWhole(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// Appends both texts to their (existing, empty) files in pieces that end anywhere in a line,
// at the pace above, until done or `stop_at` bytes of log 1 were written (then it stops).
class Writer {
 public:
  Writer(const std::string& path1, const std::string& path2, std::size_t stop_at = 0)
      : thread_([=] { Run(path1, path2, stop_at); }) {}
  ~Writer() { Join(); }
  void Join() {
    if (thread_.joinable()) thread_.join();
  }
  bool done() const { return done_.load(); }

 private:
  void Run(const std::string& path1, const std::string& path2, std::size_t stop_at) {
    const Texts& t = SessionTexts();
    std::ofstream out1(path1, std::ios::app | std::ios::binary);
    std::ofstream out2(path2, std::ios::app | std::ios::binary);
    const std::size_t row = t.log1.size() / std::count(t.log1.begin(), t.log1.end(), '\n');
    // A piece that is not a whole number of rows: the last line of most writes is partial.
    const std::size_t piece = kRowsPerWrite * row + row / 3;
    std::size_t at1 = 0, at2 = 0;
    while ((at1 < t.log1.size() || at2 < t.log2.size()) && (stop_at == 0 || at1 < stop_at)) {
      const std::size_t n1 = std::min(piece, t.log1.size() - at1);
      out1.write(t.log1.data() + at1, static_cast<std::streamsize>(n1)).flush();
      at1 += n1;
      const std::size_t n2 = std::min(piece, t.log2.size() - at2);
      out2.write(t.log2.data() + at2, static_cast<std::streamsize>(n2)).flush();
      at2 += n2;
      std::this_thread::sleep_for(kWriterPeriod);
    }
    done_.store(true);
  }

  std::atomic<bool> done_{false};
  std::thread thread_;
};

// Two empty log files for a writer; returns " --log1 A --log2 B".
std::string EmptyLogs(const std::string& stem, std::string* path1, std::string* path2) {
  *path1 = testing::Tmp(stem + "_robot1.txt");
  *path2 = testing::Tmp(stem + "_robot2.csv");
  WriteWhole(*path1, "");
  WriteWhole(*path2, "");
  return " --log1 " + *path1 + " --log2 " + *path2;
}

// kinecal started with fork/exec (so that the test can signal it), its output read as it comes.
class Child {
 public:
  explicit Child(const std::string& args) {
    int fds[2];
    EXPECT_EQ(::pipe(fds), 0);
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(fds[1], STDOUT_FILENO);
      ::dup2(fds[1], STDERR_FILENO);
      ::close(fds[0]);
      ::close(fds[1]);
      const std::string cmd = "exec " + std::string(KINECAL_CLI) + " " + args;
      ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(fds[1]);
    fd_ = fds[0];
  }
  ~Child() {
    if (fd_ >= 0) ::close(fd_);
  }

  // Reads output until it contains `text` or `timeout` passes; returns whether it does.
  bool ReadUntil(const std::string& text, std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (output_.find(text) == std::string::npos) {
      if (std::chrono::steady_clock::now() > end || !ReadSome(100)) return false;
    }
    return true;
  }
  // Reads to the end and returns the exit code (-1: not a normal exit).
  int Wait() {
    while (ReadSome(1000)) {
    }
    int status = 0;
    ::waitpid(pid_, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  void Signal(int sig) { ::kill(pid_, sig); }
  const std::string& output() const { return output_; }

 private:
  // False at the end of the output.
  bool ReadSome(int timeout_ms) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return true;  // nothing yet
    char buf[4096];
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n <= 0) return false;
    output_.append(buf, static_cast<std::size_t>(n));
    return true;
  }

  pid_t pid_ = -1;
  int fd_ = -1;
  std::string output_;
};

// The predicted std [mm], [deg] of T_M1_M2 on every line "poses N: std T_M1_M2 X mm, Y deg; ...".
std::vector<std::pair<double, double>> PrintedStds(const std::string& output) {
  std::vector<std::pair<double, double>> stds;
  const std::regex line(R"(poses \d+: std T_M1_M2 ([0-9.e+-]+) mm, ([0-9.e+-]+) deg)");
  for (auto it = std::sregex_iterator(output.begin(), output.end(), line);
       it != std::sregex_iterator(); ++it) {
    stds.emplace_back(std::stod((*it)[1]), std::stod((*it)[2]));
  }
  return stds;
}

// `j` without its wall times (the kinematic model's summary has one), which no two runs share.
nlohmann::json WithoutWallTimes(nlohmann::json j) {
  if (j.is_object()) {
    j.erase("wall_time_s");
    for (auto& [key, value] : j.items()) value = WithoutWallTimes(value);
  } else if (j.is_array()) {
    for (auto& value : j) value = WithoutWallTimes(value);
  }
  return j;
}

// The batch result on the complete files, and the followed result of the same files written
// while kinecal reads them, with a target never met: the end of input is the idle time, exit 3,
// and result.json is the batch's (apart from wall times), for both models.
TEST(CliCalibrateFollowTest, FollowingTheGrowingLogsToTheirEndGivesTheBatchResult) {
  const Texts& t = SessionTexts();
  WriteWhole(testing::Tmp("follow_whole1.txt"), t.log1);
  WriteWhole(testing::Tmp("follow_whole2.csv"), t.log2);
  for (const std::string model : {"rigid", "kinematic"}) {
    SCOPED_TRACE(model);
    const std::string batch_out = testing::Tmp("follow_batch_" + model + ".json");
    const testing::RunResult batch = testing::RunCli(
        "calibrate" + Robots() + " --model " + model + " --log1 " +
        testing::Tmp("follow_whole1.txt") + " --log2 " + testing::Tmp("follow_whole2.csv") +
        " --out " + batch_out);
    ASSERT_EQ(batch.exit_code, 0) << batch.output;

    std::string path1, path2;
    const std::string logs = EmptyLogs("follow_end_" + model, &path1, &path2);
    const std::string out = testing::Tmp("follow_end_" + model + ".json");
    std::remove(out.c_str());
    Writer writer(path1, path2);
    const testing::RunResult r = testing::RunCli(
        "calibrate" + Robots() + logs + " --model " + model +
        " --follow --target-mm 1e-9 --target-deg 1e-9 --poll-s 0.05 --idle-s 3 --out " + out);
    writer.Join();
    EXPECT_EQ(r.exit_code, 3) << r.output;
    EXPECT_NE(r.output.find("the logs ended before the target was met"), std::string::npos)
        << r.output;
    // A line per new pose while the logs grew, with the predicted std.
    EXPECT_GE(PrintedStds(r.output).size(), 3u) << r.output;
    EXPECT_NE(r.output.find("not yet"), std::string::npos) << r.output;
    ASSERT_TRUE(testing::Exists(out)) << r.output;
    const nlohmann::json b = ReadJson(batch_out);
    const nlohmann::json f = ReadJson(out);
    EXPECT_EQ(f["model"], model);
    EXPECT_EQ(f["T_M1_M2"], b["T_M1_M2"]);
    EXPECT_EQ(WithoutWallTimes(f), WithoutWallTimes(b))
        << "followed:\n" << f.dump(1) << "\nbatch:\n" << b.dump(1);
  }
}

// A target that the first poses do not meet and later ones do: "not yet" lines, then "target
// met", the result written, exit 0 before the logs end.
TEST(CliCalibrateFollowTest, ATargetMetOnTheWayExitsZeroWithTheResultSoFar) {
  // The stds the poses give, from a run to the end with a target never met.
  std::string path1, path2;
  std::string logs = EmptyLogs("follow_probe", &path1, &path2);
  std::vector<std::pair<double, double>> stds;
  {
    Writer writer(path1, path2);
    const testing::RunResult probe = testing::RunCli(
        "calibrate" + Robots() + logs + " --follow --target-mm 1e-9 --target-deg 1e-9 --poll-s 0.05 --idle-s 3");
    ASSERT_EQ(probe.exit_code, 3) << probe.output;
    stds = PrintedStds(probe.output);
  }
  ASSERT_GE(stds.size(), 3u);
  double deg = 0;
  for (const auto& s : stds) deg = std::max(deg, s.second);
  // Between the first and the best translation std: not met at first, met before the end.
  double best_mm = stds.front().first;
  for (const auto& s : stds) best_mm = std::min(best_mm, s.first);
  ASSERT_GT(stds.front().first, best_mm) << "more poses did not make T_M1_M2 better determined";
  // The target bounds the error: kErrorBoundFactor times the std must be within it.
  const double target_mm = kErrorBoundFactor * 0.5 * (stds.front().first + best_mm);

  logs = EmptyLogs("follow_met", &path1, &path2);
  const std::string out = testing::Tmp("follow_met.json");
  std::remove(out.c_str());
  Writer writer(path1, path2);
  const testing::RunResult r = testing::RunCli(
      "calibrate" + Robots() + logs + " --follow --poll-s 0.05 --target-mm " +
      std::to_string(target_mm) + " --target-deg " + std::to_string(2 * kErrorBoundFactor * deg) +
      " --out " + out);
  writer.Join();
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("target met with"), std::string::npos) << r.output;
  const std::vector<std::pair<double, double>> seen = PrintedStds(r.output);
  ASSERT_GE(seen.size(), 2u) << r.output;
  EXPECT_GT(kErrorBoundFactor * seen.front().first, target_mm);
  EXPECT_LE(kErrorBoundFactor * seen.back().first, target_mm);
  EXPECT_NE(r.output.find(": not yet"), std::string::npos) << r.output;
  ASSERT_TRUE(testing::Exists(out)) << r.output;
  const nlohmann::json j = ReadJson(out);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_LT(j["pipeline"]["raw_robot1"].get<int>(),
            std::count(SessionTexts().log1.begin(), SessionTexts().log1.end(), '\n') - 1)
      << "it stopped before the end of the log";
}

// --advise: after every new pose short of the target, the advice for the next one.
TEST(CliCalibrateFollowTest, AdviseSaysWhereToGoAfterEveryPose) {
  std::string path1, path2;
  const std::string logs = EmptyLogs("follow_advise", &path1, &path2);
  Writer writer(path1, path2);
  const testing::RunResult r = testing::RunCli(
      "calibrate" + Robots() + logs +
      " --follow --advise --target-mm 1e-9 --target-deg 1e-9 --poll-s 0.05 --idle-s 3");
  writer.Join();
  EXPECT_EQ(r.exit_code, 3) << r.output;
  const std::size_t lines = PrintedStds(r.output).size();
  ASSERT_GE(lines, 3u) << r.output;
  std::size_t advice = 0;
  const std::regex next(R"(\n  next: (rotate the coupler|move|stay))");
  for (auto it = std::sregex_iterator(r.output.begin(), r.output.end(), next);
       it != std::sregex_iterator(); ++it) {
    ++advice;
  }
  // One per line while the logs grew (the last line, at the end of input, gets none).
  EXPECT_GE(advice, lines - 1) << r.output;
  EXPECT_EQ(testing::RunCli("calibrate" + Robots() + logs + " --advise").exit_code, 2);
}

// Ctrl-C: the result so far is written, exit 130.
TEST(CliCalibrateFollowTest, SigintWritesTheResultSoFarAndExits130) {
  std::string path1, path2;
  const std::string logs = EmptyLogs("follow_sigint", &path1, &path2);
  const std::string out = testing::Tmp("follow_sigint.json");
  std::remove(out.c_str());
  // The writer stops half way: the recording goes on, nothing ends the follow but Ctrl-C.
  Writer writer(path1, path2, SessionTexts().log1.size() / 2);
  Child child("calibrate" + Robots() + logs +
              " --follow --target-mm 1e-9 --target-deg 1e-9 --poll-s 0.05 --out " + out);
  // Once a line with a predicted std is out (at least solve.min_poses poses).
  ASSERT_TRUE(child.ReadUntil("relative flange pose", std::chrono::seconds(60))) << child.output();
  writer.Join();
  EXPECT_FALSE(testing::Exists(out));
  child.Signal(SIGINT);
  EXPECT_EQ(child.Wait(), 130) << child.output();
  EXPECT_NE(child.output().find("interrupted: poses "), std::string::npos) << child.output();
  ASSERT_TRUE(testing::Exists(out)) << child.output();
  const nlohmann::json j = ReadJson(out);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_GE(j["pipeline"]["used"].get<int>(), kDefaultMinPoses);
}

// The rigid model on arms whose kinematics deviate: its residuals are far above the noise, so no
// std bounds the error and the line says why the target is never met.
TEST(CliCalibrateFollowTest, AModelThatDoesNotFitNeverMeetsTheTargetAndSaysSo) {
  const RobotModel ur10 = RobotModel::FromUrdfFile(Ur10Urdf());
  std::mt19937_64 rng(kSeed);
  const RobotModel arm1 = ur10.WithDhDeltas(testing::DrawUrDeviations(0.4e-3, 0.8e-3, rng));
  const RobotModel arm2 = ur10.WithDhDeltas(testing::DrawUrDeviations(0.4e-3, 0.8e-3, rng));
  testing::SessionSpec spec;
  spec.seed = kSeed;
  const testing::SyntheticSession s =
      testing::MakeSession(arm1, arm2, {testing::TrueT_M1_M2(), testing::TrueT_E1_E2()}, spec);
  const std::string path1 = testing::Tmp("follow_deviated1.txt");
  const std::string path2 = testing::Tmp("follow_deviated2.txt");
  WriteWhole(path1, testing::ToRtdeText(s.log1));
  WriteWhole(path2, testing::ToRtdeText(s.log2));
  // A target that the std alone would meet: 1 m, 10 deg.
  const testing::RunResult r =
      testing::RunCli("calibrate" + Robots() + " --log1 " + path1 + " --log2 " + path2 +
                      " --follow --target-mm 1000 --target-deg 10 --poll-s 0.05 --idle-s 0.2");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("not yet (the model does not fit: variance factor"), std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("target met"), std::string::npos) << r.output;
}

// Logs that stop growing in the middle of a line (a recorder paused mid-write for longer than
// --idle-s): the half line is left out with a note naming it, not parsed as a short row; the
// result is the batch result on the complete lines.
TEST(CliCalibrateFollowTest, AHalfWrittenLastLineAtTheEndIsLeftOutWithANote) {
  const Texts& t = SessionTexts();
  const std::string path1 = testing::Tmp("follow_half1.txt");
  const std::string path2 = testing::Tmp("follow_half2.csv");
  WriteWhole(path1, t.log1 + "1e9 0 0");
  WriteWhole(path2, t.log2);
  const std::string whole1 = testing::Tmp("follow_half_whole1.txt");
  WriteWhole(whole1, t.log1);
  const std::string batch_out = testing::Tmp("follow_half_batch.json");
  ASSERT_EQ(testing::RunCli("calibrate" + Robots() + " --log1 " + whole1 + " --log2 " + path2 +
                            " --out " + batch_out)
                .exit_code,
            0);
  const std::string out = testing::Tmp("follow_half.json");
  std::remove(out.c_str());
  const testing::RunResult r = testing::RunCli(
      "calibrate" + Robots() + " --log1 " + path1 + " --log2 " + path2 +
      " --follow --target-mm 1e-9 --target-deg 1e-9 --poll-s 0.05 --idle-s 0.2 --out " + out);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  const long half_line = std::count(t.log1.begin(), t.log1.end(), '\n') + 1;
  EXPECT_NE(r.output.find(path1 + ":" + std::to_string(half_line) +
                          ": the last line has no newline after 0.2 s without growth"),
            std::string::npos)
      << r.output;
  ASSERT_TRUE(testing::Exists(out)) << r.output;
  EXPECT_EQ(ReadJson(out)["T_M1_M2"], ReadJson(batch_out)["T_M1_M2"]);
}

TEST(CliCalibrateFollowTest, FollowOptionsAreCheckedAndConflictsAreExitTwo) {
  std::string path1, path2;
  const std::string logs = EmptyLogs("follow_bad", &path1, &path2);
  const struct {
    std::string args, expected;
  } cases[] = {
      {logs + " --follow --poll-s 0", "--poll-s: must be a number > 0"},
      {logs + " --follow --idle-s -1", "--idle-s: must be a number >= 0"},
      {logs + " --follow --target-mm -0.1", "--target-mm: must be a number > 0"},
      {logs + " --target-mm 0.1", "--target-mm: only with --follow"},
      {" --log " + path1 + " --follow", "--follow: reads two RTDE logs"},
      {logs + " --eval-log1 " + path1 + " --eval-log2 " + path2 + " --follow",
       "--follow: has no evaluation session"},
      {" --follow", "--follow: needs the logs being recorded"},
      {" --log1 " + testing::Tmp("follow_absent.txt") + " --log2 " + path2 + " --follow",
       "follow_absent.txt: cannot open"},
  };
  for (const auto& c : cases) {
    const testing::RunResult r = testing::RunCli("calibrate" + Robots() + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.args << "\n" << r.output;
  }
  // A log that goes bad while followed: its line, exit 2, no result.
  const std::string out = testing::Tmp("follow_bad.json");
  std::remove(out.c_str());
  const std::string& log1 = SessionTexts().log1;
  const std::string head1 = log1.substr(0, log1.find('\n', 2000) + 1);
  const std::string& log2 = SessionTexts().log2;
  WriteWhole(path1, head1 + "1e9 0 0 x\n");
  WriteWhole(path2, log2.substr(0, log2.find('\n', 2000) + 1));
  const testing::RunResult r = testing::RunCli("calibrate" + Robots() + logs +
                                               " --follow --idle-s 0.2 --poll-s 0.05 --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  const long bad_line = std::count(head1.begin(), head1.end(), '\n') + 1;
  EXPECT_NE(r.output.find(path1 + ":" + std::to_string(bad_line) + ": field 'target_q_3': short row"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(testing::Exists(out));
}

}  // namespace
}  // namespace kinecal
