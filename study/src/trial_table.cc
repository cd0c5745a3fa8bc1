#include "kinecal/study/trial_table.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"
#include "kinecal/text.h"

namespace kinecal::study {
namespace {

constexpr int kFixedLeading = 2;   // point, trial
constexpr int kFixedMiddle = 3;    // seed, status, message

std::string Number(double x) {
  if (std::isnan(x)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// A number as Number writes it: "" for NaN (a failed trial's figures), inf and -inf as %g writes
// them, any other finite number in full.
bool ParseDouble(const std::string& s, double* x) {
  if (s.empty()) {
    *x = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (s == "inf" || s == "-inf") {
    *x = s[0] == '-' ? -std::numeric_limits<double>::infinity()
                     : std::numeric_limits<double>::infinity();
    return true;
  }
  return ParseFiniteDouble(s, x);
}

std::string LineOf(const TrialRow& r, bool with_wall) {
  std::string out = std::to_string(r.point) + "," + std::to_string(r.trial);
  for (const std::string& v : r.sweep) out += "," + CsvQuote(v);
  out += "," + std::to_string(r.seed) + "," + CsvQuote(r.status) + "," + CsvQuote(r.message);
  for (double x : r.numbers) out += "," + Number(x);
  if (with_wall) out += "," + Number(r.sim_wall_s) + "," + Number(r.trial_wall_s);
  return out + "\n";
}

[[noreturn]] void Fail(const std::string& path, int line, const std::string& what) {
  throw InputError(path, line, "", what);
}

}  // namespace

TrialRow::TrialRow() {
  for (double& x : numbers) x = std::numeric_limits<double>::quiet_NaN();
}

const std::vector<std::string>& NumberColumnNames() {
  static const std::vector<std::string> kNames{
      "err_M_mm",     "err_M_deg",        "err_E_mm",     "err_E_deg",
      "std_x_mm",     "std_y_mm",         "std_z_mm",     "std_rx_deg",
      "std_ry_deg",   "std_rz_deg",       "calib_merged", "calib_stationary",
      "calib_dwells", "calib_subsets",    "calib_used",   "eval_used",
      // Against the truth (core/accuracy.h): the model's, then the rigid answer's (the same
      // numbers for the rigid model; the start of the kinematic one).
      "consistency_mm", "consistency_deg", "raw_mm", "aligned_mm", "aligned_deg",
      "rigid_consistency_mm", "rigid_raw_mm", "rigid_aligned_mm", "rigid_err_M_mm",
      // The model's predicted std of T_M1_M2's translation, sqrt(trace) of its covariance.
      "pred_M_mm"};
  return kNames;
}

int NumberColumn(const std::string& name) {
  const auto& names = NumberColumnNames();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::string CsvHeader(const std::vector<std::string>& sweep_keys) {
  std::string out = "point,trial";
  for (const std::string& k : sweep_keys) out += "," + CsvQuote(k);
  out += ",seed,status,message";
  for (const std::string& n : NumberColumnNames()) out += "," + n;
  return out + ",sim_wall_s,trial_wall_s\n";
}

std::string CsvLine(const TrialRow& row) { return LineOf(row, true); }
std::string CsvLineWithoutWallTime(const TrialRow& row) { return LineOf(row, false); }


bool ParseCsvLine(const std::string& line, std::size_t n_sweep, TrialRow* row) {
  const std::vector<std::string> f = SplitQuotedCsvLine(line);
  const std::size_t expected =
      kFixedLeading + n_sweep + kFixedMiddle + kNumberColumns + kWallColumns;
  if (f.size() != expected) return false;
  long long point = 0, trial = 0;
  constexpr long long kMaxIndex = std::numeric_limits<int>::max();
  if (!ParseInteger(f[0], &point) || !ParseInteger(f[1], &trial) || point < 0 || trial < 0 ||
      point > kMaxIndex || trial > kMaxIndex) {
    return false;
  }
  row->point = static_cast<int>(point);
  row->trial = static_cast<int>(trial);
  row->sweep.assign(f.begin() + kFixedLeading, f.begin() + kFixedLeading + n_sweep);
  std::size_t k = kFixedLeading + n_sweep;
  if (!ParseUnsigned(f[k], &row->seed)) return false;
  row->status = f[k + 1];
  row->message = f[k + 2];
  if (row->status.empty()) return false;
  k += kFixedMiddle;
  for (int i = 0; i < kNumberColumns; ++i) {
    if (!ParseDouble(f[k + i], &row->numbers[i])) return false;
  }
  k += kNumberColumns;
  return ParseDouble(f[k], &row->sim_wall_s) && ParseDouble(f[k + 1], &row->trial_wall_s);
}

namespace {

// Complete rows of a trials.csv; `complete_bytes` is the length up to the last '\n'.
std::vector<TrialRow> ParseTrials(const std::string& path, const std::string& text,
                                  const std::string& header, std::size_t n_sweep,
                                  std::size_t* complete_bytes) {
  std::vector<TrialRow> rows;
  const std::size_t last_nl = text.rfind('\n');
  *complete_bytes = last_nl == std::string::npos ? 0 : last_nl + 1;
  if (*complete_bytes == 0) return rows;
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < *complete_bytes) {
    const std::size_t nl = text.find('\n', pos);
    const std::string line = text.substr(pos, nl + 1 - pos);
    pos = nl + 1;
    ++line_no;
    if (line_no == 1) {
      if (line != header) {
        Fail(path, 1,
             "the header differs from this study's (" + header.substr(0, header.size() - 1) +
                 "): the directory holds another study; use a new --out");
      }
      continue;
    }
    TrialRow row;
    if (!ParseCsvLine(line, n_sweep, &row)) Fail(path, line_no, "malformed trial row");
    rows.push_back(std::move(row));
  }
  return rows;
}

void WriteAll(int fd, const std::string& s, const std::string& path) {
  std::size_t off = 0;
  while (off < s.size()) {
    const ssize_t n = ::write(fd, s.data() + off, s.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw OutputError(path, std::string("cannot write: ") + std::strerror(errno));
    }
    off += static_cast<std::size_t>(n);
  }
}

}  // namespace

TrialLog::TrialLog(const std::string& path, const std::string& header, std::size_t n_sweep)
    : path_(path) {
  std::string text;
  struct stat st;
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists) text = ReadFile(path);
  std::size_t complete = 0;
  existing_ = ParseTrials(path, text, header, n_sweep, &complete);
  for (const TrialRow& r : existing_) done_.insert({r.point, r.trial});
  torn_bytes_ = text.size() - complete;
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputError(path, std::string("cannot open for appending: ") + std::strerror(errno));
  if (torn_bytes_ > 0 && ::ftruncate(fd_, static_cast<off_t>(complete)) != 0) {
    throw OutputError(path, std::string("cannot cut the torn last line: ") + std::strerror(errno));
  }
  if (complete == 0) WriteAll(fd_, header, path_);
}

TrialLog::~TrialLog() {
  if (fd_ >= 0) ::close(fd_);
}

void TrialLog::Append(const TrialRow& row) {
  if (!done_.insert({row.point, row.trial}).second) return;
  WriteAll(fd_, CsvLine(row), path_);
}

std::vector<TrialRow> ReadTrialsCsv(const std::string& path, const std::string& header,
                                    std::size_t n_sweep) {
  return ParseTrialsCsv(ReadFile(path), path, header, n_sweep);
}

std::vector<TrialRow> ParseTrialsCsv(const std::string& text, const std::string& source_name,
                                     const std::string& header, std::size_t n_sweep) {
  std::size_t complete = 0;
  return ParseTrials(source_name, text, header, n_sweep, &complete);
}

}  // namespace kinecal::study
