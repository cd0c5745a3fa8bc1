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

// Found by fuzz/pipeline_config_fuzz (fuzz/regressions/pipeline_config/nul_in_key.yaml): a key
// holding a NUL byte, echoed as the field, cut what() short before the reason.
TEST(InputErrorTest, ControlCharactersOfTheInputAreWrittenAsHex) {
  const InputError e("config.yaml", 2, std::string("a\0b\n", 4), "unknown key\x01");
  EXPECT_STREQ(e.what(), "config.yaml:2: field 'a\\x00b\\x0a': unknown key\\x01");
  EXPECT_EQ(e.field(), std::string("a\0b\n", 4));
  EXPECT_EQ(e.message(), "unknown key\x01");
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
