#include "kinecal/pipeline_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <map>
#include <string>

#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"
#include "kinecal/yaml_keys.h"

namespace kinecal {
namespace {

// Reads one YAML map, checking every key against the handlers. Errors name source, line, key.
class MapReader {
 public:
  MapReader(const std::string& source, const std::string& prefix)
      : source_(source), prefix_(prefix) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key,
                         const std::string& what) const {
    throw InputError(source_, node.Mark().line + 1, prefix_ + key, what);
  }

  using Handler = std::function<void(const YAML::Node& value, const std::string& key)>;

  void Read(const YAML::Node& map, const std::map<std::string, Handler>& handlers) const {
    if (!map || map.IsNull()) return;
    if (!map.IsMap()) Fail(map, "", "must be a map of keys to values");
    for (const auto& entry : map) {
      if (!entry.first.IsScalar()) {
        Fail(entry.first, "", "a key must be a name (not empty, a list or a map)");
      }
      const std::string key = entry.first.Scalar();
      const auto handler = handlers.find(key);
      if (handler == handlers.end()) {
        std::string known;
        for (const auto& [name, unused] : handlers) known += (known.empty() ? "" : ", ") + name;
        Fail(entry.first, key, "unknown key (known here: " + known + ")");
      }
      handler->second(entry.second, key);
    }
  }

  double Number(const YAML::Node& v, const std::string& key, double min, bool min_inclusive) const {
    double x = 0.0;
    if (!v.IsScalar() || !YAML::convert<double>::decode(v, x) || !std::isfinite(x)) {
      Fail(v, key, "must be a finite number");
    }
    if (x < min || (!min_inclusive && x == min)) {
      Fail(v, key, std::string("must be ") + (min_inclusive ? ">= " : "> ") + std::to_string(min) +
                       ", got " + v.Scalar());
    }
    return x;
  }

  int Integer(const YAML::Node& v, const std::string& key, int min) const {
    int x = 0;
    if (!v.IsScalar() || !YAML::convert<int>::decode(v, x)) Fail(v, key, "must be an integer");
    if (x < min) Fail(v, key, "must be >= " + std::to_string(min) + ", got " + v.Scalar());
    return x;
  }

  bool Bool(const YAML::Node& v, const std::string& key) const {
    bool x = false;
    if (!v.IsScalar() || !YAML::convert<bool>::decode(v, x)) Fail(v, key, "must be true or false");
    return x;
  }

  std::string String(const YAML::Node& v, const std::string& key) const {
    if (!v.IsScalar()) Fail(v, key, "must be a string");
    return v.Scalar();
  }

  MapReader Section(const std::string& name) const { return MapReader(source_, prefix_ + name + "."); }

 private:
  std::string source_, prefix_;
};

constexpr double kZero = 0.0;
constexpr bool kInclusive = true;
constexpr bool kExclusive = false;
// The solvers need at least three poses.
constexpr int kMinPosesFloor = 3;

std::string Resolve(const std::string& path, const std::string& base_dir) {
  if (path.empty() || path.front() == '/' || base_dir.empty()) return path;
  return base_dir + "/" + path;
}

std::string DirectoryOf(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

}  // namespace

PipelineConfig::PipelineConfig() { solve.min_samples = kDefaultMinPoses; }

PipelineConfig PipelineConfigFromYaml(const YAML::Node& node, const std::string& source_name,
                                      const std::string& base_dir, const std::string& key_prefix) {
  PipelineConfig c;
  const MapReader top(source_name, key_prefix);
  const MapReader merge = top.Section("merge");
  const MapReader stationary = top.Section("stationary");
  const MapReader clustering = top.Section("clustering");
  const MapReader solve = top.Section("solve");
  const MapReader robot1 = top.Section("robot1");
  const MapReader robot2 = top.Section("robot2");
  using V = const YAML::Node&;
  using K = const std::string&;
  top.Read(node, {
      {"merge", [&](V v, K) {
         merge.Read(v, {
             {"timeline", [&](V x, K k) {
                const std::string s = merge.String(x, k);
                if (s == "robot1") {
                  c.merge.timeline = MergeTimeline::kRobot1;
                } else if (s == "robot2") {
                  c.merge.timeline = MergeTimeline::kRobot2;
                } else {
                  merge.Fail(x, k, "must be robot1 or robot2, got '" + s + "'");
                }
              }},
             {"max_gap_s", [&](V x, K k) { c.merge.max_gap_s = merge.Number(x, k, kZero, kExclusive); }},
         });
       }},
      {"stationary", [&](V v, K) {
         stationary.Read(v, {
             {"enabled", [&](V x, K k) { c.stationary.enabled = stationary.Bool(x, k); }},
             {"velocity_window_s", [&](V x, K k) {
                c.stationary.velocity_window_s = stationary.Number(x, k, kZero, kExclusive);
              }},
             {"max_speed_rad_s", [&](V x, K k) {
                c.stationary.max_speed_rad_s = stationary.Number(x, k, kZero, kExclusive);
              }},
             {"min_dwell_s", [&](V x, K k) {
                c.stationary.min_dwell_s = stationary.Number(x, k, kZero, kInclusive);
              }},
         });
       }},
      {"clustering", [&](V v, K) {
         clustering.Read(v, {
             {"radius_rad", [&](V x, K k) {
                c.clustering.radius_rad = clustering.Number(x, k, kZero, kExclusive);
              }},
             {"merge_returns", [&](V x, K k) { c.clustering.merge_returns = clustering.Bool(x, k); }},
             {"min_samples", [&](V x, K k) { c.clustering.min_samples = clustering.Integer(x, k, 1); }},
         });
       }},
      {"solve", [&](V v, K) {
         solve.Read(v, {
             {"min_poses", [&](V x, K k) { c.solve.min_samples = solve.Integer(x, k, kMinPosesFloor); }},
             {"min_axis_spread", [&](V x, K k) {
                c.solve.min_axis_spread = solve.Number(x, k, kZero, kInclusive);
              }},
             {"min_rotation_rad", [&](V x, K k) {
                c.solve.min_rotation_rad = solve.Number(x, k, kZero, kInclusive);
              }},
             {"max_iterations", [&](V x, K k) { c.solve.max_iterations = solve.Integer(x, k, 1); }},
         });
       }},
      {"robot1", [&](V v, K) {
         robot1.Read(v, {{"calibration", [&](V x, K k) {
                            c.robot1_calibration = Resolve(robot1.String(x, k), base_dir);
                          }}});
       }},
      {"robot2", [&](V v, K) {
         robot2.Read(v, {{"calibration", [&](V x, K k) {
                            c.robot2_calibration = Resolve(robot2.String(x, k), base_dir);
                          }}});
       }},
  });
  c.stationary.max_gap_s = c.merge.max_gap_s;
  return c;
}

PipelineConfig ParsePipelineConfig(const std::string& yaml_text, const std::string& source_name,
                                   const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source_name, e.mark.line + 1, "", "invalid YAML: " + e.msg);
  }
  CheckUniqueYamlKeys(yaml_text, source_name);
  return PipelineConfigFromYaml(root, source_name, base_dir);
}

PipelineConfig LoadPipelineConfig(const std::string& yaml_path) {
  return ParsePipelineConfig(ReadFile(yaml_path), yaml_path, DirectoryOf(yaml_path));
}

}  // namespace kinecal
