// Options shared by several subcommands.
#include "commands.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <sstream>
#include <thread>

#include "kinecal/input_error.h"
#include "kinecal/text.h"

namespace kinecal::cli {

void AddMethodOption(CLI::App* sub, std::string* method, const std::string& default_is) {
  const std::string names = MethodNames();
  if (default_is.empty()) {
    *method = MethodName(DefaultMethod());
    sub->add_option("--method", *method, "one of: " + names)->capture_default_str();
  } else {
    method->clear();
    sub->add_option("--method", *method, "one of: " + names + " (default: " + default_is + ")");
  }
}

int RunMappingErrors(const RunFn& run, std::string* error) {
  int code = kExitOk;
  std::string message;
  try {
    return run();
  } catch (const InputError& e) {
    code = kExitBadInput;
    message = e.what();
  } catch (const std::exception& e) {
    code = kExitFailure;
    message = std::string("kinecal: error: ") + e.what();
  }
  if (error != nullptr) {
    *error = message;
  } else {
    std::cerr << message << "\n";
  }
  return code;
}

CLI::Validator FiniteRange(double lo, double hi) {
  std::ostringstream description;
  description << "a finite number in [" << lo << ", " << hi << "]";
  return CLI::Validator(
      [lo, hi, what = description.str()](std::string& input) -> std::string {
        double value = 0.0;
        if (!ParseFiniteDouble(input, &value) || value < lo || value > hi) {
          return "expected " + what + ", got '" + input + "'";
        }
        return {};
      },
      description.str());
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

void AddSeedOption(CLI::App* sub, std::optional<std::uint64_t>* seed, const std::string& help) {
  sub->add_option_function<std::string>(
         "--seed",
         [seed](const std::string& text) {
           const bool digits = !text.empty() && text.size() <= 20 &&
                               std::all_of(text.begin(), text.end(),
                                           [](char c) { return c >= '0' && c <= '9'; });
           errno = 0;
           const unsigned long long value = digits ? std::strtoull(text.c_str(), nullptr, 10) : 0;
           if (!digits || errno == ERANGE) {
             throw CLI::ValidationError("--seed", "expected an integer 0 .. 18446744073709551615, "
                                                  "got '" + text + "'");
           }
           *seed = static_cast<std::uint64_t>(value);
         },
         help)
      ->type_name("N");
}


}  // namespace kinecal::cli
