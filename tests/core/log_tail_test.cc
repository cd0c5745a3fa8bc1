#include "kinecal/log_tail.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include "kinecal/input_error.h"
#include "kinecal_testing.h"
#include "synthetic_cell.h"
#include "synthetic_session.h"

namespace kinecal {
namespace {

constexpr std::uint64_t kSeed = 99;

const char* kHeader = "timestamp actual_q_0 actual_q_1 actual_q_2 actual_q_3 actual_q_4 actual_q_5\n";

std::string Tmp(const std::string& name) { return ::testing::TempDir() + "/log_tail_" + name; }

// A fresh empty file.
std::string Fresh(const std::string& name) {
  const std::string path = Tmp(name);
  std::ofstream(path, std::ios::trunc).flush();
  return path;
}

void AppendText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::app | std::ios::binary);
  out << text;
}

void AppendRows(const JointLog& rows, JointLog* all) {
  all->t.insert(all->t.end(), rows.t.begin(), rows.t.end());
  all->q.insert(all->q.end(), rows.q.begin(), rows.q.end());
}

// Expects an InputError naming `path` at `line` (0: none) whose message contains `words`.
template <typename F>
void ExpectInputError(F&& f, const std::string& path, int line, const std::string& words) {
  try {
    f();
    FAIL() << "no InputError thrown";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(LogTailTest, PiecesOfAnyByteSizeGiveTheRowsOfTheWholeFile) {
  const RobotModel ur10 = RobotModel::FromUrdfFile(testing::SourcePath("models/ur10/ur10.urdf"));
  testing::SessionSpec spec;
  spec.distinct_poses = 3;
  spec.seed = kSeed;
  const testing::SyntheticSession s =
      testing::MakeSession(ur10, ur10, {testing::TrueT_M1_M2(), testing::TrueT_E1_E2()}, spec);
  for (const bool comma : {false, true}) {
    SCOPED_TRACE(comma ? "comma-separated" : "space-separated");
    // A comment, a blank line and a \r\n ending among the rows, as a recorder may write them.
    std::string text = testing::ToRtdeText(s.log1, comma);
    text.insert(text.find('\n') + 1, "# recorder restarted\n\n");
    const std::size_t third = text.find('\n', text.find('\n', text.find('\n') + 1) + 1);
    text.insert(third, "\r");
    const JointLog whole = ParseRtdeLog(text, "whole");
    const std::string path = Fresh(comma ? "pieces.csv" : "pieces.txt");
    RtdeLogTail tail(path);
    std::mt19937_64 rng(kSeed);
    std::uniform_int_distribution<std::size_t> piece(1, 300);
    JointLog followed;
    std::size_t written = 0;
    while (written < text.size()) {
      const std::size_t n = std::min(text.size() - written, piece(rng));
      AppendText(path, text.substr(written, n));
      written += n;
      const JointLog rows = tail.Poll();
      AppendRows(rows, &followed);
      // Only complete lines are rows: a line whose newline has not been written waits.
      EXPECT_EQ(tail.bytes(), written);
      // The header, the comment and the blank line are the first three lines.
      const long lines = std::count(text.begin(), text.begin() + written, '\n');
      EXPECT_EQ(static_cast<long>(followed.size()), std::max(0L, lines - 3));
    }
    AppendRows(tail.Finish(), &followed);
    EXPECT_EQ(followed.t, whole.t);
    ASSERT_EQ(followed.q.size(), whole.q.size());
    for (std::size_t i = 0; i < whole.size(); ++i) ASSERT_TRUE(followed.q[i] == whole.q[i]) << i;
    EXPECT_EQ(tail.rows(), whole.size());
  }
}

TEST(LogTailTest, AHeaderSplitAcrossPollsIsReadWhenItsLineIsComplete) {
  const std::string path = Fresh("split_header.txt");
  RtdeLogTail tail(path);
  EXPECT_EQ(tail.Poll().size(), 0u);  // an empty file: the recorder has not started
  AppendText(path, "timestamp actual_q_0 actual_q");
  EXPECT_EQ(tail.Poll().size(), 0u);  // half a header: no column is checked yet
  AppendText(path, "_1 actual_q_2 actual_q_3 actual_q_4 actual_q_5\n0.0 0 1 2 3 4 5\n0.008 0 1 2");
  const JointLog first = tail.Poll();
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first.q[0][5], 5.0);
  AppendText(path, " 3 4 5.5\n");
  const JointLog second = tail.Poll();
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second.t[0], 0.008);
  EXPECT_EQ(second.q[0][5], 5.5);
  EXPECT_EQ(tail.Finish().size(), 0u);
}

TEST(LogTailTest, ALastLineWithoutNewlineIsParsedAtTheEnd) {
  const std::string path = Fresh("no_newline.txt");
  AppendText(path, std::string(kHeader) + "0.0 0 1 2 3 4 5\n0.008 0 1 2 3 4 6");
  RtdeLogTail tail(path);
  EXPECT_EQ(tail.Poll().size(), 1u);
  const JointLog last = tail.Finish();
  ASSERT_EQ(last.size(), 1u);
  EXPECT_EQ(last.q[0][5], 6.0);
}

// Ending by a timeout: a last line without newline may be half written ("0.008 0 1 2" of
// "0.008 0 1 2 3 4 6"); it is left out, and its size and line are told.
TEST(LogTailTest, ALastLineWithoutNewlineCanBeLeftOut) {
  const std::string path = Fresh("left_out.txt");
  AppendText(path, std::string(kHeader) + "# a comment\n0.0 0 1 2 3 4 5\n0.008 0 1 2");
  RtdeLogTail tail(path);
  EXPECT_EQ(tail.Poll().size(), 1u);
  EXPECT_EQ(tail.Finish(RtdeLogTail::UnterminatedLine::kLeaveOut).size(), 0u);
  EXPECT_EQ(tail.left_out_bytes(), std::string("0.008 0 1 2").size());
  EXPECT_EQ(tail.left_out_line(), 4u);

  const std::string whole = Fresh("nothing_left_out.txt");
  AppendText(whole, std::string(kHeader) + "0.0 0 1 2 3 4 5\n");
  RtdeLogTail ended(whole);
  EXPECT_EQ(ended.Finish(RtdeLogTail::UnterminatedLine::kLeaveOut).size(), 1u);
  EXPECT_EQ(ended.left_out_bytes(), 0u);
}

TEST(LogTailTest, BadInputNamesTheLineOfTheWholeFile) {
  const std::string path = Fresh("bad_field.txt");
  RtdeLogTail tail(path);
  AppendText(path, std::string(kHeader) + "# a comment\n0.0 0 1 2 3 4 5\n");
  EXPECT_EQ(tail.Poll().size(), 1u);
  AppendText(path, "0.008 0 1 x 3 4 5\n");
  ExpectInputError([&] { tail.Poll(); }, path, 4, "field 'actual_q_2': not a number");

  const std::string backwards = Fresh("backwards.txt");
  RtdeLogTail tail2(backwards);
  AppendText(backwards, std::string(kHeader) + "1.0 0 1 2 3 4 5\n");
  EXPECT_EQ(tail2.Poll().size(), 1u);
  AppendText(backwards, "1.008 0 1 2 3 4 5\n0.5 0 1 2 3 4 5\n");
  ExpectInputError([&] { tail2.Poll(); }, backwards, 4, "field 'timestamp': timestamps go backwards");

  const std::string missing = Fresh("missing_column.txt");
  RtdeLogTail tail3(missing);
  AppendText(missing, "timestamp actual_q_0\n");
  ExpectInputError([&] { tail3.Poll(); }, missing, 1, "field 'actual_q_1': missing column");

  const std::string empty = Fresh("header_only.txt");
  RtdeLogTail tail4(empty);
  AppendText(empty, kHeader);
  EXPECT_EQ(tail4.Poll().size(), 0u);
  ExpectInputError([&] { tail4.Finish(); }, empty, 1, "empty log: no data rows");

  ExpectInputError([&] { RtdeLogTail absent(Tmp("absent.txt")); }, Tmp("absent.txt"), 0,
                   "cannot open");
}

TEST(LogTailTest, AFileThatShrinksOrIsReplacedIsRefused) {
  const std::string path = Fresh("shrinks.txt");
  RtdeLogTail tail(path);
  AppendText(path, std::string(kHeader) + "0.0 0 1 2 3 4 5\n0.008 0 1 2 3 4 5\n");
  EXPECT_EQ(tail.Poll().size(), 2u);
  ASSERT_EQ(::truncate(path.c_str(), 20), 0);
  ExpectInputError([&] { tail.Poll(); }, path, 0,
                   "truncated or rotated: follow needs an append-only log");

  const std::string rotated = Fresh("rotated.txt");
  RtdeLogTail tail2(rotated);
  AppendText(rotated, std::string(kHeader) + "0.0 0 1 2 3 4 5\n");
  EXPECT_EQ(tail2.Poll().size(), 1u);
  // The recorder starts a new file under the same name (longer than the old one).
  const std::string fresh = Fresh("rotated_new.txt");
  AppendText(fresh, std::string(kHeader) + "5.0 0 1 2 3 4 5\n5.008 0 1 2 3 4 5\n");
  ASSERT_EQ(std::rename(fresh.c_str(), rotated.c_str()), 0);
  ExpectInputError([&] { tail2.Poll(); }, rotated, 0, "truncated or rotated");
}

}  // namespace
}  // namespace kinecal
