// Small text helpers shared by kinecal's readers (pose-pair CSV, joint logs, UR
// calibration.conf, the CLI): one definition of a blank, of a field and of a number.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace kinecal {

/// A blank: space, tab or carriage return.
inline bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

/// `s` without the UTF-8 byte order mark some editors put at the start of a file.
inline std::string_view WithoutUtf8Bom(std::string_view s) {
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  return s.substr(0, kBom.size()) == kBom ? s.substr(kBom.size()) : s;
}

/// `s` without leading and trailing blanks.
std::string_view TrimBlanks(std::string_view s);

/// Calls visit(index, field) for each field of `line` and returns the number of fields:
/// split at commas, each field trimmed (a trailing comma gives an empty last field), when
/// `comma_separated`, else at runs of blanks. The fields are views into `line`.
template <typename Visit>
int ForEachField(std::string_view line, bool comma_separated, Visit&& visit) {
  int index = 0;
  if (comma_separated) {
    while (true) {
      const std::size_t comma = line.find(',');
      visit(index++, TrimBlanks(line.substr(0, comma)));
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

/// The fields of a line as ForEachField finds them, comma-separated when the line has a comma.
std::vector<std::string> SplitCsvLine(std::string_view line);

/// A CSV field as RFC 4180 writes it: as is, or in double quotes (quotes doubled) when it holds
/// a comma or a quote; newlines become spaces, so that a record stays one line.
std::string CsvQuote(std::string_view field);

/// The fields of one record written with CsvQuote (quoted fields unquoted, "" as "; a trailing
/// newline ignored). The inverse of joining CsvQuote'd fields with commas.
std::vector<std::string> SplitQuotedCsvLine(std::string_view line);

/// Parses the whole of `field` as a decimal integer (an optional leading '-' for the signed one),
/// locale-independent; false for an empty field, blanks, signs where not allowed, trailing
/// characters or a value out of range.
bool ParseInteger(std::string_view field, long long* value);
bool ParseUnsigned(std::string_view field, std::uint64_t* value);

/// `s` with every control character (bytes 0x00-0x1f and 0x7f: NUL, newlines, escapes) written
/// as \xNN, so that text echoed from an input prints as one visible line.
std::string Printable(std::string_view s);

/// Parses the whole of `field` as a finite double (an optional leading '+' is accepted). Returns
/// false for an empty field, non-numbers, blanks or trailing characters, NaN and inf; `*value` is
/// unspecified then.
bool ParseFiniteDouble(std::string_view field, double* value);

/// The longest name that may become part of a file name (a camera's, a session's).
constexpr std::size_t kMaxNameLength = 64;

/// Whether `name` may become a file name or part of one inside an output folder: 1 to
/// kMaxNameLength characters of [A-Za-z0-9_-] and dots, not starting with a dot (so never "..",
/// a hidden file, a path separator, a space, a '%' pattern or a control character).
bool IsPlainName(std::string_view name);

/// What IsPlainName accepts, in words, for error messages.
const char* PlainNameRule();

}  // namespace kinecal
