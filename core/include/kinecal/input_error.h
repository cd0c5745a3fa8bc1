// Errors in user input (files, arguments). The CLI maps them to exit code 2 and prints
// what() — which always starts with "file:line:" when a file and line are known, and is one line
// of visible text (control characters of an echoed input, a NUL above all, appear as \xNN).
#pragma once

#include <stdexcept>
#include <string>

namespace kinecal {

class InputError : public std::runtime_error {
 public:
  /// line <= 0 means "no line" (e.g. a missing file). field may be empty.
  InputError(const std::string& file, int line, const std::string& field,
             const std::string& what);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }
  /// What is wrong, as given (what() without the file, line and field).
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
  std::string message_;
};

}  // namespace kinecal
