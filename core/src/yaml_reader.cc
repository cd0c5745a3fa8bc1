#include "kinecal/yaml/reader.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "kinecal/input_error.h"
#include "kinecal/yaml_keys.h"

namespace kinecal::yaml {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

std::string Printed(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// "must be >= 0, got -1" for a lower bound only, "value 7 outside [1, 6]" otherwise.
std::string OutOfBounds(double x, const Bounds& b) {
  if (std::isinf(b.hi) && b.hi > 0) {
    return std::string("must be ") + (b.lo_open ? "> " : ">= ") + Printed(b.lo) + ", got " +
           Printed(x);
  }
  return "value " + Printed(x) + " outside " + (b.lo_open ? "(" : "[") + Printed(b.lo) + ", " +
         Printed(b.hi) + "]";
}

bool Within(double x, const Bounds& b) {
  return (b.lo_open ? x > b.lo : x >= b.lo) && x <= b.hi;
}

}  // namespace

YAML::Node Load(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(source, e.mark.line + 1, "", "invalid YAML: " + e.msg);
  }
  CheckUniqueYamlKeys(text, source);
  return root;
}

YAML::Node Section(const std::string& text, const std::string& source, const std::string& key) {
  const YAML::Node root = Load(text, source);
  return root.IsMap() ? root[key] : YAML::Node(YAML::NodeType::Undefined);
}

int Line(const YAML::Node& node) { return node.IsDefined() ? node.Mark().line + 1 : 0; }

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

Reader::Reader(std::string source, std::string base_dir)
    : source_(std::move(source)), base_dir_(std::move(base_dir)) {}

void Reader::Fail(const YAML::Node& at, const std::string& field, const std::string& what) const {
  throw InputError(source_, Line(at), field, what);
}

std::string Reader::Key(const YAML::Node& key, const std::string& field) const {
  if (!key.IsScalar() || key.Scalar().empty()) {
    Fail(key, field, "a key must be a name (not empty, a list or a map)");
  }
  return key.Scalar();
}

void Reader::ExpectMap(const YAML::Node& map, const std::string& path, bool null_ok) const {
  if (null_ok && (!map.IsDefined() || map.IsNull())) return;
  if (!map.IsMap()) Fail(map, path, "expected a mapping");
}

void Reader::CheckKeys(const YAML::Node& map, const std::string& path,
                       const std::vector<std::string>& allowed) const {
  ExpectMap(map, path);
  for (const auto& kv : map) {
    const std::string k = Key(kv.first, path);
    bool known = false;
    for (const std::string& a : allowed) known = known || a == k;
    if (!known) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      Fail(kv.first, Join(path, k), "unknown key (known here: " + list + ")");
    }
  }
}

YAML::Node Reader::Child(const YAML::Node& map, const std::string& key, const std::string& path,
                         bool required) const {
  ExpectMap(map, path);
  const YAML::Node child = map[key];
  if (required && !child.IsDefined()) Fail(map, Join(path, key), "missing");
  return child;
}

double Reader::Number(const YAML::Node& n, const std::string& field, Bounds bounds) const {
  if (!n.IsScalar()) Fail(n, field, "expected a number");
  double x = 0.0;
  if (!YAML::convert<double>::decode(n, x)) {
    Fail(n, field, "expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(x)) Fail(n, field, "expected a finite number, got '" + n.Scalar() + "'");
  if (!Within(x, bounds)) Fail(n, field, OutOfBounds(x, bounds));
  return x;
}

double Reader::Number(const YAML::Node& map, const std::string& key, const std::string& path,
                      double fallback, Bounds bounds) const {
  const YAML::Node n = Child(map, key, path, false);
  return n.IsDefined() ? Number(n, Join(path, key), bounds) : fallback;
}

int Reader::Integer(const YAML::Node& n, const std::string& field, int lo, int hi) const {
  int x = 0;
  if (!n.IsScalar() || !YAML::convert<int>::decode(n, x)) {
    Fail(n, field, n.IsScalar() ? "expected an integer, got '" + n.Scalar() + "'"
                                : std::string("expected an integer"));
  }
  if (x < lo || x > hi) {
    Fail(n, field,
         hi == std::numeric_limits<int>::max()
             ? "must be >= " + std::to_string(lo) + ", got " + std::to_string(x)
             : "value " + std::to_string(x) + " outside [" + std::to_string(lo) + ", " +
                   std::to_string(hi) + "]");
  }
  return x;
}

int Reader::Integer(const YAML::Node& map, const std::string& key, const std::string& path,
                    int fallback, int lo, int hi) const {
  const YAML::Node n = Child(map, key, path, false);
  return n.IsDefined() ? Integer(n, Join(path, key), lo, hi) : fallback;
}

bool Reader::Bool(const YAML::Node& n, const std::string& field) const {
  bool x = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, x)) Fail(n, field, "expected true or false");
  return x;
}

bool Reader::Bool(const YAML::Node& map, const std::string& key, const std::string& path,
                  bool fallback) const {
  const YAML::Node n = Child(map, key, path, false);
  return n.IsDefined() ? Bool(n, Join(path, key)) : fallback;
}

std::string Reader::String(const YAML::Node& n, const std::string& field) const {
  if (!n.IsScalar()) Fail(n, field, "expected a string");
  return n.Scalar();
}

std::string Reader::String(const YAML::Node& map, const std::string& key, const std::string& path,
                           const std::string& fallback, bool required) const {
  const YAML::Node n = Child(map, key, path, required);
  return n.IsDefined() ? String(n, Join(path, key)) : fallback;
}

std::vector<double> Reader::Numbers(const YAML::Node& n, const std::string& field, int size,
                                    double scale, Bounds bounds) const {
  if (!n.IsSequence()) {
    Fail(n, field, size > 0 ? "expected a list of " + std::to_string(size) + " numbers"
                            : std::string("expected a list of numbers"));
  }
  if (size > 0 && static_cast<int>(n.size()) != size) {
    Fail(n, field, "expected " + std::to_string(size) + " numbers, got " + std::to_string(n.size()));
  }
  std::vector<double> out;
  out.reserve(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    out.push_back(scale * Number(n[i], field + "[" + std::to_string(i) + "]", bounds));
  }
  return out;
}

Eigen::Vector3d Reader::Vec3(const YAML::Node& n, const std::string& field, double scale) const {
  const std::vector<double> v = Numbers(n, field, 3, scale);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

Pose Reader::ReadPose(const YAML::Node& n, const std::string& field) const {
  if (!n.IsMap()) Fail(n, field, "expected a pose {translation_m: [..], rpy_deg: [..]}");
  CheckKeys(n, field, {"translation_m", "translation_mm", "rpy_deg", "rpy_rad"});
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  if (n["translation_m"]) t = Vec3(n["translation_m"], field + ".translation_m", 1.0);
  if (n["translation_mm"]) t = Vec3(n["translation_mm"], field + ".translation_mm", 1e-3);
  if (n["rpy_deg"]) rpy = Vec3(n["rpy_deg"], field + ".rpy_deg", kDegToRad);
  if (n["rpy_rad"]) rpy = Vec3(n["rpy_rad"], field + ".rpy_rad", 1.0);
  return Pose(RotationFromRpy(rpy), t);
}

std::string Reader::Resolve(const std::string& file) const {
  if (file.empty() || file.front() == '/' || base_dir_.empty()) return file;
  return base_dir_ + "/" + file;
}

std::string Reader::ExistingPath(const YAML::Node& map, const std::string& key,
                                 const std::string& path) const {
  const std::string rel = String(map, key, path, "", true);
  std::filesystem::path p(rel);
  if (p.is_relative()) p = std::filesystem::path(base_dir_) / p;
  // Absolute: the resolved copy of a scenario (ScenarioToYaml) is read from elsewhere.
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(p, ec);
  if (!ec) p = absolute;
  p = p.lexically_normal();
  // The error-code overloads: a name the system refuses (e.g. too long) is bad input, not an
  // exception of the file system.
  const bool exists = std::filesystem::exists(p, ec);
  if (ec) Fail(map[key], Join(path, key), "file '" + rel + "': " + ec.message());
  if (!exists) Fail(map[key], Join(path, key), "file '" + p.string() + "' does not exist");
  return p.string();
}

}  // namespace kinecal::yaml
