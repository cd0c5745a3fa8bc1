// One check shared by every YAML reader (pipeline configs, scenarios with their dataset: and
// cameras: sections, coupler files): yaml-cpp keeps both entries of a key given twice in one
// mapping, and a lookup silently takes the first, so a reader refuses such a file instead.
#pragma once

#include <string>

namespace kinecal {

/// Throws InputError(source_name, line, "<dotted.path.key>", "given twice (first at line N)")
/// for the second occurrence of a key within one mapping, at any depth of the YAML document
/// `yaml_text`. Invalid YAML is left to the caller's parser (nothing is thrown for it here).
void CheckUniqueYamlKeys(const std::string& yaml_text, const std::string& source_name);

}  // namespace kinecal
