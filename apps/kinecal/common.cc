// Options shared by several subcommands.
#include "commands.h"

#include <algorithm>
#include <thread>

#include "kinecal/input_error.h"

namespace kinecal::cli {

void AddMethodOption(CLI::App* sub, std::string* method) {
  *method = MethodName(DefaultMethod());
  std::string names;
  for (Method m : AllMethods()) names += (names.empty() ? "" : ", ") + MethodName(m);
  sub->add_option("--method", *method, "one of: " + names)->capture_default_str();
}

int JobsFromArg(int jobs) {
  if (jobs < 0) {
    throw InputError("--jobs", 0, "",
                     "expected a number of threads >= 1 (0: the number of cores), got " +
                         std::to_string(jobs));
  }
  if (jobs > 0) return jobs;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

Method MethodFromArg(const std::string& name) {
  Method method;
  if (!ParseMethod(name, &method)) throw InputError("--method", 0, "", "unknown method '" + name + "'");
  return method;
}

}  // namespace kinecal::cli
