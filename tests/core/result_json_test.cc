#include "kinecal/result_json.h"

#include <gtest/gtest.h>

#include <cmath>

#include "kinecal/input_error.h"
#include "kinecal_testing.h"

namespace kinecal {
namespace {

Pose SomePose() {
  return Pose(ExpSO3(Eigen::Vector3d(0.3, -1.1, 2.0)), Eigen::Vector3d(1.4, -0.02, 0.0258));
}

TEST(ResultJsonTest, PoseRoundTripsThroughRowMajorJson) {
  const Pose T = SomePose();
  const nlohmann::json j = PoseToJson(T);
  ASSERT_EQ(j.size(), 4u);
  EXPECT_DOUBLE_EQ(j[0][3].get<double>(), 1.4);  // row-major: translation in the last column
  EXPECT_DOUBLE_EQ(j[3][3].get<double>(), 1.0);
  const Pose back = PoseFromJson(j, "r.json", "T_M1_M2");
  EXPECT_LT((back.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(ResultJsonTest, BadPosesNameTheSourceAndField) {
  nlohmann::json j = PoseToJson(SomePose());
  j[1].erase(2);
  try {
    PoseFromJson(j, "r.json", "T_E1_E2");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "r.json");
    EXPECT_EQ(e.field(), "T_E1_E2");
  }
  j = PoseToJson(SomePose());
  j[0][0] = "one";
  EXPECT_THROW(PoseFromJson(j, "r.json", "T"), InputError);
  j = PoseToJson(SomePose());
  j[0][0] = 2.0;  // not a rotation
  EXPECT_THROW(PoseFromJson(j, "r.json", "T"), InputError);
}

TEST(ResultJsonTest, SolveResultHasTheDocumentedKeys) {
  SolveResult r;
  r.method = Method::kShah;
  r.status = SolveStatus::kOk;
  r.message = "fine";
  r.T_M1_M2 = SomePose();
  r.T_E1_E2 = Pose::Identity();
  r.residuals.samples.push_back({0.01, 0.2});
  r.residuals.rotation_rms_deg = 0.01;
  r.residuals.translation_rms_mm = 0.2;
  r.motions_used = 7;
  const nlohmann::json j = SolveResultToJson(r);
  EXPECT_EQ(j["method"], "shah");
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["motions_used"], 7);
  EXPECT_EQ(j["residuals"]["samples"].size(), 1u);
  EXPECT_DOUBLE_EQ(j["residuals"]["samples"][0]["translation_mm"].get<double>(), 0.2);
  for (const char* k : {"rotation_rms_deg", "rotation_max_deg", "translation_rms_mm",
                        "translation_max_mm"}) {
    EXPECT_TRUE(j["residuals"].contains(k)) << k;
  }
  EXPECT_LT((PoseFromJson(j["T_M1_M2"], "", "").matrix() - r.T_M1_M2.matrix()).norm(), 1e-15);
}

TEST(ResultJsonTest, DegenerateResultsCarryNoTransforms) {
  SolveResult r;
  r.status = SolveStatus::kDegenerate;
  r.message = "all rotations about one axis";
  const nlohmann::json j = SolveResultToJson(r);
  EXPECT_EQ(j["status"], "degenerate");
  EXPECT_TRUE(j["T_M1_M2"].is_null());
  EXPECT_TRUE(j["T_E1_E2"].is_null());
  const std::string text = DescribeSolveResult(r);
  EXPECT_NE(text.find("one axis"), std::string::npos);
  EXPECT_EQ(text.find("T_M1_M2"), std::string::npos);
}

TEST(ResultJsonTest, UrdfOriginAndDescriptionUseMetresRadiansAndMillimetresDegrees) {
  const Pose T(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
               Eigen::Vector3d(1.4, 0.0, 0.025));
  EXPECT_EQ(UrdfOrigin(T), "<origin xyz=\"1.400000 0.000000 0.025000\" rpy=\"0.000000 0.000000 1.570796\"/>");
  const std::string d = DescribePose("T", T);
  EXPECT_NE(d.find("1400.0000"), std::string::npos) << d;
  EXPECT_NE(d.find("90.00000"), std::string::npos) << d;
}

}  // namespace
}  // namespace kinecal
