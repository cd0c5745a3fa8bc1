// Loading a scenario for any user of it (the CLI's subcommands, the Python module): the whole file
// is checked whatever the caller uses, so that what `run` refuses (an unknown method:, a bad
// pipeline: key) is refused by `simulate`, `render`, `dataset` and `montecarlo` too, as are bad
// cameras: and dataset: sections. It lives in kinecal::dataset because that library sits on every
// other one that reads a section of the file (sim, render, dataset itself).
#pragma once

#include <string>

#include "kinecal/sim/scenario.h"

namespace kinecal::dataset {

/// The sections the libraries read themselves: cameras: (with rendering built in), dataset: (its
/// ranges and images.cameras). Throws InputError (file:line: field) for the first problem.
void CheckWholeScenario(const sim::Scenario& scenario);

/// sim::LoadScenario (its pipeline: and method: included), then CheckWholeScenario.
sim::Scenario LoadWholeScenario(const std::string& path);

}  // namespace kinecal::dataset
