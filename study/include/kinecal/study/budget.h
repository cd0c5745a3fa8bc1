// Error budget (`kinecal montecarlo ... --budget`): the scenario run with every error source
// switched off, with each source alone, and with all of them, so each source's share of the
// total error can be read off.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinecal/study/summary.h"

namespace kinecal::study {

/// The reserved sweep key of a budget study; its values are BudgetPointNames().
constexpr const char* kBudgetKey = "budget";

/// One error source: the scenario keys that turn it on (removing them turns it off).
struct ErrorSource {
  std::string name;               ///< e.g. "dh_deviations"
  std::string description;
  std::vector<std::string> keys;  ///< dotted keys ('*' allowed), removed when the source is off
};

/// DH deviations, encoder noise (noise and quantisation), timing (latency, jitter, drops, clock
/// offset and drift) and payload error, in this order.
const std::vector<ErrorSource>& ErrorSources();

/// The budget's points: "none", each source's name, "all".
std::vector<std::string> BudgetPointNames();

/// The scenario text for one budget point: all sources off except the named one ("none": all
/// off; "all": the scenario unchanged). Throws InputError("--budget", ...) for an unknown name.
std::string BudgetScenario(const std::string& yaml_text, const std::string& point);

/// Whether the scenario turns the source on at all (a source it does not have contributes 0).
bool ScenarioHasSource(const std::string& yaml_text, const ErrorSource& source);

/// One source's contribution: its errors alone and its share of the error the sources add to the
/// floor ("none") in quadrature: excess_i = max(0, median_i^2 - median_none^2) (0 for a source
/// the scenario lacks), share_i = excess_i / sum_j excess_j.
struct BudgetLine {
  std::string source;
  bool present = true;
  double median_mm = 0, p90_mm = 0, median_deg = 0, p90_deg = 0;  ///< T_M1_M2 errors
  double share_mm = 0, share_deg = 0;                             ///< in [0, 1]
};

struct BudgetTable {
  std::vector<BudgetLine> sources;  ///< in ErrorSources() order
  BudgetLine none, all;             ///< every source off / all on (share: none)
  /// sqrt(median_none^2 + sum_i excess_i), beside all.median: close if the sources are
  /// independent and add in quadrature.
  double rss_median_mm = 0, rss_median_deg = 0;
};

/// The table from a budget study's point summaries (one per BudgetPointNames() entry, in order).
BudgetTable MakeBudgetTable(const std::vector<PointSummary>& points, const std::string& yaml_text);

nlohmann::json ToJson(const BudgetTable& t);
/// A Markdown table for report.md.
std::string BudgetMarkdown(const BudgetTable& t);

}  // namespace kinecal::study
