// Shipped scenarios, shortened and written to the test's temporary directory, for CLI tests of
// `kinecal simulate` and `kinecal run`.
#pragma once

#include <functional>
#include <string>

#include "cli_testing.h"
#include "kinecal/atomic_file.h"
#include "kinecal_testing.h"

namespace kinecal::testing {

inline std::string ReplaceOnce(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

/// scenarios/<name>.yaml with `calib` + `eval` poses and short moves (the dwell is kept long
/// enough for the scenarios' stationary filter), plus `extra` YAML appended; returns its path.
inline std::string ShortScenarioFile(const std::string& name, int calib, int eval,
                                     const std::string& extra = "") {
  std::string text = ReadFile(SourcePath("scenarios/" + name + ".yaml"));
  const std::string models = SourcePath("models");
  for (std::size_t at = text.find("../models"); at != std::string::npos;
       at = text.find("../models", at)) {
    text.replace(at, 9, models);
  }
  text = ReplaceOnce(text, "calibration: 37", "calibration: " + std::to_string(calib));
  text = ReplaceOnce(text, "evaluation: 21", "evaluation: " + std::to_string(eval));
  text = ReplaceOnce(text, "move_s: 1.2", "move_s: 0.7");
  // One file per variant: tests of one binary run in parallel processes under ctest.
  const std::string path = Tmp("short_" + name + "_" + std::to_string(calib) + "_" +
                               std::to_string(eval) + "_" +
                               std::to_string(std::hash<std::string>{}(extra)) + ".yaml");
  WriteFileAtomic(path, text + extra);
  return path;
}

}  // namespace kinecal::testing
