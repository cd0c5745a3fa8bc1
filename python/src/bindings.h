// The parts of the kinecal Python module (module.cc puts them together).
#pragma once

#include <pybind11/pybind11.h>

#include <optional>

#include <nlohmann/json.hpp>

#include "kinecal/pipeline.h"

namespace kinecal::python {

/// kinecal.calibrate's result (and the calibration part of kinecal.run's): the pipeline's report,
/// and the evaluation on a held-out session.
struct Calibration {
  CalibrationReport report;
  std::optional<Evaluation> evaluation;
  /// The JSON of `kinecal calibrate --out`.
  nlohmann::json Json() const {
    nlohmann::json j = ToJson(report);
    if (evaluation) j["evaluation"] = ToJson(*evaluation);
    return j;
  }
};

/// kinecal.solve, pose pairs, RobotModel, joint logs and kinecal.calibrate (core_bindings.cc).
void BindCore(pybind11::module_& m);
/// kinecal.Scenario, load_scenario, simulate and run (sim_bindings.cc; built with the simulator).
void BindSim(pybind11::module_& m);

}  // namespace kinecal::python
