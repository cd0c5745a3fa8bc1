// Tests of the baseline comparison (tolerances, missing points, another study).
#include "kinecal/study/compare.h"

#include <gtest/gtest.h>

#include "kinecal/input_error.h"

namespace kinecal::study {
namespace {

std::vector<PointSummary> Points(double median_mm, int failed) {
  PointSummary p;
  p.point = 0;
  p.sweep = {{"operator.dwell_s", "0.8"}};
  p.trials = 4;
  p.failed = failed;
  p.ok = 4 - failed;
  for (const std::string& c : SummaryColumns()) p.errors[c] = {median_mm, 2 * median_mm, 3 * median_mm};
  return {p};
}

Baseline MakeBaseline() {
  return ParseBaseline(BaselineJson("s", 4, {{"operator.calibration", "8"}}, Tolerance{}, Points(0.1, 0)),
                       "baseline.json");
}

TEST(Compare, WithinToleranceIsOk) {
  const Baseline b = MakeBaseline();
  const Comparison c = CompareWithBaseline(b, "s", 4, {{"operator.calibration", "8"}}, Points(0.12, 0), "b");
  EXPECT_TRUE(c.ok()) << c.report;
  EXPECT_EQ(c.compared, 1 + 4 * 2);
  const Comparison better = CompareWithBaseline(b, "s", 4, b.sets, Points(0.01, 0), "b");
  EXPECT_TRUE(better.ok()) << better.report;
}

TEST(Compare, WorseFiguresAndFailuresCount) {
  const Baseline b = MakeBaseline();
  const Comparison c = CompareWithBaseline(b, "s", 4, b.sets, Points(0.2, 1), "b");
  EXPECT_FALSE(c.ok());
  // failures + median and p90 of the two mm columns; the deg columns of 0.2 vs 0.1 too.
  EXPECT_EQ(c.worse, 1 + 4 * 2);
  EXPECT_NE(c.report.find("WORSE"), std::string::npos);
}

TEST(Compare, MissingPointIsWorseAndAnotherStudyThrows) {
  const Baseline b = MakeBaseline();
  std::vector<PointSummary> other = Points(0.1, 0);
  other[0].sweep[0].value = "0.5";
  EXPECT_FALSE(CompareWithBaseline(b, "s", 4, b.sets, other, "b").ok());
  EXPECT_THROW(CompareWithBaseline(b, "s", 5, b.sets, Points(0.1, 0), "b"), InputError);
  EXPECT_THROW(CompareWithBaseline(b, "t", 4, b.sets, Points(0.1, 0), "b"), InputError);
  EXPECT_THROW(CompareWithBaseline(b, "s", 4, {}, Points(0.1, 0), "b"), InputError);
  EXPECT_THROW(ParseBaseline(nlohmann::json::object(), "b"), InputError);
}

// An input that fails fuzz/baseline_fuzz with a UBSan report (fuzz/regressions/baseline/): a count
// out of int's range was converted by nlohmann's get<int>() with undefined behaviour.
TEST(Compare, CountsOutOfIntRangeAreBadInput) {
  const nlohmann::json good =
      BaselineJson("s", 4, {}, Tolerance{}, Points(0.1, 0));
  struct Case {
    std::string field;
    nlohmann::json::json_pointer at;
    nlohmann::json value;
  };
  const Case cases[] = {
      {"trials", nlohmann::json::json_pointer("/trials"), 1e300},
      {"trials", nlohmann::json::json_pointer("/trials"), 4294967300LL},
      {"trials", nlohmann::json::json_pointer("/trials"), 2.5},
      {"tolerance.extra_failures", nlohmann::json::json_pointer("/tolerance/extra_failures"), -1e10},
      {"points.trials", nlohmann::json::json_pointer("/points/0/trials"), 1e19},
      {"points.failures", nlohmann::json::json_pointer("/points/0/failures"), {{"error", 3e9}}},
  };
  for (const Case& c : cases) {
    nlohmann::json j = good;
    j[c.at] = c.value;
    try {
      (void)ParseBaselineText(j.dump(), "b.json");
      ADD_FAILURE() << "no InputError for " << c.value;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "b.json");
      EXPECT_EQ(e.field(), c.field) << e.what();
      EXPECT_NE(std::string(e.what()).find("int's range"), std::string::npos) << e.what();
    }
  }
  nlohmann::json j = good;
  j["trials"] = 4.0;  // a whole number written as a float is still a count
  EXPECT_EQ(ParseBaselineText(j.dump(), "b.json").trials, 4);
}

}  // namespace
}  // namespace kinecal::study
