#include "kinecal/process.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "kinecal_testing.h"

namespace kinecal {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Process, FindExecutableSearchesPathAndTakesAPathAsItIs) {
  std::string path;
  ASSERT_TRUE(FindExecutable("sh", &path));
  EXPECT_EQ(fs::path(path).filename(), "sh");
  EXPECT_TRUE(FindExecutable("/bin/sh", &path));
  EXPECT_EQ(path, "/bin/sh");
  EXPECT_FALSE(FindExecutable("kinecal-no-such-program", &path));
  EXPECT_FALSE(FindExecutable("/nonexistent/sh", &path));
  EXPECT_FALSE(FindExecutable("", &path));
}

TEST(Process, ArgumentsReachTheProgramAsTextNeverAsShellCode) {
  const fs::path dir = testing::FreshTempDir("process_args");
  const std::string hostile = "x; touch PWNED_1 && echo $(touch PWNED_2) `touch PWNED_3`\n'\"\\";
  const int rc = RunProgram({"printf", "%s", hostile},
                            {dir.string(), (dir / "out.log").string()});
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(Slurp(dir / "out.log"), hostile);
  for (const char* f : {"PWNED_1", "PWNED_2", "PWNED_3"}) EXPECT_FALSE(fs::exists(dir / f)) << f;
}

TEST(Process, RunsInTheWorkingDirectoryAndReportsTheExitStatus) {
  const fs::path dir = testing::FreshTempDir("process_cwd");
  EXPECT_EQ(RunProgram({"touch", "made_here"}, {dir.string(), ""}), 0);
  EXPECT_TRUE(fs::exists(dir / "made_here"));
  EXPECT_EQ(RunProgram({"sh", "-c", "exit 7"}), 7);
  EXPECT_EQ(RunProgram({"kinecal-no-such-program"}), -1);
  EXPECT_EQ(RunProgram({}), -1);
  EXPECT_EQ(RunProgram({"sh", "-c", "kill -9 $$"}), -1);  // killed by a signal
  EXPECT_NE(RunProgram({"true"}, {(dir / "missing").string(), ""}), 0);  // no such folder
}

TEST(Process, OutputIsAppendedToTheLogAndStdoutAndStderrBothGoThere) {
  const fs::path dir = testing::FreshTempDir("process_log");
  const std::string log = (dir / "run.log").string();
  ASSERT_EQ(RunProgram({"sh", "-c", "echo out; echo err >&2"}, {"", log}), 0);
  ASSERT_EQ(RunProgram({"sh", "-c", "echo again"}, {"", log}), 0);
  EXPECT_EQ(Slurp(log), "out\nerr\nagain\n");
}

TEST(Process, TheLogIsNeverWrittenThroughASymlink) {
  const fs::path dir = testing::FreshTempDir("process_symlink");
  const fs::path target = dir / "victim";
  { std::ofstream(target) << "keep"; }
  fs::create_symlink(target, dir / "run.log");
  EXPECT_NE(RunProgram({"echo", "clobber"}, {"", (dir / "run.log").string()}), 0);
  EXPECT_EQ(Slurp(target), "keep");
}

TEST(Process, ShellWordIsOneWordThatAShellGivesBackUnchanged) {
  EXPECT_EQ(ShellWord("scenarios/paper_ur10_pair.yaml"), "scenarios/paper_ur10_pair.yaml");
  EXPECT_EQ(ShellWord("it's"), "'it'\\''s'");
  EXPECT_EQ(ShellWord(""), "''");
  const fs::path dir = testing::FreshTempDir("process_shellword");
  for (const std::string& word : {std::string("a b"), std::string("x; touch PWNED"),
                                 std::string("$(touch PWNED)"), std::string("`touch PWNED`"),
                                 std::string("it's \\ \"q\"\n*?[x]~"), std::string("")}) {
    // What a person pasting the line gets: sh prints the word back, and runs nothing.
    const std::string log = (dir / "echo.log").string();
    std::remove(log.c_str());
    ASSERT_EQ(RunProgram({"sh", "-c", "printf %s " + ShellWord(word)}, {dir.string(), log}), 0);
    EXPECT_EQ(Slurp(log), word);
    EXPECT_FALSE(fs::exists(dir / "PWNED")) << word;
  }
}

}  // namespace
}  // namespace kinecal
