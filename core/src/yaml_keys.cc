#include "kinecal/yaml_keys.h"

#include <yaml-cpp/yaml.h>

#include <map>

#include "kinecal/input_error.h"

namespace kinecal {
namespace {

void Check(const YAML::Node& node, const std::string& path, const std::string& source_name) {
  if (node.IsMap()) {
    std::map<std::string, int> first_line;
    for (const auto& kv : node) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "<key>";
      const std::string field = path.empty() ? key : path + "." + key;
      const int line = kv.first.Mark().line + 1;
      const auto [at, inserted] = first_line.emplace(key, line);
      if (!inserted) {
        throw InputError(source_name, line, field,
                         "given twice (first at line " + std::to_string(at->second) + ")");
      }
      Check(kv.second, field, source_name);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      Check(node[i], path + "[" + std::to_string(i) + "]", source_name);
    }
  }
}

}  // namespace

void CheckUniqueYamlKeys(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception&) {
    return;  // the caller's parser reports it with its own message
  }
  Check(root, "", source_name);
}

}  // namespace kinecal
