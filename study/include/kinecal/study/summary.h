// Per-point statistics of a study: median, 90th and 99th percentile of the errors over the
// trials that succeeded, and the failures by status.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinecal/base/overrides.h"
#include "kinecal/study/trial_table.h"

namespace kinecal::study {

/// The p-quantile (0 <= p <= 1) of `values` by linear interpolation between order statistics
/// (Hyndman & Fan 1996, definition 7; numpy's default): h = (n - 1) p,
/// Q = x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h]). NaN for no values. NaN inputs
/// are ignored. Throws std::invalid_argument for p outside [0, 1].
double Percentile(std::vector<double> values, double p);

/// Median, p90, p99 of one error column.
struct Quantiles {
  double median = 0.0, p90 = 0.0, p99 = 0.0;
};

/// The error columns summarised per point, in this order.
const std::vector<std::string>& SummaryColumns();

struct PointSummary {
  int point = 0;
  std::vector<base::Override> sweep;         ///< the point's coordinates
  int trials = 0;                            ///< rows present
  int ok = 0;
  int failed = 0;                            ///< rows with status != ok
  std::map<std::string, int> failures;       ///< by status
  std::map<std::string, Quantiles> errors;   ///< by SummaryColumns() name, over ok rows
  /// Trials whose pipeline dropped data worth a warning (kinecal::DroppedDataWarnings; in the
  /// trial table's message column, TrialWarnings), and the first of their warnings.
  int warned = 0;
  std::string first_warning;
};

/// The dropped-data warnings a trial row carries in its message (each "warning: ..." part of
/// the " | "-separated message that FillRow writes), without the "warning: " prefix.
std::vector<std::string> TrialWarnings(const std::string& message);

/// Summaries of every point 0 .. n_points-1 (points without rows have trials == 0).
std::vector<PointSummary> Summarize(const std::vector<TrialRow>& rows,
                                    const std::vector<base::SweepAxis>& axes);

/// ToJson: `warnings` {trials, first} only for a point with warned trials.
nlohmann::json ToJson(const PointSummary& s);
/// Parses ToJson's form back (for baselines). Throws InputError naming `source`.
PointSummary PointSummaryFromJson(const nlohmann::json& j, const std::string& source);

/// A count of a baseline or summary file: InputError(source, 0, field, ...) unless `j` is a whole
/// number in int's range (nlohmann's get<int>() turns 1e300 into undefined behaviour).
int IntFromJson(const nlohmann::json& j, const std::string& source, const std::string& field);

}  // namespace kinecal::study
