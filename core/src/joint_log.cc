#include "kinecal/joint_log.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"
#include "kinecal/text.h"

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

bool IsSkipped(std::string_view line) {
  const std::string_view t = TrimBlanks(line);
  return t.empty() || t.front() == '#';
}

// Calls line(text) for every line of a text held in memory (without the '\n').
template <typename OnLine>
void ForEachLine(std::string_view text, OnLine&& on_line) {
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    on_line(text.substr(0, end));
    if (end == std::string_view::npos) break;
    text.remove_prefix(end + 1);
  }
}

// The same for a file, read in fixed-size chunks: a log of 100 MB never sits in memory whole
// (fewer page faults, no copy of the file).
constexpr std::size_t kChunkBytes = std::size_t{1} << 20;

// The size of a file, 0 if it cannot be read (opening it then reports the error).
std::size_t FileBytes(const std::string& path) {
  std::error_code error;
  const std::uintmax_t bytes = std::filesystem::file_size(path, error);
  return error ? 0 : static_cast<std::size_t>(bytes);
}

template <typename OnLine>
void ForEachLineOfFile(const std::string& path, OnLine&& on_line) {
  RefuseDirectory(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", std::string("cannot open: ") + std::strerror(errno));
  std::vector<char> buffer(kChunkBytes);
  std::size_t kept = 0;  // bytes of an unfinished line carried over from the previous chunk
  while (true) {
    if (kept == buffer.size()) buffer.resize(2 * buffer.size());  // a line longer than a chunk
    in.read(buffer.data() + kept, static_cast<std::streamsize>(buffer.size() - kept));
    const std::size_t filled = kept + static_cast<std::size_t>(in.gcount());
    if (in.bad()) throw InputError(path, 0, "", "read failed");
    const bool at_end = in.eof() || filled == kept;
    std::string_view text(buffer.data(), filled);
    const std::size_t last_newline = text.rfind('\n');
    if (at_end) {
      ForEachLine(text, on_line);
      return;
    }
    if (last_newline == std::string_view::npos) {
      kept = filled;
      continue;
    }
    ForEachLine(text.substr(0, last_newline), on_line);
    kept = filled - last_newline - 1;
    std::memmove(buffer.data(), buffer.data() + last_newline + 1, kept);
  }
}

}  // namespace

namespace detail {

// Parses a header-led table line by line, passing the `wanted` columns of each data row to a
// sink (wanted[0] is the time column, which must increase strictly). All errors name source,
// line and column.
class TableParser {
 public:
  TableParser(const std::string& source, std::vector<std::string> wanted)
      : source_(source), wanted_(std::move(wanted)), row_(wanted_.size()) {}

  template <typename Sink>
  void Line(std::string_view line, Sink&& sink) {
    ++lineno_;
    if (lineno_ == 1) line = WithoutUtf8Bom(line);
    if (IsSkipped(line)) return;
    if (header_.empty()) {
      Header(line);
      return;
    }
    const int count = ForEachField(line, comma_separated_, [&](int i, std::string_view f) {
      if (i >= num_fields_ || slot_[i] < 0) return;
      if (!f.empty() && f.front() == '+') f.remove_prefix(1);
      double v = 0.0;
      const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
      if (ec != std::errc() || end != f.data() + f.size()) {
        throw InputError(source_, lineno_, header_[i], "not a number: '" + std::string(f) + "'");
      }
      if (!std::isfinite(v)) {
        throw InputError(source_, lineno_, header_[i],
                         "not a finite number: '" + std::string(f) + "'");
      }
      row_[slot_[i]] = v;
    });
    if (count < num_fields_) {
      throw InputError(source_, lineno_, header_[count],
                       "short row: " + std::to_string(count) + " fields, the header has " +
                           std::to_string(num_fields_));
    }
    if (count > num_fields_) {
      throw InputError(source_, lineno_, "",
                       "long row: " + std::to_string(count) + " fields, the header has " +
                           std::to_string(num_fields_));
    }
    if (rows_ > 0 && !(row_[0] > previous_time_)) {
      throw InputError(source_, lineno_, wanted_[0],
                       "timestamps go backwards: " + std::to_string(row_[0]) +
                           " is not after the previous row's " + std::to_string(previous_time_));
    }
    previous_time_ = row_[0];
    ++rows_;
    sink(row_.data());
  }

  // Checks that the table had a header and at least one data row.
  void Finish() const {
    if (header_.empty()) throw InputError(source_, 0, "", "empty log: no header row");
    if (rows_ == 0) throw InputError(source_, header_line_, "", "empty log: no data rows");
  }

 private:
  void Header(std::string_view line) {
    header_line_ = lineno_;
    comma_separated_ = line.find(',') != std::string_view::npos;
    ForEachField(line, comma_separated_, [&](int, std::string_view f) { header_.emplace_back(f); });
    num_fields_ = static_cast<int>(header_.size());
    slot_.assign(header_.size(), -1);
    for (std::size_t k = 0; k < wanted_.size(); ++k) {
      int found = -1;
      for (int i = 0; i < num_fields_; ++i) {
        if (header_[i] != wanted_[k]) continue;
        if (found >= 0) throw InputError(source_, lineno_, wanted_[k], "column appears twice");
        found = i;
      }
      if (found < 0) {
        throw InputError(source_, lineno_, wanted_[k],
                         "missing column (the header row must name it)");
      }
      slot_[found] = static_cast<int>(k);
    }
  }

  std::string source_;
  std::vector<std::string> wanted_;
  std::vector<double> row_;
  std::vector<std::string> header_;
  std::vector<int> slot_;  // slot_[i]: index into wanted_ of header column i, or -1 (ignored)
  int num_fields_ = 0;
  bool comma_separated_ = false;
  int lineno_ = 0;
  int header_line_ = 0;
  std::size_t rows_ = 0;
  double previous_time_ = 0.0;
};

}  // namespace detail

namespace {

using detail::TableParser;

std::vector<std::string> RtdeColumns() {
  std::vector<std::string> wanted{kRtdeTime};
  for (const auto& name : JointColumns(kRtdeJointPrefix)) wanted.push_back(name);
  return wanted;
}

std::vector<std::string> MergedColumns() {
  std::vector<std::string> wanted{kMergedTime};
  for (const auto& name : JointColumns(kMergedRobot1Prefix)) wanted.push_back(name);
  for (const auto& name : JointColumns(kMergedRobot2Prefix)) wanted.push_back(name);
  return wanted;
}

// Rows to reserve for a table of `total_bytes` whose first data row is `row_bytes` long (plus its
// newline), with a quarter to spare for longer rows: the columns then grow without the copies and
// fresh pages of repeated doubling, which made parsing grow faster than the log.
std::size_t EstimatedRows(std::size_t total_bytes, std::size_t row_bytes) {
  return total_bytes / (row_bytes + 1) / 4 * 5 + 1;
}

void Reserve(std::size_t rows, JointLog* log) {
  log->t.reserve(rows);
  log->q.reserve(rows);
}

void Reserve(std::size_t rows, MergedLog* log) {
  log->t.reserve(rows);
  log->q1.reserve(rows);
  log->q2.reserve(rows);
}

// Appends one parsed row (time, then the joint columns in the order of RtdeColumns or
// MergedColumns) to a log.
void AppendRow(const double* row, JointLog* log) {
  log->t.push_back(row[0]);
  log->q.emplace_back(Eigen::Map<const Vector6d>(row + 1));
}

void AppendRow(const double* row, MergedLog* log) {
  log->t.push_back(row[0]);
  log->q1.emplace_back(Eigen::Map<const Vector6d>(row + 1));
  log->q2.emplace_back(Eigen::Map<const Vector6d>(row + 1 + kLogJoints));
}

// Feeds every line that `for_each_line` produces through a parser into a log; `total_bytes` is
// the size of the whole text (0 if unknown).
template <typename Log, typename ForEach>
Log LogFrom(const std::string& source, std::vector<std::string> columns, std::size_t total_bytes,
            ForEach&& for_each_line) {
  TableParser parser(source, std::move(columns));
  Log log;
  for_each_line([&](std::string_view line) {
    parser.Line(line, [&](const double* row) {
      if (log.size() == 0) Reserve(EstimatedRows(total_bytes, line.size()), &log);
      AppendRow(row, &log);
    });
  });
  parser.Finish();
  return log;
}

}  // namespace

RtdeLineParser::RtdeLineParser(const std::string& source_name)
    : parser_(std::make_unique<TableParser>(source_name, RtdeColumns())) {}
RtdeLineParser::~RtdeLineParser() = default;
RtdeLineParser::RtdeLineParser(RtdeLineParser&&) noexcept = default;
RtdeLineParser& RtdeLineParser::operator=(RtdeLineParser&&) noexcept = default;

void RtdeLineParser::Line(std::string_view line, JointLog* rows) {
  parser_->Line(line, [&](const double* row) { AppendRow(row, rows); });
}

void RtdeLineParser::Finish() const { parser_->Finish(); }

JointLog ParseRtdeLog(std::string_view text, const std::string& source_name) {
  return LogFrom<JointLog>(source_name, RtdeColumns(), text.size(),
                           [&](auto&& on_line) { ForEachLine(text, on_line); });
}

JointLog ReadRtdeLog(const std::string& path) {
  return LogFrom<JointLog>(path, RtdeColumns(), FileBytes(path),
                           [&](auto&& on_line) { ForEachLineOfFile(path, on_line); });
}

MergedLog ParseMergedLog(std::string_view text, const std::string& source_name) {
  return LogFrom<MergedLog>(source_name, MergedColumns(), text.size(),
                            [&](auto&& on_line) { ForEachLine(text, on_line); });
}

MergedLog ReadMergedLog(const std::string& path) {
  return LogFrom<MergedLog>(path, MergedColumns(), FileBytes(path),
                            [&](auto&& on_line) { ForEachLineOfFile(path, on_line); });
}

}  // namespace kinecal
