// Loading a scenario for any subcommand: the whole file is checked whatever the command uses, so
// that what `run` refuses (an unknown method:, a bad pipeline: key) is refused by `simulate`,
// `render`, `dataset` and `montecarlo` too, as are bad cameras: and dataset: sections.
#pragma once

#include <string>

#include "kinecal/sim/scenario.h"

namespace kinecal::cli {

/// sim::LoadScenario, then every section the libraries read themselves: pipeline:, method:,
/// cameras: (with rendering built in), dataset: (its ranges and images.cameras). Throws
/// InputError (file:line: field) for the first problem.
sim::Scenario LoadWholeScenario(const std::string& path);

}  // namespace kinecal::cli
