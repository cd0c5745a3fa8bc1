// Reading a pipeline config out of a YAML tree: for the scenario reader (sim), whose
// `pipeline:` section is a config. Internal (target kinecal::yaml).
#pragma once

#include <string>

#include "kinecal/pipeline_config.h"
#include "kinecal/yaml/reader.h"

namespace kinecal {

/// Reads a config from a YAML map node (null or absent: the defaults) with `reader`'s file for
/// errors and directory for relative calibration files; keys are named below `path` (e.g.
/// "pipeline"). Errors as in LoadPipelineConfig.
PipelineConfig PipelineConfigFromYaml(const YAML::Node& node, const yaml::Reader& reader,
                                      const std::string& path);

}  // namespace kinecal
