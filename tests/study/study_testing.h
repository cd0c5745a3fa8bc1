// Helpers for the study tests: a short variant of the paper scenario (few poses, short moves and
// dwells) so that a trial takes a fraction of a second, and file helpers.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "kinecal/atomic_file.h"
#include "kinecal_testing.h"

namespace kinecal::testing {

inline std::string ReplaceFirst(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

/// A fresh empty directory in the test's temporary directory.
inline std::string FreshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/study_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// scenarios/paper_ur10_pair.yaml with 6 calibration and 3 evaluation poses, short moves and
/// dwells (the stationary filter's min_dwell_s is lowered to match), written into `dir`.
inline std::string ShortPaperScenario(const std::string& dir) {
  std::string text = ReadFile(SourcePath("scenarios/paper_ur10_pair.yaml"));
  const std::string models = SourcePath("models");
  for (std::size_t at = text.find("../models"); at != std::string::npos; at = text.find("../models", at)) {
    text.replace(at, 9, models);
  }
  text = ReplaceFirst(text, "calibration: 37", "calibration: 6");
  text = ReplaceFirst(text, "evaluation: 21", "evaluation: 3");
  text = ReplaceFirst(text, "move_s: 1.2", "move_s: 0.5");
  text = ReplaceFirst(text, "hold_s: 0.2", "hold_s: 0.1");
  text = ReplaceFirst(text, "dwell_s: 0.8", "dwell_s: 0.6");
  text = ReplaceFirst(text, "min_dwell_s: 0.5", "min_dwell_s: 0.4");
  const std::string path = dir + "/short_paper.yaml";
  WriteFileAtomic(path, text);
  return path;
}

}  // namespace kinecal::testing
