#include "mj_convert.h"

#include <gtest/gtest.h>

#include "kinecal/sim/sim_error.h"

namespace kinecal::sim {
namespace {

TEST(MjConvert, QuaternionOrderIsWxyz) {
  const mjtNum wxyz[4] = {0.5, 0.5, -0.5, 0.5};
  const Eigen::Quaterniond q = QuatFromMj(wxyz);
  EXPECT_DOUBLE_EQ(q.w(), 0.5);
  EXPECT_DOUBLE_EQ(q.y(), -0.5);
  mjtNum back[4];
  QuatToMj(q, back);
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(back[i], wxyz[i]);
  // Same rotation as MuJoCo's own conversion (row-major).
  mjtNum mat[9];
  mju_quat2Mat(mat, wxyz);
  EXPECT_LT((MatFromMj(mat) - q.toRotationMatrix()).norm(), 1e-15);
  EXPECT_EQ(MjcfQuat(q), "0.5 0.5 -0.5 0.5");
}

TEST(MjConvert, LoadsFromMemoryAndReportsErrors) {
  const MjModelPtr m = LoadMjcfFromString(
      "<mujoco><worldbody><body name=\"b\"><joint type=\"hinge\"/><geom size=\"0.1\"/></body>"
      "</worldbody></mujoco>",
      "tiny");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->nq, 1);
  try {
    LoadMjcfFromString("<mujoco><worldbody><bogus/></worldbody></mujoco>", "broken");
    ADD_FAILURE() << "no error";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("broken"), std::string::npos) << e.what();
  }
}

TEST(MjConvert, FullInertiaOrder) {
  Eigen::Matrix3d I;
  I << 1, 4, 5, 4, 2, 6, 5, 6, 3;
  EXPECT_EQ(MjcfFullInertia(I), "1 2 3 4 5 6");
}

}  // namespace
}  // namespace kinecal::sim
