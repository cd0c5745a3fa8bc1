// report.md of a study: the per-point table, failures, the error budget, and plots drawn by
// gnuplot (box plots of the errors against each swept key, error histograms) as PNG.
#pragma once

#include <string>
#include <vector>

#include "kinecal/base/overrides.h"
#include "kinecal/process.h"
#include "kinecal/study/summary.h"
#include "kinecal/study/trial_table.h"

namespace kinecal::study {

struct ReportOptions {
  bool plots = true;
  /// The gnuplot executable (a name looked up in PATH, or a path). When it is missing the report
  /// says so and has no plots.
  std::string gnuplot = "gnuplot";
};

/// What the report describes besides the rows.
struct ReportInput {
  std::string scenario_name;
  std::string scenario_path;
  int trials = 0;
  std::vector<base::Override> sets;
  std::vector<base::SweepAxis> axes;
  std::size_t expected = 0;
  std::string budget_markdown;  ///< empty unless a --budget study
};

/// `text` as a gnuplot string literal that is only ever data: single-quoted (no backquote,
/// macro or escape processing inside), each quote doubled, and each control character (a newline
/// would end the command and start another) replaced by a space. Every text a plot shows that
/// comes from a file or the command line (scenario name, swept keys and values) goes through it,
/// and gnuplot runs without a shell (kinecal/process.h).
std::string GnuplotString(const std::string& text);

/// Writes DIR/report.md (and DIR/plots/*.png when gnuplot runs) and returns the Markdown.
std::string WriteReport(const std::string& dir, const ReportInput& input,
                        const std::vector<TrialRow>& rows, const std::vector<PointSummary>& points,
                        const ReportOptions& options);

}  // namespace kinecal::study
