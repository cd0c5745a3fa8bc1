// The reader of the `appearance:` section on a parsed YAML tree, for ParseScenario (which checks
// the section when a scenario is read) and ReadAppearance. Internal to sim: it shows yaml-cpp
// types.
#pragma once

#include <yaml-cpp/yaml.h>

#include "kinecal/sim/appearance.h"
#include "kinecal/yaml/reader.h"

namespace kinecal::sim {

/// The section `node` (undefined or null: the built-in look) read with `r`; errors as
/// ReadAppearance's.
AppearanceSpec AppearanceFromYaml(const yaml::Reader& r, const YAML::Node& node);

}  // namespace kinecal::sim
