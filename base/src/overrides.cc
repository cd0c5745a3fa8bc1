#include "kinecal/base/overrides.h"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <charconv>
#include <functional>

#include "kinecal/input_error.h"

namespace kinecal::base {
namespace {

std::vector<std::string> SplitKey(const std::string& key) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : key) {
    if (c == '.') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

bool IsIndex(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

// The list index `s` (IsIndex) is below `size`; false also when it does not fit a size_t.
bool IndexBelow(const std::string& s, std::size_t size, std::size_t* k) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), *k);
  return ec == std::errc() && end == s.data() + s.size() && *k < size;
}

// Calls `leaf(parent, segment)` for every parent node the path's last segment applies to.
// `create` makes missing intermediate map keys.
using LeafFn = std::function<void(YAML::Node&, const std::string&)>;

void Visit(YAML::Node node, const std::vector<std::string>& segs, std::size_t i, bool create,
           const std::string& option, const std::string& key, const LeafFn& leaf) {
  const std::string& seg = segs[i];
  auto fail = [&](const std::string& what) -> void {
    throw InputError(option, 0, key, what);
  };
  if (i + 1 == segs.size()) {
    if (seg == "*") fail("'*' cannot be the last part of a key");
    if (!node.IsMap() && !node.IsSequence()) {
      if (!create) return;
      fail("'" + seg + "' is inside a value that is not a mapping or list");
    }
    leaf(node, seg);
    return;
  }
  if (seg == "*") {
    if (node.IsSequence()) {
      if (node.size() == 0 && create) fail("'*' matches nothing (empty list)");
      for (std::size_t k = 0; k < node.size(); ++k) {
        Visit(node[k], segs, i + 1, create, option, key, leaf);
      }
    } else if (node.IsMap()) {
      if (node.size() == 0 && create) fail("'*' matches nothing (empty mapping)");
      for (auto kv : node) Visit(kv.second, segs, i + 1, create, option, key, leaf);
    } else if (create) {
      fail("'*' applied to a value that is not a list or mapping");
    }
    return;
  }
  if (node.IsSequence()) {
    if (!IsIndex(seg)) {
      if (!create) return;
      fail("'" + seg + "' is not an index into a list of " + std::to_string(node.size()));
    }
    std::size_t k = 0;
    if (!IndexBelow(seg, node.size(), &k)) {
      if (!create) return;
      fail("index " + seg + " out of range (list of " + std::to_string(node.size()) + ")");
    }
    Visit(node[k], segs, i + 1, create, option, key, leaf);
    return;
  }
  if (node.IsMap() || (node.IsNull() && create)) {
    if (!node[seg]) {
      if (!create) return;
      node[seg] = YAML::Node(YAML::NodeType::Map);
    }
    Visit(node[seg], segs, i + 1, create, option, key, leaf);
    return;
  }
  if (create) fail("'" + seg + "' is inside a value that is not a mapping or list");
}

YAML::Node LoadText(const std::string& text, const std::string& option, const std::string& key) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(option, 0, key, "invalid YAML: " + e.msg);
  }
}

std::string Emit(const YAML::Node& root) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << root;
  return std::string(e.c_str()) + "\n";
}

void CheckKey(const std::string& key, const std::string& option, const std::string& arg) {
  if (key.empty()) throw InputError(option, 0, "", option + " " + arg + ": empty key");
  for (const std::string& s : SplitKey(key)) {
    if (s.empty()) throw InputError(option, 0, key, "empty part in the dotted key");
  }
}

}  // namespace

SweepAxis ParseSweepArg(const std::string& arg, const std::string& option) {
  const std::size_t eq = arg.find('=');
  if (eq == std::string::npos) {
    throw InputError(option, 0, "", option + " " + arg + ": expected KEY=V1,V2,...");
  }
  SweepAxis axis;
  axis.key = arg.substr(0, eq);
  CheckKey(axis.key, option, arg);
  int depth = 0;
  std::string cur;
  const std::string rest = arg.substr(eq + 1);
  for (char c : rest) {
    if (c == '[' || c == '{') ++depth;
    if (c == ']' || c == '}') --depth;
    if (c == ',' && depth == 0) {
      axis.values.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  axis.values.push_back(cur);
  for (const std::string& v : axis.values) {
    if (v.empty()) throw InputError(option, 0, axis.key, "empty value in '" + rest + "'");
  }
  return axis;
}

Override ParseSetArg(const std::string& arg, const std::string& option) {
  const std::size_t eq = arg.find('=');
  if (eq == std::string::npos) {
    throw InputError(option, 0, "", option + " " + arg + ": expected KEY=VALUE");
  }
  Override o{arg.substr(0, eq), arg.substr(eq + 1)};
  CheckKey(o.key, option, arg);
  if (o.value.empty()) throw InputError(option, 0, o.key, "empty value");
  return o;
}

std::size_t GridSize(const std::vector<SweepAxis>& axes) {
  std::size_t n = 1;
  for (const SweepAxis& a : axes) {
    if (a.values.empty()) return 0;
    if (n > kGridTooLarge / a.values.size()) return kGridTooLarge;
    n *= a.values.size();
  }
  return n;
}

std::vector<Override> GridPoint(const std::vector<SweepAxis>& axes, std::size_t index) {
  std::vector<Override> out(axes.size());
  for (std::size_t k = axes.size(); k-- > 0;) {
    const std::size_t n = axes[k].values.size();
    out[k] = {axes[k].key, axes[k].values[index % n]};
    index /= n;
  }
  return out;
}

std::string ApplyOverrides(const std::string& yaml_text, const std::vector<Override>& overrides,
                           const std::string& option) {
  if (overrides.empty()) return yaml_text;
  YAML::Node root = LoadText(yaml_text, option, "");
  for (const Override& o : overrides) {
    const YAML::Node value = LoadText(o.value, option, o.key);
    bool applied = false;
    Visit(root, SplitKey(o.key), 0, true, option, o.key,
          [&](YAML::Node& parent, const std::string& seg) {
            if (parent.IsSequence()) {
              std::size_t k = 0;
              if (!IsIndex(seg) || !IndexBelow(seg, parent.size(), &k)) {
                throw InputError(option, 0, o.key,
                                 "'" + seg + "' is not an index into a list of " +
                                     std::to_string(parent.size()));
              }
              parent[k] = value;
            } else {
              parent[seg] = value;
            }
            applied = true;
          });
    if (!applied) throw InputError(option, 0, o.key, "matches nothing in the scenario");
  }
  return Emit(root);
}

std::string RemoveKeys(const std::string& yaml_text, const std::vector<std::string>& keys,
                       bool* changed) {
  YAML::Node root = LoadText(yaml_text, "budget", "");
  bool any = false;
  for (const std::string& key : keys) {
    Visit(root, SplitKey(key), 0, false, "budget", key,
          [&](YAML::Node& parent, const std::string& seg) {
            if (parent.IsMap() && parent[seg]) {
              parent.remove(seg);
              any = true;
            }
          });
  }
  if (changed) *changed = any;
  return any ? Emit(root) : yaml_text;
}

std::string DescribeOverrides(const std::vector<Override>& overrides) {
  std::string out;
  for (const Override& o : overrides) {
    if (!out.empty()) out += ' ';
    out += o.key + "=" + o.value;
  }
  return out;
}

}  // namespace kinecal::base
