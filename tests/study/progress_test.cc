// Tests of the progress formatting and printing.
#include "kinecal/study/progress.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

namespace kinecal::study {
namespace {

TEST(Progress, RateEtaAndFormats) {
  ProgressState s;
  s.total = 100;
  s.skipped = 20;
  s.done = 30;
  s.failed = 2;
  s.elapsed_s = 15.0;
  EXPECT_DOUBLE_EQ(Rate(s), 2.0);
  EXPECT_DOUBLE_EQ(EtaSeconds(s), 25.0);
  EXPECT_EQ(FormatDuration(25.0), "0:25");
  EXPECT_EQ(FormatDuration(3725.0), "1:02:05");
  EXPECT_EQ(FormatDuration(-1.0), "?");
  EXPECT_EQ(ProgressBar(s, 10), "[#####.....] 50/100  2 failed  2.00 trials/s  ETA 0:25");
  EXPECT_EQ(ProgressLine(s), "montecarlo: 50/100 trials (2 failed), 2.00 trials/s, ETA 0:25");
  ProgressState empty;
  EXPECT_DOUBLE_EQ(Rate(empty), 0.0);
  EXPECT_LT(EtaSeconds(empty), 0.0);
}

std::string Capture(bool tty, int trials) {
  std::FILE* f = std::tmpfile();
  {
    ProgressPrinter p(f, tty, static_cast<std::size_t>(trials), 0);
    for (int i = 0; i < trials; ++i) p.TrialDone(i == 0);
    p.Finish();
  }
  std::rewind(f);
  std::string out;
  char buf[256];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  std::fclose(f);
  return out;
}

TEST(ProgressPrinter, PlainLinesWhenNotATerminal) {
  const std::string out = Capture(false, 40);
  EXPECT_EQ(out.find('\r'), std::string::npos);
  EXPECT_NE(out.find("montecarlo: 40/40 trials (1 failed)"), std::string::npos) << out;
  // At most one line per 5 % of the trials, plus the first and the last.
  EXPECT_LE(std::count(out.begin(), out.end(), '\n'), 22);
}

TEST(ProgressPrinter, BarRedrawnInPlaceOnATerminal) {
  const std::string out = Capture(true, 5);
  EXPECT_NE(out.find('\r'), std::string::npos);
  EXPECT_NE(out.find("5/5"), std::string::npos) << out;
  EXPECT_EQ(out.back(), '\n');
}

}  // namespace
}  // namespace kinecal::study
