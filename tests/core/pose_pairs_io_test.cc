#include "kinecal/pose_pairs_io.h"

#include <gtest/gtest.h>

#include "kinecal/input_error.h"
#include "kinecal_testing.h"

namespace kinecal {
namespace {

const char* kHeader = "x1,y1,z1,qx1,qy1,qz1,qw1,x2,y2,z2,qx2,qy2,qz2,qw2\n";

TEST(PosePairsIoTest, RoundTrip) {
  std::mt19937_64 rng(1);
  std::vector<PosePair> pairs;
  for (int i = 0; i < 5; ++i) pairs.push_back({testing::RandomPose(rng, 1), testing::RandomPose(rng, 1)});
  const auto back = ParsePosePairsCsv("# comment\n" + FormatPosePairsCsv(pairs), "mem.csv");
  ASSERT_EQ(back.size(), pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i) {
    EXPECT_TRUE(testing::PoseNear(back[i].T_M1_E1, pairs[i].T_M1_E1, 1e-14, 1e-15));
    EXPECT_TRUE(testing::PoseNear(back[i].T_M2_E2, pairs[i].T_M2_E2, 1e-14, 1e-15));
  }
}

TEST(PosePairsIoTest, ColumnsFoundByNameOthersIgnored) {
  const std::string text =
      "id,qw1,qx1,qy1,qz1,x1,y1,z1,x2,y2,z2,qx2,qy2,qz2,qw2,note\n"
      "7,1,0,0,0,0.1,0.2,0.3,0,0,0,0,0,0,1,hello\n";
  const auto pairs = ParsePosePairsCsv(text, "mem.csv");
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_NEAR(pairs[0].T_M1_E1.translation().y(), 0.2, 1e-15);
}

// A UTF-8 byte order mark before the header gave "missing column x1".
TEST(PosePairsIoTest, AByteOrderMarkAtTheStartIsAccepted) {
  const std::string text =
      "\xEF\xBB\xBFx1,y1,z1,qx1,qy1,qz1,qw1,x2,y2,z2,qx2,qy2,qz2,qw2\n"
      "0.1,0.2,0.3,0,0,0,1,0,0,0,0,0,0,1\n";
  ASSERT_EQ(ParsePosePairsCsv(text, "bom.csv").size(), 1u);
}

void ExpectError(const std::string& text, int line, const std::string& field) {
  try {
    ParsePosePairsCsv(text, "bad.csv");
    FAIL() << "no error for:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("bad.csv:", 0), 0u) << e.what();
  }
}

TEST(PosePairsIoTest, BadInputNamesFileLineAndField) {
  ExpectError("x1,y1,z1,qx1,qy1,qz1,qw1,x2,y2,z2,qx2,qy2,qz2\n", 1, "qw2");  // missing column
  ExpectError(std::string(kHeader) + "0,0,0,0,0,0,1,0,0,0,0,0,0\n", 2, "");  // short row
  ExpectError(std::string(kHeader) + "0,0,abc,0,0,0,1,0,0,0,0,0,0,1\n", 2, "z1");
  ExpectError(std::string(kHeader) + "0,0,0,0,0,0,1,nan,0,0,0,0,0,1\n", 2, "x2");
  ExpectError(std::string(kHeader) + "0,0,0,0,0,0,1,0,0,0,0,0,0,1\n0,0,0,0,0,0,2,0,0,0,0,0,0,1\n",
              3, "qx1..qw1");
  ExpectError("", 0, "");
  // A column named twice: which one holds the value is ambiguous (the last one was used).
  ExpectError("x1,y1,z1,qx1,qy1,qz1,qw1,x2,y2,z2,qx2,qy2,qz2,qw2,x1\n", 1, "x1");
}

// A matrix row of huge finite entries (R^T R and det(R) overflow to NaN) was accepted as a pose.
TEST(PosePairsIoTest, MatrixThatOverflowsIsNotAPose) {
  std::string header = "A_00";
  for (const char* m : {"A", "B"}) {
    for (int k = (m[0] == 'A' ? 1 : 0); k < 16; ++k) {
      header += std::string(",") + m + "_" + std::to_string(k / 4) + std::to_string(k % 4);
    }
  }
  const std::string identity = "1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1";
  const std::string overflow = "0,0,0,0,0,1e200,1e200,0,0,1e200,-1e200,0,0,0,0,1";
  ExpectError(header + "\n" + overflow + "," + identity + "\n", 2, "A");
}

TEST(PosePairsIoTest, MatrixFormOfSharedDatasets) {
  KINECAL_REQUIRE_SHARED_DATASETS();
  const auto pairs =
      ReadPosePairsCsv(testing::SharedPath("datasets/moveit_eye_to_hand_50/pairs_normalized.csv"));
  EXPECT_EQ(pairs.size(), 50u);
}

}  // namespace
}  // namespace kinecal
