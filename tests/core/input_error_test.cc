#include "kinecal/input_error.h"

#include <gtest/gtest.h>

namespace kinecal {
namespace {

TEST(InputErrorTest, MessageStartsWithFileLineAndField) {
  const InputError e("scenarios/a.yaml", 12, "operator.calibration", "expected an integer");
  EXPECT_STREQ(e.what(), "scenarios/a.yaml:12: field 'operator.calibration': expected an integer");
  EXPECT_EQ(e.file(), "scenarios/a.yaml");
  EXPECT_EQ(e.line(), 12);
  EXPECT_EQ(e.field(), "operator.calibration");
}

TEST(InputErrorTest, NoLineAndNoFieldAreLeftOut) {
  EXPECT_STREQ(InputError("log.csv", 0, "", "cannot open").what(), "log.csv: cannot open");
  EXPECT_STREQ(InputError("log.csv", -1, "t", "missing").what(), "log.csv: field 't': missing");
  EXPECT_STREQ(InputError("", 3, "", "bad").what(), "<input>:3: bad");
}

TEST(InputErrorTest, IsARuntimeError) {
  try {
    throw InputError("f", 1, "", "x");
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "f:1: x");
  }
}

}  // namespace
}  // namespace kinecal
