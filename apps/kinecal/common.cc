// Options shared by several subcommands.
#include "commands.h"
#include "kinecal/input_error.h"

namespace kinecal::cli {

void AddMethodOption(CLI::App* sub, std::string* method) {
  *method = MethodName(DefaultMethod());
  std::string names;
  for (Method m : AllMethods()) names += (names.empty() ? "" : ", ") + MethodName(m);
  sub->add_option("--method", *method, "one of: " + names)->capture_default_str();
}

Method MethodFromArg(const std::string& name) {
  Method method;
  if (!ParseMethod(name, &method)) throw InputError("--method", 0, "", "unknown method '" + name + "'");
  return method;
}

}  // namespace kinecal::cli
