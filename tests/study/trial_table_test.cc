// Tests of the trial table: CSV round trip, quoting, and the append-only log's resume rules.
#include "kinecal/study/trial_table.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"
#include "study_testing.h"

namespace kinecal::study {
namespace {

TrialRow Row(int point, int trial) {
  TrialRow r;
  r.point = point;
  r.trial = trial;
  r.sweep = {"1e-5", "refined"};
  r.seed = 0xfedcba9876543210ULL;
  r.status = "ok";
  for (int i = 0; i < kNumberColumns; ++i) r.numbers[i] = 0.1 * (i + 1) + 1e-17 * point;
  r.numbers[3] = 1.0 / 3.0;
  r.sim_wall_s = 0.25;
  r.trial_wall_s = 0.5;
  return r;
}

TEST(CsvLine, RoundTripsBitExactly) {
  TrialRow r = Row(3, 4);
  r.status = "degenerate";
  r.message = "only 2 poses, \"too few\",\nadd poses";
  r.numbers[0] = std::nan("");
  TrialRow back;
  ASSERT_TRUE(ParseCsvLine(CsvLine(r), 2, &back));
  EXPECT_EQ(back.point, 3);
  EXPECT_EQ(back.trial, 4);
  EXPECT_EQ(back.sweep, r.sweep);
  EXPECT_EQ(back.seed, r.seed);
  EXPECT_EQ(back.message, "only 2 poses, \"too few\", add poses");
  EXPECT_TRUE(std::isnan(back.numbers[0]));
  for (int i = 1; i < kNumberColumns; ++i) EXPECT_EQ(back.numbers[i], r.numbers[i]);
  EXPECT_EQ(CsvLine(back), CsvLine(r));
  const std::string line = CsvLine(r);
  EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1);
}

TEST(CsvLine, RejectsWrongFieldCounts) {
  TrialRow back;
  EXPECT_FALSE(ParseCsvLine(CsvLine(Row(0, 0)), 1, &back));
  EXPECT_FALSE(ParseCsvLine("1,2,3", 0, &back));
  EXPECT_EQ(CsvHeader({"a", "b"}).rfind("point,trial,a,b,seed,status,message,err_M_mm", 0), 0u);
}

// A point or trial beyond int's range used to wrap (4294967296 read as point 0).
TEST(CsvLine, RejectsIndicesBeyondInt) {
  const std::string line = CsvLine(Row(0, 0));
  TrialRow back;
  EXPECT_FALSE(ParseCsvLine("4294967296" + line.substr(1), 2, &back));
  EXPECT_FALSE(ParseCsvLine("0,2147483648" + line.substr(3), 2, &back));
  EXPECT_TRUE(ParseCsvLine("2147483647" + line.substr(1), 2, &back));
  EXPECT_EQ(back.point, 2147483647);
}

TEST(TrialLog, CutsATornLineAndNeverDuplicates) {
  const std::string dir = testing::FreshDir("trial_log");
  const std::string path = dir + "/trials.csv";
  const std::string header = CsvHeader({"k1", "k2"});
  {
    TrialLog log(path, header, 2);
    log.Append(Row(0, 0));
    log.Append(Row(0, 1));
    log.Append(Row(0, 1));  // a duplicate is not written
  }
  // A kill in the middle of a write leaves a torn last line.
  const std::string torn = CsvLine(Row(1, 0)).substr(0, 20);
  std::ofstream(path, std::ios::app) << torn;
  TrialLog log(path, header, 2);
  EXPECT_EQ(log.existing().size(), 2u);
  EXPECT_EQ(log.torn_bytes(), torn.size());
  EXPECT_TRUE(log.Has(0, 1));
  EXPECT_FALSE(log.Has(1, 0));
  log.Append(Row(1, 0));
  const std::vector<TrialRow> rows = ReadTrialsCsv(path, header, 2);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[2].point, 1);
  EXPECT_EQ(ReadFile(path), header + CsvLine(Row(0, 0)) + CsvLine(Row(0, 1)) + CsvLine(Row(1, 0)));
}

TEST(TrialLog, AnotherStudysHeaderIsAnInputError) {
  const std::string dir = testing::FreshDir("trial_log_header");
  const std::string path = dir + "/trials.csv";
  { TrialLog log(path, CsvHeader({"a"}), 1); }
  EXPECT_THROW(TrialLog(path, CsvHeader({"b"}), 1), InputError);
}

TEST(TrialLog, AMalformedCompleteRowNamesTheLine) {
  const std::string dir = testing::FreshDir("trial_log_bad");
  const std::string path = dir + "/trials.csv";
  WriteFileAtomic(path, CsvHeader({}) + "garbage\n");
  try {
    TrialLog log(path, CsvHeader({}), 0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
  }
}

}  // namespace
}  // namespace kinecal::study
