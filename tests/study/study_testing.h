// Helpers for the study tests: a short variant of the paper scenario (few poses, short moves and
// holds) so that a trial takes a fraction of a second, and file helpers.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "../cli/sim_cli_testing.h"
#include "kinecal/atomic_file.h"
#include "kinecal_testing.h"

namespace kinecal::testing {

/// A fresh empty directory in the test's temporary directory.
inline std::string FreshDir(const std::string& name) { return FreshTempDir("study_" + name); }

/// scenarios/paper_ur10_pair.yaml with 8 calibration and 3 evaluation poses and short moves (the
/// dwells are kept, long enough for the scenario's stationary filter), written into `dir`.
inline std::string ShortPaperScenario(const std::string& dir) {
  std::string text = ReadFile(SourcePath("scenarios/paper_ur10_pair.yaml"));
  const std::string models = SourcePath("models");
  for (std::size_t at = text.find("../models"); at != std::string::npos; at = text.find("../models", at)) {
    text.replace(at, 9, models);
  }
  text = ReplaceOnce(text, "calibration: 37", "calibration: 8");
  text = ReplaceOnce(text, "evaluation: 21", "evaluation: 3");
  text = ReplaceOnce(text, "move_s: 1.2", "move_s: 0.5");
  text = ReplaceOnce(text, "hold_s: 0.2", "hold_s: 0.1");
  const std::string path = dir + "/short_paper.yaml";
  WriteFileAtomic(path, text);
  return path;
}

}  // namespace kinecal::testing
