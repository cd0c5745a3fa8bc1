#include "kinecal/joint_log.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"

namespace kinecal {
namespace {

// Column names of the two formats.
constexpr const char* kRtdeTime = "timestamp";
constexpr const char* kRtdeJointPrefix = "actual_q_";
constexpr const char* kMergedTime = "t";
constexpr const char* kMergedRobot1Prefix = "q1_";
constexpr const char* kMergedRobot2Prefix = "q2_";

std::vector<std::string> JointColumns(const std::string& prefix) {
  std::vector<std::string> names;
  for (int j = 0; j < kLogJoints; ++j) names.push_back(prefix + std::to_string(j));
  return names;
}

// Used to estimate the number of rows from the file size, to reserve memory once.
constexpr std::size_t kTypicalFieldBytes = 16;

bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsBlank(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsBlank(s.back())) s.remove_suffix(1);
  return s;
}

// Splits one line into fields: at commas (each field trimmed) or at runs of blanks. Calls
// visit(index, field) for each and returns the number of fields.
template <typename Visit>
int SplitFields(std::string_view line, bool comma_separated, Visit&& visit) {
  int index = 0;
  if (comma_separated) {
    while (true) {
      const std::size_t comma = line.find(',');
      visit(index++, Trim(line.substr(0, comma)));
      if (comma == std::string_view::npos) break;
      line.remove_prefix(comma + 1);
    }
    return index;
  }
  std::size_t i = 0;
  while (true) {
    while (i < line.size() && IsBlank(line[i])) ++i;
    if (i == line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && !IsBlank(line[i])) ++i;
    visit(index++, line.substr(start, i - start));
  }
  return index;
}

// Reads the next line (without its '\n') from text at *pos; returns false at the end.
bool NextLine(std::string_view text, std::size_t* pos, std::string_view* line) {
  if (*pos >= text.size()) return false;
  const std::size_t end = text.find('\n', *pos);
  const std::size_t stop = end == std::string_view::npos ? text.size() : end;
  *line = text.substr(*pos, stop - *pos);
  *pos = stop + 1;
  return true;
}

bool IsSkipped(std::string_view line) {
  const std::string_view t = Trim(line);
  return t.empty() || t.front() == '#';
}

// A table with the wanted columns only, row-major: values[row * wanted.size() + k].
struct Table {
  std::vector<double> values;
  std::size_t rows = 0;
};

// Parses a header-led table, keeping the `wanted` columns (wanted[0] is the time column, which
// must increase strictly). All errors name source, line and column.
Table ParseTable(std::string_view text, const std::string& source,
                 const std::vector<std::string>& wanted) {
  std::size_t pos = 0;
  std::string_view line;
  int lineno = 0;
  bool have_header = false;
  while (NextLine(text, &pos, &line)) {
    ++lineno;
    if (!IsSkipped(line)) {
      have_header = true;
      break;
    }
  }
  if (!have_header) throw InputError(source, 0, "", "empty log: no header row");
  const int header_line = lineno;
  const bool comma_separated = line.find(',') != std::string_view::npos;

  std::vector<std::string> header;
  SplitFields(line, comma_separated, [&](int, std::string_view f) { header.emplace_back(f); });
  const int num_fields = static_cast<int>(header.size());
  // slot[i] = index into `wanted` of header column i, or -1 if the column is ignored.
  std::vector<int> slot(header.size(), -1);
  for (std::size_t k = 0; k < wanted.size(); ++k) {
    int found = -1;
    for (int i = 0; i < num_fields; ++i) {
      if (header[i] != wanted[k]) continue;
      if (found >= 0) throw InputError(source, header_line, wanted[k], "column appears twice");
      found = i;
    }
    if (found < 0) {
      throw InputError(source, header_line, wanted[k],
                       "missing column (the header row must name it)");
    }
    slot[found] = static_cast<int>(k);
  }

  Table table;
  const std::size_t width = wanted.size();
  table.values.reserve(width * (text.size() / (kTypicalFieldBytes * header.size() + 1) + 1));
  std::vector<double> row(width);
  double previous_time = 0.0;
  while (NextLine(text, &pos, &line)) {
    ++lineno;
    if (IsSkipped(line)) continue;
    const int count = SplitFields(line, comma_separated, [&](int i, std::string_view f) {
      if (i >= num_fields || slot[i] < 0) return;
      const std::string& name = header[i];
      if (!f.empty() && f.front() == '+') f.remove_prefix(1);
      double v = 0.0;
      const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
      if (ec != std::errc() || end != f.data() + f.size()) {
        throw InputError(source, lineno, name, "not a number: '" + std::string(f) + "'");
      }
      if (!std::isfinite(v)) {
        throw InputError(source, lineno, name, "not a finite number: '" + std::string(f) + "'");
      }
      row[slot[i]] = v;
    });
    if (count < num_fields) {
      throw InputError(source, lineno, header[count],
                       "short row: " + std::to_string(count) + " fields, the header has " +
                           std::to_string(num_fields));
    }
    if (count > num_fields) {
      throw InputError(source, lineno, "",
                       "long row: " + std::to_string(count) + " fields, the header has " +
                           std::to_string(num_fields));
    }
    if (table.rows > 0 && !(row[0] > previous_time)) {
      throw InputError(source, lineno, wanted[0],
                       "timestamps go backwards: " + std::to_string(row[0]) +
                           " is not after the previous row's " + std::to_string(previous_time));
    }
    previous_time = row[0];
    table.values.insert(table.values.end(), row.begin(), row.end());
    ++table.rows;
  }
  if (table.rows == 0) throw InputError(source, header_line, "", "empty log: no data rows");
  return table;
}

Vector6d JointsAt(const Table& table, std::size_t width, std::size_t row, std::size_t first) {
  return Eigen::Map<const Vector6d>(table.values.data() + row * width + first);
}

}  // namespace

JointLog ParseRtdeLog(std::string_view text, const std::string& source_name) {
  std::vector<std::string> wanted{kRtdeTime};
  for (const auto& name : JointColumns(kRtdeJointPrefix)) wanted.push_back(name);
  const Table table = ParseTable(text, source_name, wanted);
  JointLog log;
  log.t.resize(table.rows);
  log.q.resize(table.rows);
  for (std::size_t r = 0; r < table.rows; ++r) {
    log.t[r] = table.values[r * wanted.size()];
    log.q[r] = JointsAt(table, wanted.size(), r, 1);
  }
  return log;
}

JointLog ReadRtdeLog(const std::string& path) { return ParseRtdeLog(ReadFile(path), path); }

MergedLog ParseMergedLog(std::string_view text, const std::string& source_name) {
  std::vector<std::string> wanted{kMergedTime};
  for (const auto& name : JointColumns(kMergedRobot1Prefix)) wanted.push_back(name);
  for (const auto& name : JointColumns(kMergedRobot2Prefix)) wanted.push_back(name);
  const Table table = ParseTable(text, source_name, wanted);
  MergedLog log;
  log.t.resize(table.rows);
  log.q1.resize(table.rows);
  log.q2.resize(table.rows);
  for (std::size_t r = 0; r < table.rows; ++r) {
    log.t[r] = table.values[r * wanted.size()];
    log.q1[r] = JointsAt(table, wanted.size(), r, 1);
    log.q2[r] = JointsAt(table, wanted.size(), r, 1 + kLogJoints);
  }
  return log;
}

MergedLog ReadMergedLog(const std::string& path) { return ParseMergedLog(ReadFile(path), path); }

}  // namespace kinecal
