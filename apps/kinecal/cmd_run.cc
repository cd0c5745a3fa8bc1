// kinecal run SCENARIO.yaml --out DIR [--seed N]: simulate, calibrate, compare with the truth.
// Not implemented yet: it needs the calibration pipeline (issue 3) on main.
#include <iostream>

#include "commands.h"

namespace kinecal::cli {

RunFn AddRunCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("run", "Simulate, calibrate and compare with the truth (needs the pipeline; not yet available)");
  sub->allow_extras();
  return []() {
    std::cerr << "kinecal run: not available yet (needs the calibration pipeline, issue 3)\n";
    return int{kExitFailure};
  };
}

}  // namespace kinecal::cli
