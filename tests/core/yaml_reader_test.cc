#include "kinecal/yaml/reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "kinecal/input_error.h"
#include "kinecal_testing.h"

namespace kinecal::yaml {
namespace {

// What `read` throws: its field, line and message, or a failure if it throws nothing.
template <typename F>
InputError ErrorOf(F read) {
  try {
    read();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("", 0, "", "");
}

TEST(YamlReader, LoadRefusesInvalidYamlAndKeysGivenTwice) {
  const InputError bad = ErrorOf([] { Load("a: [1, 2\nb: 3\n", "f.yaml"); });
  EXPECT_EQ(bad.file(), "f.yaml");
  EXPECT_GT(bad.line(), 0);
  EXPECT_NE(std::string(bad.what()).find("invalid YAML"), std::string::npos) << bad.what();
  const InputError twice = ErrorOf([] { Load("a:\n  b: 1\n  b: 2\n", "f.yaml"); });
  EXPECT_EQ(twice.line(), 3);
  EXPECT_EQ(twice.field(), "a.b");
  EXPECT_EQ(Load("a: 1\n", "f.yaml")["a"].as<int>(), 1);
}

TEST(YamlReader, SectionKeepsTheLinesOfTheDocument) {
  const YAML::Node s = Section("x: 1\ny:\n  z: 2\n", "f.yaml", "y");
  ASSERT_TRUE(s.IsMap());
  EXPECT_EQ(Line(s["z"]), 3);
  EXPECT_FALSE(Section("x: 1\n", "f.yaml", "y").IsDefined());
  EXPECT_FALSE(Section("[1, 2]\n", "f.yaml", "y").IsDefined());
  EXPECT_EQ(Line(YAML::Node()), 0);
}

TEST(YamlReader, NumbersAreFiniteAndWithinTheirBounds) {
  const YAML::Node doc = YAML::Load("a: 2.5\nb: fast\nc: .inf\nd: -1\ne: [1]\nf: 0\n");
  const Reader r("f.yaml");
  EXPECT_EQ(r.Number(doc, "a", "", 0.0), 2.5);
  EXPECT_EQ(r.Number(doc, "missing", "", 7.0), 7.0);
  InputError e = ErrorOf([&] { r.Number(doc, "b", "top", 0.0); });
  EXPECT_EQ(e.field(), "top.b");
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.message(), "expected a number, got 'fast'");
  e = ErrorOf([&] { r.Number(doc["c"], "c"); });
  EXPECT_EQ(e.message(), "expected a finite number, got '.inf'");
  e = ErrorOf([&] { r.Number(doc["d"], "d", Bounds::AtLeast(0.0)); });
  EXPECT_EQ(e.message(), "must be >= 0, got -1");
  e = ErrorOf([&] { r.Number(doc["f"], "f", Bounds::Above(0.0)); });
  EXPECT_EQ(e.message(), "must be > 0, got 0");
  e = ErrorOf([&] { r.Number(doc["a"], "a", Bounds::Within(0.0, 1.0)); });
  EXPECT_EQ(e.message(), "value 2.5 outside [0, 1]");
  e = ErrorOf([&] { r.Number(doc["e"], "e"); });
  EXPECT_EQ(e.message(), "expected a number");
}

TEST(YamlReader, IntegersBoolsStringsAndLists) {
  const YAML::Node doc = YAML::Load("n: 3\nx: 3.5\nb: yes\nq: maybe\ns: [a]\nv: [1, 2, 3]\n");
  const Reader r("f.yaml");
  EXPECT_EQ(r.Integer(doc, "n", "", 0, 1), 3);
  EXPECT_EQ(ErrorOf([&] { r.Integer(doc, "x", "", 0, 1); }).message(), "expected an integer, got '3.5'");
  EXPECT_EQ(ErrorOf([&] { r.Integer(doc, "n", "", 0, 5, 9); }).message(), "value 3 outside [5, 9]");
  EXPECT_TRUE(r.Bool(doc, "b", "", false));
  EXPECT_EQ(ErrorOf([&] { r.Bool(doc, "q", "", false); }).message(), "expected true or false");
  EXPECT_EQ(ErrorOf([&] { r.String(doc, "s", "", ""); }).message(), "expected a string");
  EXPECT_EQ(ErrorOf([&] { r.String(doc, "absent", "p", "", true); }).field(), "p.absent");
  EXPECT_EQ(r.Numbers(doc["v"], "v", 3, 2.0), (std::vector<double>{2, 4, 6}));
  EXPECT_EQ(ErrorOf([&] { r.Numbers(doc["v"], "v", 6); }).message(), "expected 6 numbers, got 3");
  const InputError element = ErrorOf([&] { r.Numbers(doc["v"], "v", 3, 1.0, Bounds::AtLeast(2.0)); });
  EXPECT_EQ(element.field(), "v[0]");
}

TEST(YamlReader, UnknownKeysAreListedWithTheKnownOnes) {
  const YAML::Node doc = YAML::Load("sec:\n  good: 1\n  typo: 2\n");
  const Reader r("f.yaml");
  const InputError e = ErrorOf([&] { r.CheckKeys(doc["sec"], "sec", {"good", "other"}); });
  EXPECT_EQ(e.field(), "sec.typo");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.message(), "unknown key (known here: good, other)");
  EXPECT_EQ(ErrorOf([&] { r.CheckKeys(YAML::Load("[1]"), "x", {}); }).message(), "expected a mapping");
  EXPECT_EQ(ErrorOf([&] { r.Key(YAML::Load("{[1]: 2}").begin()->first, "x"); }).message(),
            "a key must be a name (not empty, a list or a map)");
}

TEST(YamlReader, PosesInEitherUnitAndPathsAgainstTheBaseDirectory) {
  const YAML::Node doc =
      YAML::Load("p: {translation_mm: [1, 2, 3], rpy_deg: [0, 0, 90]}\nq: {rpy: [0, 0, 1]}\n");
  const Reader r("f.yaml", "/base");
  const Pose T = r.ReadPose(doc["p"], "p");
  EXPECT_NEAR(T.translation().y(), 2e-3, 1e-15);
  EXPECT_NEAR((T.rotation() * Eigen::Vector3d::UnitX()).y(), 1.0, 1e-15);
  EXPECT_EQ(ErrorOf([&] { r.ReadPose(doc["q"], "q"); }).field(), "q.rpy");
  EXPECT_EQ(r.Resolve("x.conf"), "/base/x.conf");
  EXPECT_EQ(r.Resolve("/abs/x.conf"), "/abs/x.conf");
  const YAML::Node files = YAML::Load("f: no_such_file.urdf\n");
  const InputError missing = ErrorOf([&] { r.ExistingPath(files, "f", "robot"); });
  EXPECT_EQ(missing.field(), "robot.f");
  EXPECT_NE(missing.message().find("'/base/no_such_file.urdf' does not exist"), std::string::npos)
      << missing.message();
  // A name the file system refuses (found by fuzz/scenario: a 5 000-character name) is bad input
  // naming the field, not a std::filesystem exception.
  YAML::Node long_name;
  long_name["f"] = std::string(5000, 'x') + ".urdf";
  const InputError too_long = ErrorOf([&] { r.ExistingPath(long_name, "f", "robot"); });
  EXPECT_EQ(too_long.field(), "robot.f");
  EXPECT_NE(too_long.message().find("File name too long"), std::string::npos) << too_long.message();
}

}  // namespace
}  // namespace kinecal::yaml
