#include "kinecal/dataset/ranges.h"

#include "kinecal/yaml/reader.h"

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

std::string Exact(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// The section's reader: yaml::Reader with the distributions and the images of dataset:.
class SpecReader : public yaml::Reader {
 public:
  using yaml::Reader::Reader;

  // One number or a non-empty list of numbers.
  std::vector<double> Numbers(const YAML::Node& node, const std::string& field) const {
    if (!node.IsSequence()) return {Number(node, field)};
    if (node.size() == 0) Fail(node, field, "expected a list of numbers");
    return yaml::Reader::Numbers(node, field, 0);
  }

  Range ReadRange(const std::string& key, const YAML::Node& key_node,
                  const YAML::Node& value) const {
    const std::string field = "dataset.ranges." + key;
    Range r;
    r.key = key;
    r.line = yaml::Line(key_node);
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
               "lo > hi (" + Exact(r.lo[i]) + " > " + Exact(r.hi[i]) + ")");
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
    ExpectMap(node, "dataset.images");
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
      } else if (k == "labels") {
        ReadLabels(kv.second, field, &spec);
      } else {
        Fail(kv.first, field, "unknown key (use cameras, size, labels)");
      }
    }
    if (spec.AnyLabel() &&
        (spec.width > kMaxLabelledWidth || spec.height > kMaxLabelledHeight)) {
      Fail(node["size"], "dataset.images.size",
           "pictures with labels are at most " + std::to_string(kMaxLabelledWidth) + "x" +
               std::to_string(kMaxLabelledHeight) + ", got " + std::to_string(spec.width) + "x" +
               std::to_string(spec.height));
    }
    return spec;
  }

  void ReadLabels(const YAML::Node& node, const std::string& field, ImageSpec* spec) const {
    if (!node.IsSequence() || node.size() == 0) {
      Fail(node, field, "expected a non-empty list of labels (depth, segmentation, keypoints)");
    }
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string label = node[i].IsScalar() ? node[i].Scalar() : "";
      bool* flag = label == "depth"          ? &spec->depth
                   : label == "segmentation" ? &spec->segmentation
                   : label == "keypoints"    ? &spec->keypoints
                                             : nullptr;
      if (flag == nullptr) {
        Fail(node[i], field, "unknown label '" + label + "' (use depth, segmentation, keypoints)");
      }
      if (*flag) Fail(node[i], field, "label '" + label + "' given twice");
      *flag = true;
    }
  }
};

std::string List(const std::vector<double>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + Exact(v[i]);
  return out + "]";
}

// Values that check the range against the scenario: both bounds, or every choice.
std::vector<std::string> Probes(const Range& r) {
  if (r.kind == Range::Kind::kChoice) return r.choices;
  if (!r.vector) return {Exact(r.lo[0]), Exact(r.hi[0])};
  return {List(r.lo), List(r.hi)};
}

// Throws, naming the range, if one of its probe values does not apply to the scenario.
void ProbeAlone(const sim::Scenario& scenario, const std::string& key, const Range& range) {
  try {
    for (const std::string& value : Probes(range)) {
      const std::string text = base::ApplyOverrides(scenario.text, {{key, value}}, scenario.source);
      (void)sim::ParseScenarioAt(text, scenario.source);
    }
  } catch (const InputError& e) {
    // The inner error's line is one of the edited text, not of the file: keep its field.
    std::string why = e.what();
    const std::size_t field = why.find("field '");
    if (field != std::string::npos) why = why.substr(field);
    throw InputError(scenario.source, range.line, "dataset.ranges." + key,
                     "cannot be applied to the scenario: " + why);
  }
}

}  // namespace

DatasetSpec ParseDatasetSpec(const sim::Scenario& scenario) {
  DatasetSpec spec;
  const YAML::Node section = yaml::Section(scenario.text, scenario.source, "dataset");
  if (!section.IsDefined()) return spec;
  spec.has_section = true;
  const SpecReader reader(scenario.source);
  reader.ExpectMap(section, "dataset");
  std::map<std::string, Range> sorted;
  for (const auto& kv : section) {
    const std::string k = reader.Key(kv.first, "dataset");
    if (k == "ranges") {
      reader.ExpectMap(kv.second, "dataset.ranges");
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
  // Every range must apply to the scenario at its bounds (or each choice). The common case, all
  // of them applying, is checked with all ranges at once (one parse per probe index, not one per
  // range and bound); only if that fails is each range probed alone, to name the one that does
  // not apply. Ranges that apply alone but not together are accepted, as each alone is.
  std::size_t probes = 0;
  for (const auto& kv : sorted) probes = std::max(probes, Probes(kv.second).size());
  bool all_apply = true;
  for (std::size_t j = 0; j < probes && all_apply; ++j) {
    std::vector<base::Override> together;
    for (const auto& [key, range] : sorted) {
      const std::vector<std::string> values = Probes(range);
      together.push_back({key, values[std::min(j, values.size() - 1)]});
    }
    try {
      (void)sim::ParseScenarioAt(base::ApplyOverrides(scenario.text, together, scenario.source),
                                 scenario.source);
    } catch (const InputError&) {
      all_apply = false;
    }
  }
  for (auto& [key, range] : sorted) {
    if (!all_apply) ProbeAlone(scenario, key, range);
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
      o.value = r.vector ? List(v) : Exact(v[0]);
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
  return sim::ParseScenarioAt(text, scenario.source);
}

}  // namespace kinecal::dataset
