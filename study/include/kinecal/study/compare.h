// Regression of a study against a committed baseline (`kinecal montecarlo ... --compare FILE`):
// the median and p90 of every error of every sweep point, and the failure count, must not be
// worse than the baseline's by more than the baseline's stated tolerance.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinecal/base/overrides.h"
#include "kinecal/study/summary.h"

namespace kinecal::study {

/// A figure is worse when current > baseline + max(absolute, relative * baseline); absolute is
/// absolute_mm for the *_mm columns and absolute_deg for the *_deg ones. Failures are worse
/// when current > baseline + extra_failures.
struct Tolerance {
  double relative = 0.25;
  double absolute_mm = 1e-3;
  double absolute_deg = 1e-4;
  int extra_failures = 0;
};

/// What a baseline file holds: the study it was made from and its per-point figures.
struct Baseline {
  std::string scenario;          ///< scenario name
  int trials = 0;
  std::vector<base::Override> sets;  ///< the --set overrides of the study
  Tolerance tolerance;
  std::vector<PointSummary> points;
};

/// The baseline JSON for a study's summary (what --write-baseline writes).
nlohmann::json BaselineJson(const std::string& scenario, int trials,
                            const std::vector<base::Override>& sets, const Tolerance& tolerance,
                            const std::vector<PointSummary>& points);
/// Parses a baseline file's JSON. Throws InputError naming `source` and the field.
Baseline ParseBaseline(const nlohmann::json& j, const std::string& source);
/// Parses the text of a baseline file (InputError naming `source` when it is not JSON, or as
/// ParseBaseline).
Baseline ParseBaselineText(const std::string& text, const std::string& source);
/// Reads and parses a baseline file (InputError also when it cannot be read).
Baseline ReadBaseline(const std::string& path);

struct Comparison {
  std::string report;  ///< one line per figure: baseline, current, difference, verdict
  int worse = 0;       ///< figures worse than the tolerance allows
  int compared = 0;
  bool ok() const { return worse == 0; }
};

/// Throws InputError naming `source` unless the baseline was made from a study of this scenario
/// name, trial count and --set overrides (checked before a study runs, and again by Compare).
void CheckBaselineMatches(const Baseline& baseline, const std::string& scenario, int trials,
                          const std::vector<base::Override>& sets, const std::string& source);

/// Compares the current study's points with the baseline's, matching points by their sweep
/// coordinates (a baseline point the study lacks counts as worse). Throws InputError naming
/// `source` when the study is not the baseline's (other scenario, trials or --set overrides).
Comparison CompareWithBaseline(const Baseline& baseline, const std::string& scenario, int trials,
                               const std::vector<base::Override>& sets,
                               const std::vector<PointSummary>& current,
                               const std::string& source);

}  // namespace kinecal::study
