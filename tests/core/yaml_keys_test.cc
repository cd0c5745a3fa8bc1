#include "kinecal/yaml_keys.h"

#include <gtest/gtest.h>

#include "kinecal/input_error.h"

namespace kinecal {
namespace {

TEST(YamlKeys, AKeyGivenTwiceNamesTheLineTheFieldAndTheFirstLine) {
  try {
    CheckUniqueYamlKeys("seed: 1\nname: x\nseed: 2\n", "s.yaml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "s.yaml:3: field 'seed': given twice (first at line 1)");
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "seed");
  }
}

TEST(YamlKeys, NestedMappingsAndListsAreCheckedAndSameKeysInOtherMappingsAreFine) {
  EXPECT_NO_THROW(CheckUniqueYamlKeys("a: {x: 1}\nb: {x: 2}\nc: [{x: 1}, {x: 2}]\n", "s.yaml"));
  try {
    CheckUniqueYamlKeys("robots:\n  - {urdf: a}\n  - urdf: b\n    base: 1\n    urdf: c\n", "s.yaml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "s.yaml:5: field 'robots[1].urdf': given twice (first at line 3)");
  }
  EXPECT_THROW(CheckUniqueYamlKeys("a:\n  b: {c: 1, c: 2}\n", "s.yaml"), InputError);
}

TEST(YamlKeys, InvalidYamlIsLeftToTheParser) {
  EXPECT_NO_THROW(CheckUniqueYamlKeys("a: [1, 2\n", "s.yaml"));
  EXPECT_NO_THROW(CheckUniqueYamlKeys("", "s.yaml"));
}

}  // namespace
}  // namespace kinecal
