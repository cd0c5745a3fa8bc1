#include "kinecal/study/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "kinecal/atomic_file.h"

namespace kinecal::study {
namespace {

namespace fs = std::filesystem;

constexpr int kHistogramBins = 20;
constexpr int kMaxHistogramSeries = 8;  // more points than this: one pooled histogram

struct Metric {
  const char* column;
  const char* label;
};
const Metric kPlotMetrics[] = {{"err_M_mm", "T_M1_M2 translation error [mm]"},
                               {"err_M_deg", "T_M1_M2 rotation error [deg]"}};

std::string Fmt(double x) {
  if (std::isnan(x)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

// A control character (0x00-0x1f, 0x7f) as a space: in a data file it would end a line or a
// field, in a script a command.
char SpaceForControl(char c) {
  const auto u = static_cast<unsigned char>(c);
  return (u < 0x20 || u == 0x7f) ? ' ' : c;
}

// A data-file token: double-quoted, without quotes, whitespace or control characters inside.
std::string DataToken(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    c = SpaceForControl(c);
    out += (c == '"' || c == ' ') ? '_' : c;
  }
  return out + "\"";
}

// A comment line of a data file: control characters as spaces.
std::string DataComment(const std::string& s) {
  std::string out = "# ";
  for (char c : s) out += SpaceForControl(c);
  return out + "\n";
}

const char* kTerminal =
    "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 900,520 noenhanced } "
    "else { set terminal png size 900,520 noenhanced }\n";

// Writes the data files and the script; returns the names of the PNGs it will draw, with
// captions.
std::vector<std::pair<std::string, std::string>> WritePlotScript(
    const fs::path& plots, const ReportInput& in, const std::vector<TrialRow>& rows,
    const std::vector<PointSummary>& points) {
  std::vector<std::pair<std::string, std::string>> pngs;
  std::string gp = kTerminal;
  gp += "set grid ytics\nset style fill solid 0.35 border -1\n";
  // Box plots: each error against each swept key (pooled over the other keys).
  for (std::size_t a = 0; a < in.axes.size(); ++a) {
    const std::string data = "box_" + std::to_string(a) + ".dat";
    std::string text = "# value err_M_mm err_M_deg\n";
    for (const TrialRow& r : rows) {
      if (!r.ok()) continue;
      text += DataToken(r.sweep[a]) + " " + Fmt(r.numbers[0]) + " " + Fmt(r.numbers[1]) + "\n";
    }
    WriteFileAtomic((plots / data).string(), text);
    for (int m = 0; m < 2; ++m) {
      const std::string png = "box_" + std::to_string(a) + "_" + kPlotMetrics[m].column + ".png";
      gp += "set output " + GnuplotString(png) + "\n";
      gp += "set style data boxplot\nset style boxplot sorted\nset boxwidth 0.5\n";
      gp += "set xlabel " + GnuplotString(in.axes[a].key) + "\nset ylabel " + GnuplotString(kPlotMetrics[m].label) + "\n";
      gp += "set title " + GnuplotString(in.scenario_name + ": " + kPlotMetrics[m].label + " against " + in.axes[a].key) + "\n";
      gp += "plot " + GnuplotString(data) + " using (1.0):" + std::to_string(m + 2) + ":(0.5):1 notitle\n";
      gp += "unset style\n";
      pngs.push_back({"plots/" + png, std::string(kPlotMetrics[m].label) + " against " + in.axes[a].key});
    }
  }
  // Histograms of the errors, one series per point (pooled when there are many points).
  const bool per_point = points.size() <= static_cast<std::size_t>(kMaxHistogramSeries);
  for (int m = 0; m < 2; ++m) {
    const std::string data = std::string("hist_") + kPlotMetrics[m].column + ".dat";
    std::string text;
    double lo = INFINITY, hi = -INFINITY;
    const std::size_t series = per_point ? points.size() : 1;
    for (std::size_t p = 0; p < series; ++p) {
      text += DataComment(per_point ? base::DescribeOverrides(points[p].sweep)
                                    : std::string("all points"));
      for (const TrialRow& r : rows) {
        if (!r.ok() || (per_point && static_cast<std::size_t>(r.point) != p)) continue;
        const double x = r.numbers[m];
        lo = std::min(lo, x);
        hi = std::max(hi, x);
        text += Fmt(x) + "\n";
      }
      text += "\n\n";
    }
    if (!(hi >= lo)) continue;  // no ok rows
    WriteFileAtomic((plots / data).string(), text);
    const double width = hi > lo ? (hi - lo) / kHistogramBins : std::max(std::fabs(hi) * 0.1, 1e-12);
    const std::string png = std::string("hist_") + kPlotMetrics[m].column + ".png";
    gp += "set output " + GnuplotString(png) + "\n";
    gp += "set xlabel " + GnuplotString(kPlotMetrics[m].label) + "\nset ylabel 'trials'\n";
    gp += "set title " + GnuplotString(in.scenario_name + ": histogram of the " + kPlotMetrics[m].label) + "\n";
    char buf[128];
    std::snprintf(buf, sizeof buf, "w = %.17g\nbin(x) = w * floor(x / w) + w / 2\nset boxwidth w\n", width);
    gp += buf;
    gp += "set style fill transparent solid 0.4 border -1\nplot ";
    for (std::size_t p = 0; p < series; ++p) {
      if (p > 0) gp += ", ";
      const std::string title =
          per_point ? (points[p].sweep.empty() ? std::string("all trials")
                                               : base::DescribeOverrides(points[p].sweep))
                    : std::string("all points");
      gp += GnuplotString(data) + " index " + std::to_string(p) +
            " using (bin($1)):(1.0) smooth frequency with boxes title " + GnuplotString(title);
    }
    gp += "\nset style fill solid 0.35 border -1\n";
    pngs.push_back({"plots/" + png, std::string("Histogram of the ") + kPlotMetrics[m].label});
  }
  WriteFileAtomic((plots / "plots.gp").string(), gp);
  return pngs;
}

}  // namespace

std::string GnuplotString(const std::string& text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') {
      out += "''";
    } else {
      out += SpaceForControl(c);
    }
  }
  return out + "'";
}

std::string WriteReport(const std::string& dir, const ReportInput& in,
                        const std::vector<TrialRow>& rows, const std::vector<PointSummary>& points,
                        const ReportOptions& options) {
  std::string md = "# Monte Carlo study: " + in.scenario_name + "\n\n";
  md += "- Scenario: `" + in.scenario_path + "`\n";
  md += "- Trials per sweep point: " + std::to_string(in.trials) + "; rows: " +
        std::to_string(rows.size()) + " of " + std::to_string(in.expected) +
        (rows.size() == in.expected ? " (complete)" : " (INCOMPLETE: run the same command again)") + "\n";
  if (!in.sets.empty()) md += "- Set: `" + base::DescribeOverrides(in.sets) + "`\n";
  for (const base::SweepAxis& a : in.axes) {
    std::string values;
    for (const std::string& v : a.values) values += (values.empty() ? "" : ", ") + v;
    md += "- Swept: `" + a.key + "` = " + values + "\n";
  }
  md += "- Seeds: TrialSeed = SplitMix64(SplitMix64(SplitMix64(scenario seed) ^ point) ^ trial)\n";
  md += "- Errors are of the estimate against the simulator's truth, over the trials with status ok.\n\n";
  md += "## Per sweep point\n\n| point |";
  for (const base::SweepAxis& a : in.axes) md += " " + a.key + " |";
  md += " trials | ok | failed | T_M1_M2 mm: median / p90 / p99 | T_M1_M2 deg: median / p90 / p99 |"
        " coupler mm: median / p90 | coupler deg: median / p90 |\n|---|";
  for (std::size_t i = 0; i < in.axes.size(); ++i) md += "---|";
  md += "---:|---:|---:|---:|---:|---:|---:|\n";
  for (const PointSummary& p : points) {
    md += "| " + std::to_string(p.point) + " |";
    for (const base::Override& o : p.sweep) md += " " + o.value + " |";
    const Quantiles& mm = p.errors.at("err_M_mm");
    const Quantiles& deg = p.errors.at("err_M_deg");
    const Quantiles& emm = p.errors.at("err_E_mm");
    const Quantiles& edeg = p.errors.at("err_E_deg");
    md += " " + std::to_string(p.trials) + " | " + std::to_string(p.ok) + " | " +
          std::to_string(p.failed) + " | " + Fmt(mm.median) + " / " + Fmt(mm.p90) + " / " +
          Fmt(mm.p99) + " | " + Fmt(deg.median) + " / " + Fmt(deg.p90) + " / " + Fmt(deg.p99) +
          " | " + Fmt(emm.median) + " / " + Fmt(emm.p90) + " | " + Fmt(edeg.median) + " / " +
          Fmt(edeg.p90) + " |\n";
  }
  std::map<std::string, std::string> first_reason;
  for (const TrialRow& r : rows) {
    if (!r.ok() && !first_reason.count(r.status)) first_reason[r.status] = r.message;
  }
  if (!first_reason.empty()) {
    md += "\n## Failures\n\n| status | trials | first reason |\n|---|---:|---|\n";
    std::map<std::string, int> count;
    for (const TrialRow& r : rows) {
      if (!r.ok()) ++count[r.status];
    }
    for (const auto& [status, reason] : first_reason) {
      md += "| " + status + " | " + std::to_string(count[status]) + " | " + reason + " |\n";
    }
  }
  bool warned = false;
  for (const PointSummary& p : points) warned = warned || p.warned > 0;
  if (warned) {
    md += "\n## Warnings: data the pipeline dropped\n\n| point | trials | first warning |\n"
          "|---:|---:|---|\n";
    for (const PointSummary& p : points) {
      if (p.warned == 0) continue;
      md += "| " + std::to_string(p.point) + " | " + std::to_string(p.warned) + " of " +
            std::to_string(p.trials) + " | " + p.first_warning + " |\n";
    }
  }
  if (!in.budget_markdown.empty()) md += "\n## Error budget\n\n" + in.budget_markdown;
  md += "\n## Plots\n\n";
  std::string gnuplot;
  if (!options.plots) {
    md += "Plots were not requested (--no-plots).\n";
  } else if (!FindExecutable(options.gnuplot, &gnuplot)) {
    md += "gnuplot (`" + options.gnuplot +
          "`) was not found, so there are no plots (Debian: apt-get install gnuplot-nox).\n";
  } else {
    const fs::path plots = fs::path(dir) / "plots";
    fs::create_directories(plots);
    const auto pngs = WritePlotScript(plots, in, rows, points);
    const std::string log = (plots / "gnuplot.log").string();
    std::remove(log.c_str());  // the log of this run only
    const int rc = RunProgram({gnuplot, "plots.gp"}, {plots.string(), log});
    if (rc != 0) {
      md += "gnuplot failed (see plots/gnuplot.log); plots may be missing.\n";
    }
    for (const auto& [png, caption] : pngs) {
      if (fs::exists(fs::path(dir) / png)) md += "![" + caption + "](" + png + ")\n\n";
    }
    if (pngs.empty()) md += "No trial succeeded: nothing to plot.\n";
  }
  WriteFileAtomic((fs::path(dir) / "report.md").string(), md);
  return md;
}

}  // namespace kinecal::study
