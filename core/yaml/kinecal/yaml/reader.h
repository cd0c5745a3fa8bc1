// The one checked reader of kinecal's YAML files (pipeline configs, scenarios with their
// pipeline:, cameras: and dataset: sections, coupler descriptions): typed getters whose every
// failure is an InputError naming the file, the line and the dotted field, unknown-key and
// duplicate-key detection. Internal to the libraries (target kinecal::yaml, linked privately):
// it shows yaml-cpp types, which no public header does.
#pragma once

#include <yaml-cpp/yaml.h>

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "kinecal/se3.h"

namespace kinecal::yaml {

/// Parses `text`; InputError(source, line, "", "invalid YAML: ...") if it is not YAML, and
/// InputError at the second occurrence of a key given twice in one mapping (CheckUniqueYamlKeys).
YAML::Node Load(const std::string& text, const std::string& source);

/// The top-level section `key` of the YAML document `text` (undefined if absent), its marks
/// carrying the document's lines; errors as in Load.
YAML::Node Section(const std::string& text, const std::string& source, const std::string& key);

/// The 1-based line of `node` in its file, 0 for an undefined node.
int Line(const YAML::Node& node);

/// "path.key", or "key" at the top.
std::string Join(const std::string& path, const std::string& key);

/// Bounds of a number: [lo, hi], or (lo, hi] with lo_open.
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  static Bounds AtLeast(double lo) { return {lo}; }
  static Bounds Above(double lo) { return {lo, std::numeric_limits<double>::infinity(), true}; }
  static Bounds Within(double lo, double hi) { return {lo, hi}; }
};

/// Reads typed values out of one file's YAML tree. Fields are dotted paths ("operator.move_s",
/// "robots[1].base"); relative paths in the file are resolved against `base_dir`.
class Reader {
 public:
  explicit Reader(std::string source, std::string base_dir = "");

  const std::string& source() const { return source_; }
  const std::string& base_dir() const { return base_dir_; }

  /// Throws InputError(source, Line(at), field, what).
  [[noreturn]] void Fail(const YAML::Node& at, const std::string& field,
                         const std::string& what) const;

  /// The text of a mapping key; fails for a key that is empty, a list or a map.
  std::string Key(const YAML::Node& key, const std::string& field) const;
  /// Fails unless `map` is a mapping (a null node counts as an empty one when `null_ok`).
  void ExpectMap(const YAML::Node& map, const std::string& path, bool null_ok = false) const;
  /// Fails at the first key of `map` not in `allowed`, listing the allowed ones.
  void CheckKeys(const YAML::Node& map, const std::string& path,
                 const std::vector<std::string>& allowed) const;
  /// map[key]; fails with "missing" if `required` and absent.
  YAML::Node Child(const YAML::Node& map, const std::string& key, const std::string& path,
                   bool required) const;

  /// A finite number within `bounds`.
  double Number(const YAML::Node& n, const std::string& field, Bounds bounds = {}) const;
  /// map[key] as Number, `fallback` when absent.
  double Number(const YAML::Node& map, const std::string& key, const std::string& path,
                double fallback, Bounds bounds = {}) const;
  /// An integer in [lo, hi].
  int Integer(const YAML::Node& n, const std::string& field, int lo,
              int hi = std::numeric_limits<int>::max()) const;
  int Integer(const YAML::Node& map, const std::string& key, const std::string& path,
              int fallback, int lo, int hi = std::numeric_limits<int>::max()) const;
  bool Bool(const YAML::Node& n, const std::string& field) const;
  bool Bool(const YAML::Node& map, const std::string& key, const std::string& path,
            bool fallback) const;
  std::string String(const YAML::Node& n, const std::string& field) const;
  std::string String(const YAML::Node& map, const std::string& key, const std::string& path,
                     const std::string& fallback, bool required = false) const;
  /// A list of `size` numbers (any length if size <= 0), each scaled by `scale` after the bounds
  /// check.
  std::vector<double> Numbers(const YAML::Node& n, const std::string& field, int size,
                              double scale = 1.0, Bounds bounds = {}) const;
  Eigen::Vector3d Vec3(const YAML::Node& n, const std::string& field, double scale) const;
  /// {translation_m | translation_mm: [x, y, z], rpy_deg | rpy_rad: [rx, ry, rz]} (fixed-axis
  /// xyz), each part optional.
  Pose ReadPose(const YAML::Node& n, const std::string& field) const;
  /// map[key]: a file name, made absolute against base_dir; fails if the file does not exist.
  std::string ExistingPath(const YAML::Node& map, const std::string& key,
                           const std::string& path) const;
  /// A file name as written, made relative to base_dir when relative (no existence check).
  std::string Resolve(const std::string& file) const;

 private:
  std::string source_, base_dir_;
};

}  // namespace kinecal::yaml
