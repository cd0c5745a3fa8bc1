// Overrides of scenario keys: one key set to one value (`--set`, a dataset's drawn parameters)
// and sweeps of a key over values (`--sweep`, the grid of a Monte Carlo study). A key is a dotted
// path into the scenario's YAML tree:
//   robots.*.sampling.encoder_noise_rad   every robot ('*': every element / every value)
//   robots.0.sampling.latency_s           robot 1 only (sequence index, from 0)
//   operator.calibration, pipeline.clustering.radius_rad, method
// A value is YAML text (a number, a word, or a flow list / map). Values are applied to the node
// tree and the scenario is parsed again, so every key the scenario format knows can be swept and
// a misspelt key fails with the scenario parser's "unknown key" message, naming the key.
#pragma once

#include <string>
#include <vector>

namespace kinecal::base {

/// One key set to one value (`--set KEY=VALUE`, or one coordinate of a sweep point).
struct Override {
  std::string key;
  std::string value;
};

/// One `--sweep KEY=V1,V2,...`: a key and the values it takes, in the given order.
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
};

/// Parses `KEY=V1,V2,...`. Commas inside [...] or {...} do not split values, so flow lists can
/// be swept. Throws InputError(option, 0, key, ...) for a missing '=', an empty key or value.
SweepAxis ParseSweepArg(const std::string& arg, const std::string& option = "--sweep");
/// Parses `KEY=VALUE` (one value; commas are kept). Throws InputError like ParseSweepArg.
Override ParseSetArg(const std::string& arg, const std::string& option = "--set");

/// What GridSize returns for a grid too large to count in a size_t.
inline constexpr std::size_t kGridTooLarge = static_cast<std::size_t>(-1);

/// Number of points of the grid the axes span (1 without axes: the scenario itself), or
/// kGridTooLarge when the product overflows.
std::size_t GridSize(const std::vector<SweepAxis>& axes);
/// The coordinates of grid point `index` (the last axis varies fastest), one per axis.
std::vector<Override> GridPoint(const std::vector<SweepAxis>& axes, std::size_t index);

/// The scenario text with every override applied in order (missing map keys are created, so
/// optional fields can be set). Throws InputError(option, 0, key, ...) when the path runs into a
/// scalar, an index is out of range or a '*' matches nothing, and for invalid YAML text.
std::string ApplyOverrides(const std::string& yaml_text, const std::vector<Override>& overrides,
                           const std::string& option = "--sweep");

/// The scenario text with the keys removed wherever they exist ('*' allowed; missing keys are
/// ignored). `*changed` (if given) tells whether anything was removed.
std::string RemoveKeys(const std::string& yaml_text, const std::vector<std::string>& keys,
                       bool* changed = nullptr);

/// "KEY=VALUE KEY=VALUE" for messages and file attributes.
std::string DescribeOverrides(const std::vector<Override>& overrides);

}  // namespace kinecal::base
