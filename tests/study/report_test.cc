// Tests of report.md and its gnuplot plots.
#include "kinecal/study/report.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "kinecal/atomic_file.h"
#include "study_testing.h"

namespace kinecal::study {
namespace {

std::vector<TrialRow> Rows() {
  std::vector<TrialRow> rows;
  for (int p = 0; p < 2; ++p) {
    for (int t = 0; t < 5; ++t) {
      TrialRow r;
      r.point = p;
      r.trial = t;
      r.sweep = {p == 0 ? "1e-5" : "4e-5"};
      r.status = t == 4 ? "degenerate" : "ok";
      r.message = t == 4 ? "too few poses" : "";
      for (int c = 0; c < 4; ++c) r.numbers[c] = 0.01 * (1 + p) * (1 + t);
      rows.push_back(r);
    }
  }
  return rows;
}

ReportInput Input() {
  ReportInput in;
  in.scenario_name = "short";
  in.scenario_path = "short.yaml";
  in.trials = 5;
  in.axes = {{"robots.*.sampling.encoder_noise_rad", {"1e-5", "4e-5"}}};
  in.expected = 10;
  return in;
}

TEST(WriteReport, TableFailuresAndMissingGnuplot) {
  const std::string dir = testing::FreshDir("report_nognuplot");
  ReportOptions options;
  options.gnuplot = "/nonexistent/gnuplot";
  const std::vector<TrialRow> rows = Rows();
  const std::string md = WriteReport(dir, Input(), rows, Summarize(rows, Input().axes), options);
  EXPECT_EQ(md, ReadFile(dir + "/report.md"));
  EXPECT_NE(md.find("| 1 | 4e-5 | 5 | 4 | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| degenerate | 2 | too few poses |"), std::string::npos) << md;
  EXPECT_NE(md.find("was not found"), std::string::npos) << md;
  EXPECT_FALSE(std::filesystem::exists(dir + "/plots"));
}

TEST(WriteReport, GnuplotDrawsBoxPlotsAndHistograms) {
  std::string gnuplot;
  if (!FindExecutable("gnuplot", &gnuplot)) GTEST_SKIP() << "gnuplot not installed";
  const std::string dir = testing::FreshDir("report_gnuplot");
  const std::vector<TrialRow> rows = Rows();
  const std::string md = WriteReport(dir, Input(), rows, Summarize(rows, Input().axes), ReportOptions{});
  for (const char* png : {"plots/box_0_err_M_mm.png", "plots/box_0_err_M_deg.png",
                          "plots/hist_err_M_mm.png", "plots/hist_err_M_deg.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + png)) << png << "\n" << ReadFile(dir + "/plots/gnuplot.log");
    EXPECT_NE(md.find(png), std::string::npos) << md;
    // PNG signature.
    EXPECT_EQ(ReadFile(dir + "/" + png).substr(1, 3), "PNG");
  }
  EXPECT_EQ(md.find("gnuplot failed"), std::string::npos) << ReadFile(dir + "/plots/gnuplot.log");
}

TEST(GnuplotString, IsOneSingleQuotedLiteralWithoutControlCharacters) {
  EXPECT_EQ(GnuplotString("plain"), "'plain'");
  EXPECT_EQ(GnuplotString("it's"), "'it''s'");
  EXPECT_EQ(GnuplotString("a\nsystem \"touch PWNED\"\r\tb"), "'a system \"touch PWNED\"  b'");
  EXPECT_EQ(GnuplotString("`id` $(id) @m \\ ;"), "'`id` $(id) @m \\ ;'");
  EXPECT_EQ(GnuplotString(""), "''");
}

// Every text a plot shows that comes from input (scenario name, swept keys and values) with
// gnuplot syntax in it: gnuplot draws the plots and runs none of it.
TEST(WriteReport, TextFromTheScenarioNeverRunsAsGnuplotCommands) {
  std::string gnuplot;
  if (!FindExecutable("gnuplot", &gnuplot)) GTEST_SKIP() << "gnuplot not installed";
  const std::string dir = testing::FreshDir("report_hostile");
  const std::vector<std::string> hostile = {
      "x\nsystem \"touch PWNED_name\"\n",
      "k'\nsystem 'touch PWNED_key'\n#",
      "v`touch PWNED_backquote`",
      "v$(touch PWNED_dollar); system \"touch PWNED_semicolon\"",
      "v\\\nsystem \"touch PWNED_backslash\"\n@x",
  };
  ReportInput in = Input();
  in.scenario_name = hostile[0];
  in.axes = {{hostile[1], {hostile[2], hostile[3]}}, {"b", {hostile[4]}}};
  std::vector<TrialRow> rows = Rows();
  for (TrialRow& r : rows) r.sweep = {r.point == 0 ? hostile[2] : hostile[3], hostile[4]};
  const std::string md = WriteReport(dir, in, rows, Summarize(rows, in.axes), ReportOptions{});
  const std::string log = ReadFile(dir + "/plots/gnuplot.log");
  EXPECT_EQ(md.find("gnuplot failed"), std::string::npos) << log;
  EXPECT_TRUE(log.empty()) << log;
  for (const char* png : {"plots/box_0_err_M_mm.png", "plots/box_1_err_M_deg.png",
                          "plots/hist_err_M_mm.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + png)) << png;
  }
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find("PWNED"), std::string::npos) << e.path();
  }
  for (const auto& e : std::filesystem::directory_iterator(".")) {
    EXPECT_EQ(e.path().filename().string().find("PWNED"), std::string::npos) << e.path();
  }
  // Nothing from the input starts a line of the script.
  const std::string gp = ReadFile(dir + "/plots/plots.gp");
  EXPECT_EQ(gp.find("\nsystem"), std::string::npos) << gp;
}

}  // namespace
}  // namespace kinecal::study
