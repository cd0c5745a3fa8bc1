#include "kinecal/study/summary.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "kinecal/input_error.h"

namespace kinecal::study {

double Percentile(std::vector<double> values, double p) {
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("Percentile: p outside [0, 1]");
  values.erase(std::remove_if(values.begin(), values.end(), [](double x) { return std::isnan(x); }),
               values.end());
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double h = static_cast<double>(values.size() - 1) * p;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

const std::vector<std::string>& SummaryColumns() {
  static const std::vector<std::string> kColumns{"err_M_mm", "err_M_deg", "err_E_mm", "err_E_deg"};
  return kColumns;
}

std::vector<std::string> TrialWarnings(const std::string& message) {
  static const std::string kPrefix = "warning: ", kSeparator = " | ";
  std::vector<std::string> out;
  std::size_t at = 0;
  while (at <= message.size()) {
    const std::size_t end = std::min(message.find(kSeparator, at), message.size());
    if (message.compare(at, kPrefix.size(), kPrefix) == 0) {
      out.push_back(message.substr(at + kPrefix.size(), end - at - kPrefix.size()));
    }
    at = end + kSeparator.size();
  }
  return out;
}

std::vector<PointSummary> Summarize(const std::vector<TrialRow>& rows,
                                    const std::vector<base::SweepAxis>& axes) {
  constexpr double kP90 = 0.90, kP99 = 0.99, kMedian = 0.5;
  const std::size_t n_points = base::GridSize(axes);
  std::vector<PointSummary> out(n_points);
  std::vector<std::map<std::string, std::vector<double>>> values(n_points);
  for (std::size_t p = 0; p < n_points; ++p) {
    out[p].point = static_cast<int>(p);
    out[p].sweep = base::GridPoint(axes, p);
  }
  for (const TrialRow& r : rows) {
    if (r.point < 0 || static_cast<std::size_t>(r.point) >= n_points) continue;
    PointSummary& s = out[r.point];
    ++s.trials;
    const std::vector<std::string> warnings = TrialWarnings(r.message);
    if (!warnings.empty()) {
      if (s.warned++ == 0) s.first_warning = warnings.front();
    }
    if (!r.ok()) {
      ++s.failed;
      ++s.failures[r.status];
      continue;
    }
    ++s.ok;
    for (const std::string& c : SummaryColumns()) {
      values[r.point][c].push_back(r.numbers[NumberColumn(c)]);
    }
  }
  for (std::size_t p = 0; p < n_points; ++p) {
    for (const std::string& c : SummaryColumns()) {
      const std::vector<double>& v = values[p][c];
      out[p].errors[c] = {Percentile(v, kMedian), Percentile(v, kP90), Percentile(v, kP99)};
    }
  }
  return out;
}

namespace {

nlohmann::json Num(double x) { return std::isnan(x) ? nlohmann::json(nullptr) : nlohmann::json(x); }

double NumFrom(const nlohmann::json& j) {
  return j.is_number() ? j.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

nlohmann::json ToJson(const PointSummary& s) {
  nlohmann::json j;
  j["point"] = s.point;
  j["sweep"] = nlohmann::json::object();
  for (const base::Override& o : s.sweep) j["sweep"][o.key] = o.value;
  j["trials"] = s.trials;
  j["ok"] = s.ok;
  j["failed"] = s.failed;
  j["failures"] = s.failures;
  if (s.warned > 0) j["warnings"] = {{"trials", s.warned}, {"first", s.first_warning}};
  for (const auto& [name, q] : s.errors) {
    j["errors"][name] = {{"median", Num(q.median)}, {"p90", Num(q.p90)}, {"p99", Num(q.p99)}};
  }
  return j;
}

PointSummary PointSummaryFromJson(const nlohmann::json& j, const std::string& source) {
  PointSummary s;
  try {
    s.point = IntFromJson(j.at("point"), source, "points.point");
    for (const auto& [k, v] : j.at("sweep").items()) s.sweep.push_back({k, v.get<std::string>()});
    s.trials = IntFromJson(j.at("trials"), source, "points.trials");
    s.ok = IntFromJson(j.at("ok"), source, "points.ok");
    s.failed = IntFromJson(j.at("failed"), source, "points.failed");
    if (j.contains("failures")) {
      const nlohmann::json& f = j.at("failures");
      if (!f.is_object()) throw InputError(source, 0, "points.failures", "expected an object");
      for (const auto& [k, v] : f.items()) s.failures[k] = IntFromJson(v, source, "points.failures");
    }
    for (const auto& [name, q] : j.at("errors").items()) {
      s.errors[name] = {NumFrom(q.at("median")), NumFrom(q.at("p90")), NumFrom(q.value("p99", nlohmann::json()))};
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, 0, "points", std::string("malformed point summary: ") + e.what());
  }
  return s;
}

int IntFromJson(const nlohmann::json& j, const std::string& source, const std::string& field) {
  constexpr int kMin = std::numeric_limits<int>::min(), kMax = std::numeric_limits<int>::max();
  if (j.is_number_unsigned()) {
    if (j.get<std::uint64_t>() <= static_cast<std::uint64_t>(kMax)) return j.get<int>();
  } else if (j.is_number_integer()) {
    const std::int64_t v = j.get<std::int64_t>();
    if (v >= kMin && v <= kMax) return static_cast<int>(v);
  } else if (j.is_number_float()) {
    const double x = j.get<double>();
    if (x >= kMin && x <= kMax && x == std::floor(x)) return static_cast<int>(x);
  }
  throw InputError(source, 0, field,
                   "expected a whole number in int's range, got " +
                       (j.is_number() ? j.dump() : std::string(j.type_name())));
}

}  // namespace kinecal::study
