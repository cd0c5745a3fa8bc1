// Following an RTDE recorder log while the recorder appends to it (`kinecal calibrate --follow`):
// each Poll reads only the bytes appended since the previous one and returns the complete rows
// among them, parsed as ParseRtdeLog parses a whole file (the same header and column rules, the
// same errors with file:line). A last line without its newline yet waits for the next poll.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "kinecal/joint_log.h"

namespace kinecal {

class RtdeLogTail {
 public:
  /// Opens the log (InputError naming it if it cannot be opened or is a directory). Nothing is
  /// read yet; the file may still be empty.
  explicit RtdeLogTail(const std::string& path);
  ~RtdeLogTail();
  RtdeLogTail(const RtdeLogTail&) = delete;
  RtdeLogTail& operator=(const RtdeLogTail&) = delete;

  /// The data rows completed since the previous poll (possibly none). Throws InputError as
  /// ParseRtdeLog (a bad header, field or row, a timestamp not after the previous row's; at the
  /// line of the whole file), and "truncated or rotated: follow needs an append-only log" when
  /// the file became shorter than what was read or the path now names another file.
  JointLog Poll();
  /// What Finish does with a last line that has no newline.
  enum class UnterminatedLine {
    kParse,     // a finished file: parsed as ParseRtdeLog parses it
    kLeaveOut,  // the writer may be mid-line (the end was decided by a timeout): not parsed
  };
  /// The end of the log: polls, then treats a last line that has no newline as `last_line`
  /// says, and throws ParseRtdeLog's errors for a log without a header or data rows.
  JointLog Finish(UnterminatedLine last_line = UnterminatedLine::kParse);
  /// After Finish(kLeaveOut): the bytes of the line left out (0 if the log ended with a
  /// newline) and its line number in the file.
  std::size_t left_out_bytes() const { return left_out_bytes_; }
  std::uint64_t left_out_line() const { return lines_ + 1; }

  const std::string& path() const { return path_; }
  /// Bytes read so far.
  std::uint64_t bytes() const { return offset_; }
  /// Data rows returned so far.
  std::size_t rows() const { return rows_; }

 private:
  // Reads what was appended and parses its complete lines into *rows.
  void ReadNew(JointLog* rows);

  std::string path_;
  int fd_ = -1;
  std::uint64_t offset_ = 0;
  std::string partial_;  // the bytes after the last newline read
  std::vector<char> buffer_;
  RtdeLineParser parser_;
  std::size_t rows_ = 0;
  std::uint64_t lines_ = 0;  // newlines read
  std::size_t left_out_bytes_ = 0;
};

}  // namespace kinecal
