// Tests of sweep arguments, the grid order and edits of the scenario tree.
#include "kinecal/base/overrides.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "kinecal/input_error.h"

namespace kinecal::base {
namespace {

const char* kYaml =
    "name: t\n"
    "robots:\n"
    "  - sampling: {encoder_noise_rad: 1.0e-5, latency_s: 0.005}\n"
    "  - sampling: {encoder_noise_rad: 2.0e-5}\n"
    "operator: {calibration: 37, dwell_s: 0.8}\n";

TEST(ParseSweepArg, SplitsValuesButNotFlowLists) {
  const SweepAxis a = ParseSweepArg("robots.*.sampling.latency_s=0,0.01,2e-2");
  EXPECT_EQ(a.key, "robots.*.sampling.latency_s");
  EXPECT_EQ(a.values, (std::vector<std::string>{"0", "0.01", "2e-2"}));
  const SweepAxis b = ParseSweepArg("operator.home.translation_m=[0.7,0,0.5],[0.6,0,0.5]");
  EXPECT_EQ(b.values, (std::vector<std::string>{"[0.7,0,0.5]", "[0.6,0,0.5]"}));
}

TEST(ParseSweepArg, RejectsMissingEqualsEmptyKeyOrValue) {
  EXPECT_THROW(ParseSweepArg("operator.dwell_s"), InputError);
  EXPECT_THROW(ParseSweepArg("=1,2"), InputError);
  EXPECT_THROW(ParseSweepArg("a..b=1"), InputError);
  EXPECT_THROW(ParseSweepArg("operator.dwell_s=1,,2"), InputError);
  EXPECT_THROW(ParseSetArg("method="), InputError);
  EXPECT_EQ(ParseSetArg("method=refined").value, "refined");
}

TEST(Grid, LastAxisVariesFastest) {
  const std::vector<SweepAxis> axes{{"a", {"1", "2"}}, {"b", {"x", "y", "z"}}};
  ASSERT_EQ(GridSize(axes), 6u);
  EXPECT_EQ(GridPoint(axes, 0)[0].value, "1");
  EXPECT_EQ(GridPoint(axes, 0)[1].value, "x");
  EXPECT_EQ(GridPoint(axes, 1)[1].value, "y");
  EXPECT_EQ(GridPoint(axes, 3)[0].value, "2");
  EXPECT_EQ(GridPoint(axes, 3)[1].value, "x");
  EXPECT_EQ(GridSize({}), 1u);
  EXPECT_TRUE(GridPoint({}, 0).empty());
}

TEST(Grid, AGridTooLargeToCountSaysSoInsteadOfWrapping) {
  const SweepAxis wide{"a", std::vector<std::string>(1u << 16, "1")};
  EXPECT_EQ(GridSize({wide, wide, wide}), std::size_t{1} << 48);
  EXPECT_EQ(GridSize({wide, wide, wide, wide}), kGridTooLarge);  // 2^64 would wrap to 0
  EXPECT_EQ(GridSize({wide, wide, wide, wide, wide}), kGridTooLarge);
}

TEST(ApplyOverrides, WildcardIndexAndNewKeys) {
  const std::string out = ApplyOverrides(
      kYaml, {{"robots.*.sampling.encoder_noise_rad", "3e-5"},
              {"robots.1.sampling.latency_s", "0.02"},
              {"pipeline.clustering.radius_rad", "0.01"},
              {"method", "refined"}});
  const YAML::Node n = YAML::Load(out);
  EXPECT_EQ(n["robots"][0]["sampling"]["encoder_noise_rad"].as<double>(), 3e-5);
  EXPECT_EQ(n["robots"][1]["sampling"]["encoder_noise_rad"].as<double>(), 3e-5);
  EXPECT_EQ(n["robots"][0]["sampling"]["latency_s"].as<double>(), 0.005);
  EXPECT_EQ(n["robots"][1]["sampling"]["latency_s"].as<double>(), 0.02);
  EXPECT_EQ(n["pipeline"]["clustering"]["radius_rad"].as<double>(), 0.01);
  EXPECT_EQ(n["method"].as<std::string>(), "refined");
  EXPECT_EQ(n["operator"]["calibration"].as<int>(), 37);
}

TEST(ApplyOverrides, ErrorsNameTheKey) {
  try {
    ApplyOverrides(kYaml, {{"robots.5.sampling.latency_s", "0"}}, "--sweep");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "robots.5.sampling.latency_s");
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--sweep"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ApplyOverrides(kYaml, {{"name.x", "1"}}), InputError);
  EXPECT_THROW(ApplyOverrides(kYaml, {{"robots.*", "1"}}), InputError);
  EXPECT_THROW(ApplyOverrides(kYaml, {{"operator.dwell_s", "[1, 2"}}), InputError);
}

// An input that crashed fuzz/dataset_ranges_fuzz (fuzz/regressions/dataset_ranges/huge_index.yaml):
// an index too large for std::stoul escaped as std::out_of_range (exit 1, no key named).
TEST(ApplyOverrides, IndexTooLargeForANumberIsOutOfRange) {
  for (const char* key : {"robots.99999999999999999999.sampling.latency_s", "robots.99999999999999999999"}) {
    try {
      ApplyOverrides(kYaml, {{key, "0"}}, "--set");
      ADD_FAILURE() << "no InputError for " << key;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), key);
      EXPECT_NE(std::string(e.what()).find("99999999999999999999"), std::string::npos) << e.what();
    }
  }
}

TEST(RemoveKeys, RemovesWhereverPresentAndReportsChange) {
  bool changed = false;
  const std::string out = RemoveKeys(kYaml, {"robots.*.sampling.latency_s", "nothing.here"}, &changed);
  EXPECT_TRUE(changed);
  const YAML::Node n = YAML::Load(out);
  EXPECT_FALSE(n["robots"][0]["sampling"]["latency_s"]);
  EXPECT_TRUE(n["robots"][0]["sampling"]["encoder_noise_rad"]);
  RemoveKeys(kYaml, {"robots.*.payload_error_kg"}, &changed);
  EXPECT_FALSE(changed);
}

}  // namespace
}  // namespace kinecal::base
