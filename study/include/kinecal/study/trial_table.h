// The per-trial table of a study: one row per (sweep point, trial), as CSV lines. trials.csv is
// appended one whole line per write(2) as trials finish, so a killed study leaves complete rows
// plus at most one torn last line, which TrialLog drops on restart.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace kinecal::study {

/// Number of numeric result columns (errors, Table 1 std, counts, accuracy) in a row.
constexpr int kNumberColumns = 26;
/// Number of wall-time columns (the only columns that differ between identical studies).
constexpr int kWallColumns = 2;

/// One trial's outcome. Errors and std are NaN (empty in the CSV) when the trial failed before
/// producing them.
struct TrialRow {
  int point = 0;                        ///< sweep point index (grid order, last key fastest)
  int trial = 0;                        ///< trial index within the point
  std::vector<std::string> sweep;       ///< the point's value of every swept key, in axis order
  std::uint64_t seed = 0;               ///< TrialSeed(scenario seed, point, trial)
  std::string status;                   ///< ok, diverged, degenerate, not_converged, bad_scenario, error
  /// The reason when status != ok (newlines become spaces), then the pipeline's dropped-data
  /// warnings, each as " | warning: ..." (summary.h: TrialWarnings).
  std::string message;
  /// err_M_mm, err_M_deg: T_M1_M2 vs truth; err_E_mm, err_E_deg: coupler T_E1_E2 vs truth;
  /// std_x_mm .. std_rz_deg: Table 1 std over the evaluation poses; calib_merged,
  /// calib_stationary, calib_dwells, calib_subsets, calib_used, eval_used: pipeline counts;
  /// consistency_mm .. aligned_deg: the model against the truth, rigid_*: the rigid answer's
  /// (kinecal/accuracy.h); pred_M_mm: the model's predicted std of T_M1_M2's translation.
  double numbers[kNumberColumns];
  double sim_wall_s = 0.0;              ///< wall time of the simulation
  double trial_wall_s = 0.0;            ///< wall time of the whole trial
  TrialRow();
  bool ok() const { return status == "ok"; }
};

/// Column names of numbers[], in order.
const std::vector<std::string>& NumberColumnNames();
/// Index of a number column by name (e.g. "err_M_mm"); -1 if unknown.
int NumberColumn(const std::string& name);

/// The CSV header for a study sweeping `sweep_keys`: point,trial,<keys>,seed,status,message,
/// <number columns>,sim_wall_s,trial_wall_s.
std::string CsvHeader(const std::vector<std::string>& sweep_keys);
/// One row as a CSV line ending in '\n'. Doubles print with 17 significant digits, so a row read
/// back is bit-identical; fields with ',' or '"' are quoted (RFC 4180).
std::string CsvLine(const TrialRow& row);
/// Parses a line written by CsvLine (no trailing newline needed). Returns false if the line is
/// malformed or has the wrong number of fields for `n_sweep` swept keys.
bool ParseCsvLine(const std::string& line, std::size_t n_sweep, TrialRow* row);
/// CsvLine without the wall-time columns, for comparing studies run with different --jobs.
std::string CsvLineWithoutWallTime(const TrialRow& row);

/// trials.csv of a study directory, opened for appending. On open an existing file is checked:
/// its header must equal `header` (else InputError: the directory holds another study), a torn
/// last line (no '\n') is cut off, and the (point, trial) keys of its complete rows are loaded
/// (InputError for a malformed complete row, naming file and line).
class TrialLog {
 public:
  TrialLog(const std::string& path, const std::string& header, std::size_t n_sweep);
  ~TrialLog();
  TrialLog(const TrialLog&) = delete;
  TrialLog& operator=(const TrialLog&) = delete;

  /// Rows already in the file when it was opened, in file order.
  const std::vector<TrialRow>& existing() const { return existing_; }
  bool Has(int point, int trial) const { return done_.count({point, trial}) > 0; }
  /// Bytes cut off a torn last line on open (0 if the file ended cleanly).
  std::size_t torn_bytes() const { return torn_bytes_; }

  /// Appends one row with a single write(2) of the whole line (the kernel has it once this
  /// returns; a kill loses nothing written). Not thread-safe: callers serialise. Throws
  /// std::runtime_error on an I/O error; a row already present is not written again.
  void Append(const TrialRow& row);

 private:
  std::string path_;
  int fd_ = -1;
  std::vector<TrialRow> existing_;
  std::set<std::pair<int, int>> done_;
  std::size_t torn_bytes_ = 0;
};

/// Reads every complete row of a trials.csv (InputError for a missing file, a header other than
/// `header`, or a malformed complete row). A torn last line is ignored.
std::vector<TrialRow> ReadTrialsCsv(const std::string& path, const std::string& header,
                                    std::size_t n_sweep);
/// The same for the text of a trials.csv held in memory; `source_name` names it in errors.
std::vector<TrialRow> ParseTrialsCsv(const std::string& text, const std::string& source_name,
                                     const std::string& header, std::size_t n_sweep);

}  // namespace kinecal::study
