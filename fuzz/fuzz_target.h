// What every kinecal fuzz target checks. A parser given any bytes either returns or throws
// kinecal::InputError whose message names a file and says what is wrong (README: bad input exits
// with 2 and `file:line: field` on stderr). Everything else is a bug libFuzzer reports: a crash,
// a sanitizer report, a leak, a hang, or any other exception (which escapes and aborts).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "kinecal/input_error.h"
#include "kinecal/text.h"

namespace kinecal::fuzz {

/// The input as text.
inline std::string Text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Aborts (a finding) unless the rejection, as the CLI prints it (what() up to its first NUL),
/// starts with the file's name and ends with a non-empty message.
inline void CheckRejection(const InputError& e) {
  const std::string what = e.what();
  const std::string message = Printable(e.message());
  const bool ends_with_message =
      what.size() >= message.size() &&
      what.compare(what.size() - message.size(), message.size(), message) == 0;
  if (e.file().empty() || what.rfind(e.file(), 0) != 0 || TrimBlanks(e.message()).empty() ||
      !ends_with_message) {
    std::fprintf(stderr, "kinecal fuzz: rejection without a file or a message: '%s'\n",
                 Printable(what).c_str());
    std::abort();
  }
}

/// Runs parse(); a thrown InputError is a normal outcome (checked by CheckRejection).
template <typename Parse>
int Run(Parse&& parse) {
  try {
    parse();
  } catch (const InputError& e) {
    CheckRejection(e);
  }
  return 0;
}

}  // namespace kinecal::fuzz
