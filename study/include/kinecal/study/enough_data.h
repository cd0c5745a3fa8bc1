// "How many poses are enough?" (issue 16): over seeds, simulate a long calibration session with
// the random operator and with the advised one (operator.strategy: advised), run the pipeline,
// and after each pose (in visit order) ask the notifier of kinecal/uncertainty.h whether the
// target is met. Reports the poses needed, the session time, and the true error at that moment
// against the target (coverage), and the paper's fixed 37 poses for comparison.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "kinecal/sim/scenario.h"
#include "kinecal/uncertainty.h"

namespace kinecal::study {

struct EnoughDataOptions {
  int seeds = 20;
  int max_poses = 60;  ///< calibration poses simulated per run
  UncertaintyTarget target;
  /// Overrides the scenario's model (rigid / kinematic) when set.
  bool has_model = false;
  CalibrationModel model = CalibrationModel::kRigid;
  int advised_candidates = 100;
  int jobs = 1;
  int paper_poses = 37;  ///< the paper's session, reported beside
};

struct EnoughDataRun {
  std::string strategy;  ///< "random" or "advised"
  std::uint64_t seed = 0;
  std::string status = "ok";  ///< "ok", or what failed (simulation, pipeline)
  int poses = 0;              ///< poses the pipeline found
  /// First pose count at which the target was met (MeetsTarget: the bound within the target
  /// and the model fitting its residuals; -1: not within the session).
  int poses_needed = -1;
  double session_s = 0;  ///< time from the session start to the end of that pose's dwell
  double bound_ratio = 0;  ///< TargetRatio when it was met
  /// The true error then: T_M1_M2 against the truth (rigid model), or the flange-aligned
  /// relative pose error p90 / median over uncoupled configurations (kinematic model).
  double true_mm = 0, true_deg = 0;
  bool covered = false;  ///< true error within the target (both)
  /// At the paper's pose count (when reached): TargetRatio and true error.
  double paper_ratio = 0, paper_true_mm = 0, paper_true_deg = 0;
  std::vector<double> ratio;  ///< TargetRatio after 1, 2, ... poses (inf until solvable)
  double variance_factor = 0;  ///< of the calibration from all poses (> kMaxVarianceFactor: misfit)
};

struct EnoughDataStrategySummary {
  std::string strategy;
  int runs = 0, stopped = 0;
  double median_poses = 0, p90_poses = 0;      ///< over the runs that stopped
  double median_session_s = 0;
  double coverage = 0;                         ///< fraction of stopped runs covered
  double paper_median_ratio = 0, paper_median_true_mm = 0;
};

struct EnoughDataReport {
  std::string scenario;
  CalibrationModel model = CalibrationModel::kRigid;
  EnoughDataOptions options;
  std::vector<EnoughDataRun> runs;  ///< seed-major, random then advised
  std::vector<EnoughDataStrategySummary> summary;
  double advised_over_random = 0;  ///< median poses needed, advised / random
};

/// Runs the study (seeds from TrialSeed(scenario.seed, 0, k)); results do not depend on jobs.
/// Throws InputError for a bad scenario.
EnoughDataReport RunEnoughDataStudy(const sim::Scenario& scenario, const EnoughDataOptions& options);

nlohmann::json ToJson(const EnoughDataReport& report);
std::string DescribeEnoughData(const EnoughDataReport& report);

}  // namespace kinecal::study
