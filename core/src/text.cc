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

std::string CsvQuote(std::string_view field) {
  std::string clean(field);
  for (char& c : clean) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  if (clean.find_first_of(",\"") == std::string::npos) return clean;
  std::string out = "\"";
  for (const char c : clean) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::vector<std::string> SplitQuotedCsvLine(std::string_view line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\n' && c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

bool ParseInteger(std::string_view field, long long* value) {
  const char* end = field.data() + field.size();
  const auto res = std::from_chars(field.data(), end, *value);
  return !field.empty() && res.ec == std::errc() && res.ptr == end;
}

bool ParseUnsigned(std::string_view field, std::uint64_t* value) {
  const char* end = field.data() + field.size();
  const auto res = std::from_chars(field.data(), end, *value);
  return !field.empty() && res.ec == std::errc() && res.ptr == end;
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
