#include "kinecal/input_error.h"

#include "kinecal/text.h"

namespace kinecal {
namespace {
std::string Format(const std::string& file, int line, const std::string& field,
                   const std::string& what) {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": ";
  if (!field.empty()) s += "field '" + field + "': ";
  return Printable(s + what);
}
}  // namespace

InputError::InputError(const std::string& file, int line, const std::string& field,
                       const std::string& what)
    : std::runtime_error(Format(file, line, field, what)),
      file_(file),
      line_(line),
      field_(field),
      message_(what) {}

}  // namespace kinecal
