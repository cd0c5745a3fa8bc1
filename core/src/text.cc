#include "kinecal/text.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace kinecal {
std::string_view TrimBlanks(std::string_view s) {
  while (!s.empty() && IsBlank(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsBlank(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string> SplitCsvLine(std::string_view line) {
  std::vector<std::string> out;
  ForEachField(line, line.find(',') != std::string_view::npos,
               [&out](int, std::string_view field) { out.emplace_back(field); });
  return out;
}

std::string Printable(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", u);
      out += hex;
    } else {
      out += c;
    }
  }
  return out;
}

bool ParseFiniteDouble(std::string_view field, double* value) {
  if (field.empty()) return false;
  const char* begin = field.data();
  const char* end = begin + field.size();
  if (*begin == '+') ++begin;
  const auto res = std::from_chars(begin, end, *value);
  return res.ec == std::errc() && res.ptr == end && std::isfinite(*value);
}

bool IsPlainName(std::string_view name) {
  if (name.empty() || name.size() > kMaxNameLength || name.front() == '.') return false;
  for (const char c : name) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       c == '_' || c == '-' || c == '.';
    if (!plain) return false;
  }
  return true;
}

const char* PlainNameRule() {
  return "a name becomes a file name: 1 to 64 of the letters A-Z a-z, digits, '_', '-' and '.', "
         "not starting with '.'";
}

}  // namespace kinecal
