// Arguments shared by the subcommands that read recorded sessions (calibrate, advise): one
// session's logs (two RTDE logs or one merged A_Raw log) and the pipeline configuration with
// its command-line overrides.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "kinecal/joint_log.h"
#include "kinecal/pipeline_config.h"

namespace kinecal::cli {

/// One session's logs: two RTDE logs or one merged A_Raw log.
struct SessionLogs {
  std::optional<JointLog> log1, log2;
  std::optional<MergedLog> merged;
  bool empty() const { return !merged && !log1; }
};

/// Reads a session given as two RTDE logs or one merged log (`what` names it in errors); an
/// empty result when none is given. Throws InputError for one RTDE log without the other.
SessionLogs ReadSession(const std::string& log1, const std::string& log2,
                        const std::string& merged, const std::string& what);

/// Adds --PREFIXlog1, --PREFIXlog2 (both or neither) and --PREFIXlog (instead of them).
void AddSessionOptions(CLI::App* sub, const std::string& prefix, const std::string& what,
                       std::string* log1, std::string* log2, std::string* merged);

/// The pipeline configuration: `config_path` (the defaults when empty), then --model and
/// --calibration1/2 when given. Throws InputError for an unknown model.
PipelineConfig ConfigFromArgs(const std::string& config_path, const std::string& model,
                              const std::string& calibration1, const std::string& calibration2);

/// Adds --model, --calibration1 and --calibration2 with their help.
void AddModelOptions(CLI::App* sub, std::string* model, std::string* calibration1,
                     std::string* calibration2);

}  // namespace kinecal::cli
