// Tests of the percentile definition and the per-point summaries.
#include "kinecal/study/summary.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace kinecal::study {
namespace {

TEST(Percentile, LinearInterpolationLikeNumpy) {
  // numpy.percentile([1, 2, 3, 4], [50, 90, 99]) = 2.5, 3.7, 3.97
  const std::vector<double> v{4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(Percentile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Percentile(v, 0.9), 3.7);
  EXPECT_DOUBLE_EQ(Percentile(v, 0.99), 3.97);
  EXPECT_DOUBLE_EQ(Percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Percentile(v, 1.0), 4.0);
}

TEST(Percentile, EdgeCases) {
  EXPECT_TRUE(std::isnan(Percentile({}, 0.5)));
  EXPECT_DOUBLE_EQ(Percentile({7.0}, 0.99), 7.0);
  EXPECT_DOUBLE_EQ(Percentile({std::nan(""), 1.0, 3.0}, 0.5), 2.0);
  EXPECT_THROW(Percentile({1.0}, 1.5), std::invalid_argument);
  // 0..100: p90 is exactly 90, p99 exactly 99.
  std::vector<double> w;
  for (int i = 0; i <= 100; ++i) w.push_back(i);
  EXPECT_DOUBLE_EQ(Percentile(w, 0.9), 90.0);
  EXPECT_DOUBLE_EQ(Percentile(w, 0.99), 99.0);
}

TEST(Summarize, CountsFailuresAndUsesOnlyOkRows) {
  const std::vector<base::SweepAxis> axes{{"k", {"a", "b"}}};
  std::vector<TrialRow> rows;
  for (int t = 0; t < 4; ++t) {
    TrialRow r;
    r.point = 0;
    r.trial = t;
    r.status = t == 3 ? "diverged" : "ok";
    r.numbers[NumberColumn("err_M_mm")] = t == 3 ? 1e9 : t + 1.0;
    rows.push_back(r);
  }
  const std::vector<PointSummary> s = Summarize(rows, axes);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].trials, 4);
  EXPECT_EQ(s[0].ok, 3);
  EXPECT_EQ(s[0].failed, 1);
  EXPECT_EQ(s[0].failures.at("diverged"), 1);
  EXPECT_DOUBLE_EQ(s[0].errors.at("err_M_mm").median, 2.0);
  EXPECT_EQ(s[1].trials, 0);
  EXPECT_TRUE(std::isnan(s[1].errors.at("err_M_mm").median));
  EXPECT_EQ(s[1].sweep[0].value, "b");
  const PointSummary back = PointSummaryFromJson(ToJson(s[0]), "test");
  EXPECT_EQ(back.failed, 1);
  EXPECT_DOUBLE_EQ(back.errors.at("err_M_mm").p90, s[0].errors.at("err_M_mm").p90);
}

// The dropped-data warnings a row's message carries are counted per point, with the first.
TEST(Summarize, CountsTrialsThatDroppedData) {
  EXPECT_TRUE(TrialWarnings("").empty());
  EXPECT_TRUE(TrialWarnings("found 3 stationary poses, need at least 6").empty());
  EXPECT_EQ(TrialWarnings("warning: a; b"), std::vector<std::string>{"a; b"});
  EXPECT_EQ(TrialWarnings("too few poses | warning: a | warning: b"),
            (std::vector<std::string>{"a", "b"}));
  const std::vector<base::SweepAxis> axes{{"k", {"a", "b"}}};
  std::vector<TrialRow> rows;
  const char* messages[] = {"", "warning: calibration session: 13 of 26 stationary runs",
                            "warning: evaluation session: 4 of 30 subsets", ""};
  for (int t = 0; t < 4; ++t) {
    TrialRow r;
    r.point = t < 3 ? 0 : 1;
    r.trial = t;
    r.status = "ok";
    r.message = messages[t];
    rows.push_back(r);
  }
  const std::vector<PointSummary> points = Summarize(rows, axes);
  EXPECT_EQ(points[0].warned, 2);
  EXPECT_EQ(points[0].first_warning, "calibration session: 13 of 26 stationary runs");
  EXPECT_EQ(points[1].warned, 0);
  const nlohmann::json j = ToJson(points[0]);
  EXPECT_EQ(j["warnings"]["trials"], 2);
  EXPECT_EQ(j["warnings"]["first"], points[0].first_warning);
  EXPECT_FALSE(ToJson(points[1]).contains("warnings"));
}

}  // namespace
}  // namespace kinecal::study
