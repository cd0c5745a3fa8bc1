// The scenario targets' fixed models: a scenario names its URDFs and its coupler file by path,
// and the loader checks that they exist and reads the coupler file. So that fuzzed text cannot
// make the loader open arbitrary files (/dev/zero, /proc/...), inputs holding '/' or '\\' (a
// YAML escape could spell a '/') are skipped, and the relative names resolve in
// KINECAL_FUZZ_MODELS, which holds the shipped models under plain names (ur10.urdf, ur5e.urdf,
// destaco_tp30.yaml; fuzz/CMakeLists.txt).
#pragma once

#include <string>

namespace kinecal::fuzz {

inline const std::string kModelsDir = KINECAL_FUZZ_MODELS;
/// The scenario's file name in messages; its directory is the one relative paths resolve in.
inline const std::string kScenarioPath = kModelsDir + "/scenario.yaml";

/// True when the text can name only files in kModelsDir.
inline bool NamesOnlyFixedModels(const std::string& text) {
  return text.find_first_of("/\\") == std::string::npos;
}

}  // namespace kinecal::fuzz
