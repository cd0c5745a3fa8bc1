#include "kinecal/study/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"

namespace kinecal::study {
namespace {

std::map<std::string, std::string> Coordinates(const std::vector<base::Override>& sweep) {
  std::map<std::string, std::string> m;
  for (const base::Override& o : sweep) m[o.key] = o.value;
  return m;
}

std::string Label(const PointSummary& p) {
  return p.sweep.empty() ? std::string("scenario") : base::DescribeOverrides(p.sweep);
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

nlohmann::json SetsJson(const std::vector<base::Override>& sets) {
  nlohmann::json j = nlohmann::json::array();
  for (const base::Override& o : sets) j.push_back({{"key", o.key}, {"value", o.value}});
  return j;
}

}  // namespace

nlohmann::json BaselineJson(const std::string& scenario, int trials,
                            const std::vector<base::Override>& sets, const Tolerance& tol,
                            const std::vector<PointSummary>& points) {
  nlohmann::json j;
  j["scenario"] = scenario;
  j["trials"] = trials;
  j["sets"] = SetsJson(sets);
  j["tolerance"] = {{"relative", tol.relative},
                    {"absolute_mm", tol.absolute_mm},
                    {"absolute_deg", tol.absolute_deg},
                    {"extra_failures", tol.extra_failures}};
  j["tolerance_rule"] =
      "worse when current > baseline + max(absolute, relative * baseline), for the median and "
      "p90 of each error; failures worse when current > baseline + extra_failures";
  j["points"] = nlohmann::json::array();
  for (const PointSummary& p : points) j["points"].push_back(ToJson(p));
  return j;
}

Baseline ParseBaseline(const nlohmann::json& j, const std::string& source) {
  Baseline b;
  try {
    b.scenario = j.at("scenario").get<std::string>();
    b.trials = IntFromJson(j.at("trials"), source, "trials");
    for (const auto& s : j.at("sets")) {
      b.sets.push_back({s.at("key").get<std::string>(), s.at("value").get<std::string>()});
    }
    const nlohmann::json& t = j.at("tolerance");
    b.tolerance.relative = t.at("relative").get<double>();
    b.tolerance.absolute_mm = t.at("absolute_mm").get<double>();
    b.tolerance.absolute_deg = t.at("absolute_deg").get<double>();
    if (t.contains("extra_failures")) {
      b.tolerance.extra_failures =
          IntFromJson(t.at("extra_failures"), source, "tolerance.extra_failures");
    }
    for (const auto& p : j.at("points")) b.points.push_back(PointSummaryFromJson(p, source));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, 0, "", std::string("malformed baseline: ") + e.what());
  }
  return b;
}

Baseline ParseBaselineText(const std::string& text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, 0, "", std::string("not JSON: ") + e.what());
  }
  return ParseBaseline(j, source);
}

Baseline ReadBaseline(const std::string& path) { return ParseBaselineText(ReadFile(path), path); }

void CheckBaselineMatches(const Baseline& b, const std::string& scenario, int trials,
                          const std::vector<base::Override>& sets, const std::string& source) {
  if (b.scenario != scenario || b.trials != trials ||
      base::DescribeOverrides(b.sets) != base::DescribeOverrides(sets)) {
    throw InputError(source, 0, "",
                     "the baseline is of another study (scenario '" + b.scenario + "', " +
                         std::to_string(b.trials) + " trials, --set " +
                         base::DescribeOverrides(b.sets) + "); this study: '" + scenario + "', " +
                         std::to_string(trials) + " trials, --set " +
                         base::DescribeOverrides(sets));
  }
}

Comparison CompareWithBaseline(const Baseline& b, const std::string& scenario, int trials,
                               const std::vector<base::Override>& sets,
                               const std::vector<PointSummary>& current,
                               const std::string& source) {
  CheckBaselineMatches(b, scenario, trials, sets, source);
  Comparison c;
  char buf[400];
  for (const PointSummary& base : b.points) {
    const PointSummary* cur = nullptr;
    for (const PointSummary& p : current) {
      if (Coordinates(p.sweep) == Coordinates(base.sweep)) cur = &p;
    }
    const std::string label = Label(base);
    if (!cur) {
      c.report += label + ": missing from this study  WORSE\n";
      ++c.worse;
      continue;
    }
    const bool fail_worse = cur->failed > base.failed + b.tolerance.extra_failures;
    std::snprintf(buf, sizeof buf, "%s: failures %d -> %d  %s\n", label.c_str(), base.failed,
                  cur->failed, fail_worse ? "WORSE" : "ok");
    c.report += buf;
    ++c.compared;
    c.worse += fail_worse ? 1 : 0;
    for (const auto& [name, q] : base.errors) {
      const auto it = cur->errors.find(name);
      const double abs_tol = EndsWith(name, "_deg") ? b.tolerance.absolute_deg : b.tolerance.absolute_mm;
      const std::pair<const char*, double> figures[2] = {{"median", q.median}, {"p90", q.p90}};
      for (int k = 0; k < 2; ++k) {
        const double was = figures[k].second;
        if (std::isnan(was)) continue;
        const double now = it == cur->errors.end() ? NAN : (k == 0 ? it->second.median : it->second.p90);
        const double allowed = was + std::max(abs_tol, b.tolerance.relative * std::fabs(was));
        const bool worse = !(now <= allowed);
        std::snprintf(buf, sizeof buf, "%s: %s %s %.6g -> %.6g (%+.3g, allowed up to %.6g)  %s\n",
                      label.c_str(), name.c_str(), figures[k].first, was, now, now - was, allowed,
                      worse ? "WORSE" : "ok");
        c.report += buf;
        ++c.compared;
        c.worse += worse ? 1 : 0;
      }
    }
  }
  std::snprintf(buf, sizeof buf, "%d of %d figures worse than the baseline allows\n", c.worse,
                c.compared);
  c.report += buf;
  return c;
}

}  // namespace kinecal::study
