#include "kinecal/dataset/ranges.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "kinecal/input_error.h"
#include "kinecal/sim/random.h"
#include "kinecal/base/seed.h"

namespace kinecal::dataset {
namespace {

int LineOf(const YAML::Node& node) { return node.Mark().line + 1; }

std::string BaseDir(const sim::Scenario& scenario) {
  const std::string base = std::filesystem::path(scenario.source).parent_path().string();
  return base.empty() ? "." : base;
}

std::string Number(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

class SpecReader {
 public:
  explicit SpecReader(const std::string& source) : source_(source) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& field,
                         const std::string& what) const {
    throw InputError(source_, LineOf(node), field, what);
  }

  // The text of a mapping key; InputError for a key that is empty, a list or a map.
  std::string Key(const YAML::Node& key, const std::string& field) const {
    if (!key.IsScalar()) Fail(key, field, "a key must be a name (not empty, a list or a map)");
    return key.Scalar();
  }

  double Scalar(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) Fail(node, field, "expected a number");
    double x = 0.0;
    if (!YAML::convert<double>::decode(node, x) || !std::isfinite(x)) {
      Fail(node, field, "expected a number, got '" + node.Scalar() + "'");
    }
    return x;
  }

  std::vector<double> Numbers(const YAML::Node& node, const std::string& field) const {
    std::vector<double> v;
    if (node.IsSequence()) {
      if (node.size() == 0) Fail(node, field, "expected a list of numbers");
      for (std::size_t i = 0; i < node.size(); ++i) v.push_back(Scalar(node[i], field));
    } else {
      v.push_back(Scalar(node, field));
    }
    return v;
  }

  Range ReadRange(const std::string& key, const YAML::Node& key_node,
                  const YAML::Node& value) const {
    const std::string field = "dataset.ranges." + key;
    Range r;
    r.key = key;
    r.line = LineOf(key_node);
    if (key.empty()) Fail(key_node, field, "empty key");
    if (key == "seed" || key.rfind("dataset", 0) == 0) {
      Fail(key_node, field, "cannot be drawn (the seed is set per episode)");
    }
    if (!value.IsMap() || value.size() != 1) {
      Fail(value, field, "expected {uniform: [lo, hi]} or {choice: [a, b, ...]}");
    }
    const std::string dist = Key(value.begin()->first, field);
    const YAML::Node args = value.begin()->second;
    if (dist == "uniform") {
      r.kind = Range::Kind::kUniform;
      if (!args.IsSequence() || args.size() != 2) Fail(args, field + ".uniform", "expected [lo, hi]");
      r.vector = args[0].IsSequence() || args[1].IsSequence();
      if (r.vector && !(args[0].IsSequence() && args[1].IsSequence())) {
        Fail(args, field + ".uniform", "expected [lo, hi] or [[lo...], [hi...]]");
      }
      r.lo = Numbers(args[0], field + ".uniform");
      r.hi = Numbers(args[1], field + ".uniform");
      if (r.lo.size() != r.hi.size()) {
        Fail(args, field + ".uniform", "lo has " + std::to_string(r.lo.size()) +
                                           " components and hi " + std::to_string(r.hi.size()));
      }
      for (std::size_t i = 0; i < r.lo.size(); ++i) {
        if (r.lo[i] > r.hi[i]) {
          Fail(args, field + ".uniform",
               "lo > hi (" + Number(r.lo[i]) + " > " + Number(r.hi[i]) + ")");
        }
      }
    } else if (dist == "choice") {
      r.kind = Range::Kind::kChoice;
      if (!args.IsSequence() || args.size() == 0) {
        Fail(args, field + ".choice", "expected a non-empty list of values");
      }
      for (std::size_t i = 0; i < args.size(); ++i) {
        YAML::Emitter e;
        e << YAML::Flow << args[i];
        r.choices.push_back(e.c_str());
      }
    } else {
      Fail(value, field, "unknown distribution '" + dist + "' (use uniform or choice)");
    }
    return r;
  }

  ImageSpec ReadImages(const YAML::Node& node) const {
    ImageSpec spec;
    if (!node.IsMap()) Fail(node, "dataset.images", "expected a mapping");
    for (const auto& kv : node) {
      const std::string k = Key(kv.first, "dataset.images");
      const std::string field = "dataset.images." + k;
      if (k == "cameras") {
        if (!kv.second.IsSequence() || kv.second.size() == 0) {
          Fail(kv.second, field, "expected a non-empty list of camera names");
        }
        spec.cameras.clear();
        for (std::size_t i = 0; i < kv.second.size(); ++i) {
          if (!kv.second[i].IsScalar()) Fail(kv.second[i], field, "expected a camera name");
          spec.cameras.push_back(kv.second[i].Scalar());
        }
      } else if (k == "size") {
        const std::vector<double> v = Numbers(kv.second, field);
        if (v.size() != 2) Fail(kv.second, field, "expected [width, height]");
        for (const double x : v) {
          if (x < 1 || x > 4096 || x != std::floor(x)) {
            Fail(kv.second, field, "expected whole numbers of pixels in 1..4096");
          }
        }
        spec.width = static_cast<int>(v[0]);
        spec.height = static_cast<int>(v[1]);
      } else {
        Fail(kv.first, field, "unknown key (use cameras, size)");
      }
    }
    return spec;
  }

 private:
  std::string source_;
};

std::string List(const std::vector<double>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + Number(v[i]);
  return out + "]";
}

// Values that check the range against the scenario: both bounds, or every choice.
std::vector<std::string> Probes(const Range& r) {
  if (r.kind == Range::Kind::kChoice) return r.choices;
  if (!r.vector) return {Number(r.lo[0]), Number(r.hi[0])};
  return {List(r.lo), List(r.hi)};
}

}  // namespace

DatasetSpec ParseDatasetSpec(const sim::Scenario& scenario) {
  DatasetSpec spec;
  const YAML::Node section = sim::ScenarioSection(scenario, "dataset");
  if (!section.IsDefined()) return spec;
  const SpecReader reader(scenario.source);
  if (!section.IsMap()) reader.Fail(section, "dataset", "expected a mapping");
  std::map<std::string, Range> sorted;
  for (const auto& kv : section) {
    const std::string k = reader.Key(kv.first, "dataset");
    if (k == "ranges") {
      if (!kv.second.IsMap()) reader.Fail(kv.second, "dataset.ranges", "expected a mapping");
      for (const auto& range : kv.second) {
        const std::string key = reader.Key(range.first, "dataset.ranges");
        sorted[key] = reader.ReadRange(key, range.first, range.second);
      }
    } else if (k == "images") {
      spec.images = reader.ReadImages(kv.second);
    } else {
      reader.Fail(kv.first, "dataset." + k, "unknown key (use ranges, images)");
    }
  }
  for (auto& [key, range] : sorted) {
    try {
      for (const std::string& value : Probes(range)) {
        const std::string text = base::ApplyOverrides(scenario.text, {{key, value}}, scenario.source);
        (void)sim::ParseScenario(text, scenario.source, BaseDir(scenario));
      }
    } catch (const InputError& e) {
      // The inner error's line is one of the edited text, not of the file: keep its field.
      std::string why = e.what();
      const std::size_t field = why.find("field '");
      if (field != std::string::npos) why = why.substr(field);
      throw InputError(scenario.source, range.line, "dataset.ranges." + key,
                       "cannot be applied to the scenario: " + why);
    }
    spec.ranges.push_back(std::move(range));
  }
  return spec;
}

std::uint64_t EpisodeSeed(std::uint64_t scenario_seed, std::uint64_t episode) {
  return base::TrialSeed(scenario_seed, 0, episode);
}

std::vector<base::Override> DrawParameters(const DatasetSpec& spec, std::uint64_t episode_seed) {
  sim::Rng rng(episode_seed, "dataset/ranges");
  std::vector<base::Override> out;
  for (const Range& r : spec.ranges) {
    base::Override o{r.key, ""};
    if (r.kind == Range::Kind::kChoice) {
      const std::size_t n = r.choices.size();
      const std::size_t k = std::min(n - 1, static_cast<std::size_t>(rng.Uniform() * n));
      o.value = r.choices[k];
    } else {
      std::vector<double> v;
      for (std::size_t i = 0; i < r.lo.size(); ++i) v.push_back(rng.Uniform(r.lo[i], r.hi[i]));
      o.value = r.vector ? List(v) : Number(v[0]);
    }
    out.push_back(std::move(o));
  }
  return out;
}

sim::Scenario EpisodeScenario(const sim::Scenario& scenario,
                              const std::vector<base::Override>& parameters,
                              std::uint64_t episode_seed) {
  std::vector<base::Override> all = parameters;
  all.push_back({"seed", std::to_string(episode_seed)});
  const std::string text = base::ApplyOverrides(scenario.text, all, scenario.source);
  return sim::ParseScenario(text, scenario.source, BaseDir(scenario));
}

}  // namespace kinecal::dataset
