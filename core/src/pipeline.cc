#include "kinecal/pipeline.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "kinecal/input_error.h"
#include "kinecal/live_pipeline.h"
#include "kinecal/log_merge.h"
#include "kinecal/result_json.h"

namespace kinecal {
namespace {

// What to do when too few poses remain, from where the data were lost.
std::string TooFewPosesMessage(const StageCounts& n, const PipelineConfig& config) {
  std::ostringstream m;
  m << "found " << n.used << " stationary poses, need at least " << config.solve.min_samples
    << " (solve.min_poses): ";
  if (n.merged == 0) {
    m << "the two logs share no time range; record both robots at the same time";
  } else if (n.stationary == 0) {
    m << "the robots never stood still (no sample below stationary.max_speed_rad_s = "
      << config.stationary.max_speed_rad_s << " rad/s); hold each pose still";
  } else if (n.dwells < config.solve.min_samples) {
    m << n.dwells << " stationary runs were long enough and " << n.short_dwells
      << " too short; hold each pose still for at least " << config.stationary.min_dwell_s
      << " s (stationary.min_dwell_s)";
  } else {
    m << n.dwells << " dwells formed " << n.subsets << " distinct poses (" << n.small_subsets
      << " dropped with fewer than " << config.clustering.min_samples
      << " samples); move to more distinct poses, further apart than clustering.radius_rad = "
      << config.clustering.radius_rad << " rad";
  }
  m << ", then rotate the coupled flanges about more than one axis between poses";
  return m.str();
}

std::string Number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

// How many of `dropped` (of `total` items) must be kept for at most kDroppedWarningFraction to
// stay dropped.
std::size_t NeededBack(std::size_t dropped, std::size_t total) {
  const auto allowed = static_cast<std::size_t>(std::floor(kDroppedWarningFraction * total));
  return dropped > allowed ? dropped - allowed : 0;
}

bool TooMany(std::size_t dropped, std::size_t total) {
  return total > 0 && dropped > kDroppedWarningFraction * static_cast<double>(total);
}

std::string Percent(std::size_t dropped, std::size_t total) {
  return std::to_string(static_cast<int>(std::lround(100.0 * dropped / total))) + " %";
}

constexpr const char* kDegenerateAdvice =
    "; rotate the coupled flanges about more than one axis, by tens of degrees, between poses";

}  // namespace

std::vector<std::string> DroppedDataWarnings(const StageCounts& n, const PipelineConfig& config) {
  std::vector<std::string> out;
  // Runs shorter than the velocity window are a motion turning about, not a rest someone held.
  std::vector<double> length;
  for (const double l : n.short_dwell_s) {
    if (l >= config.stationary.velocity_window_s) length.push_back(l);
  }
  const std::size_t short_runs = length.size();
  const std::size_t runs = static_cast<std::size_t>(n.dwells) + short_runs;
  if (config.stationary.enabled && short_runs > 0 && TooMany(short_runs, runs)) {
    std::sort(length.begin(), length.end(), std::greater<double>());
    // The value that keeps the longest dropped runs, enough of them to leave at most the
    // allowed fraction dropped; rounded down to 10 ms so the run that sets it is kept.
    const double keep_s = std::floor(length[NeededBack(short_runs, runs) - 1] * 100.0) / 100.0;
    const auto kept = std::count_if(length.begin(), length.end(),
                                    [&](double l) { return l >= keep_s; });
    out.push_back(std::to_string(short_runs) + " of " + std::to_string(runs) +
                  " stationary runs (" + Percent(short_runs, runs) +
                  ") were shorter than stationary.min_dwell_s = " +
                  Number(config.stationary.min_dwell_s) + " s and dropped (the longest lasted " +
                  Number(std::floor(length.front() * 1000.0) / 1000.0) +
                  " s); stationary.min_dwell_s: " + Number(keep_s) + " would keep " +
                  std::to_string(kept) + " of them, or hold each pose still longer");
  }
  const std::size_t subsets = static_cast<std::size_t>(n.subsets);
  const std::size_t small = n.small_subset_samples.size();
  if (small > 0 && TooMany(small, subsets)) {
    std::vector<int> samples = n.small_subset_samples;
    std::sort(samples.begin(), samples.end(), std::greater<int>());
    const int keep = samples[NeededBack(small, subsets) - 1];
    const auto kept = std::count_if(samples.begin(), samples.end(), [&](int k) { return k >= keep; });
    out.push_back(std::to_string(small) + " of " + std::to_string(subsets) + " subsets (" +
                  Percent(small, subsets) + ") had fewer than clustering.min_samples = " +
                  std::to_string(config.clustering.min_samples) +
                  " samples and were dropped (the largest had " + std::to_string(samples.front()) +
                  "); clustering.min_samples: " + std::to_string(keep) + " would keep " +
                  std::to_string(kept) + " of them");
  }
  return out;
}

void CheckPipelineJoints(const RobotModel& robot) {
  if (robot.dof() != kLogJoints) {
    throw InputError(robot.source(), 0, "joint",
                     "robot '" + robot.name() + "' has " + std::to_string(robot.dof()) +
                         " moving joints between '" + robot.root_link() + "' and '" +
                         robot.tip_link() + "'; joint logs have " + std::to_string(kLogJoints));
  }
}

CalibrationReport CalibrateFromPoses(SessionPoses poses, const RobotModel& r1,
                                     const RobotModel& r2, const PipelineConfig& config,
                                     Method method) {
  CalibrationReport report;
  report.model = config.model;
  report.robot1 = r1;
  report.robot2 = r2;
  report.counts = poses.counts;
  report.warnings = DroppedDataWarnings(report.counts, config);
  report.subsets = std::move(poses.subsets);
  report.pairs = std::move(poses.pairs);
  if (static_cast<int>(report.pairs.size()) < config.solve.min_samples) {
    report.solve.method = method;
    report.solve.status = SolveStatus::kDegenerate;
    report.solve.message = TooFewPosesMessage(report.counts, config);
    report.solve.summary.method = method;
    report.solve.summary.termination_message = "not run: the pipeline found too few poses";
    return report;
  }
  report.solve = Solve(report.pairs, method, config.solve);
  if (report.solve.status == SolveStatus::kDegenerate) report.solve.message += kDegenerateAdvice;
  if (!report.solve.ok()) return report;
  report.estimate = CalibrateKinematics(report.subsets, r1, r2, report.solve, config.model,
                                        config.kinematic);
  if (config.model == CalibrationModel::kKinematic && report.estimate->ok()) {
    report.robot1 = report.estimate->robot1;
    report.robot2 = report.estimate->robot2;
  }
  return report;
}

SessionPoses ExtractPoses(const JointLog& log1, const JointLog& log2, const RobotModel& r1,
                          const RobotModel& r2, const PipelineConfig& config) {
  PoseExtractor extractor(r1, r2, config);
  extractor.Advance(log1, log2, true);
  const JointLog& timeline = config.merge.timeline == MergeTimeline::kRobot1 ? log1 : log2;
  return extractor.PosesWithLabels(extractor.merged(), &timeline);
}

SessionPoses ExtractPoses(const MergedLog& merged, const RobotModel& r1, const RobotModel& r2,
                          const PipelineConfig& config) {
  PoseExtractor extractor(r1, r2, config);
  extractor.Advance(merged, true);
  return extractor.PosesWithLabels(merged, nullptr);
}

CalibrationReport RunCalibration(const JointLog& calib1, const JointLog& calib2,
                                 const RobotModel& r1, const RobotModel& r2,
                                 const PipelineConfig& config, Method method) {
  return CalibrateFromPoses(ExtractPoses(calib1, calib2, r1, r2, config), r1, r2, config, method);
}

CalibrationReport RunCalibration(const MergedLog& calib, const RobotModel& r1,
                                 const RobotModel& r2, const PipelineConfig& config,
                                 Method method) {
  return CalibrateFromPoses(ExtractPoses(calib, r1, r2, config), r1, r2, config, method);
}

Evaluation Evaluate(const JointLog& eval1, const JointLog& eval2, const RobotModel& r1,
                    const RobotModel& r2, const PipelineConfig& config, const Pose& T_M1_M2) {
  SessionPoses poses = ExtractPoses(eval1, eval2, r1, r2, config);
  std::vector<std::string> warnings = DroppedDataWarnings(poses.counts, config);
  return {poses.counts, EvaluateCoupler(poses.pairs, T_M1_M2), std::move(poses.subsets),
          std::move(warnings)};
}

Evaluation Evaluate(const MergedLog& eval, const RobotModel& r1, const RobotModel& r2,
                    const PipelineConfig& config, const Pose& T_M1_M2) {
  SessionPoses poses = ExtractPoses(eval, r1, r2, config);
  std::vector<std::string> warnings = DroppedDataWarnings(poses.counts, config);
  return {poses.counts, EvaluateCoupler(poses.pairs, T_M1_M2), std::move(poses.subsets),
          std::move(warnings)};
}

nlohmann::json ToJson(const StageCounts& n) {
  return {{"raw_robot1", n.raw_robot1},       {"raw_robot2", n.raw_robot2},
          {"merged", n.merged},               {"dropped_gap", n.dropped_gap},
          {"dropped_outside", n.dropped_outside}, {"stationary", n.stationary},
          {"dwells", n.dwells},               {"short_dwells", n.short_dwells},
          {"dwell_samples", n.dwell_samples}, {"subsets", n.subsets},
          {"small_subsets", n.small_subsets}, {"used", n.used}};
}

nlohmann::json ToJson(const CouplerComponents& c) {
  return {{"x_mm", c.x_mm},     {"y_mm", c.y_mm},     {"z_mm", c.z_mm},
          {"rx_deg", c.rx_deg}, {"ry_deg", c.ry_deg}, {"rz_deg", c.rz_deg}};
}

SolveStatus CalibrationReport::status() const {
  if (model == CalibrationModel::kKinematic && solve.ok() && estimate) return estimate->status;
  return solve.status;
}

std::string CalibrationReport::message() const {
  if (model == CalibrationModel::kKinematic && solve.ok() && estimate) return estimate->message;
  return solve.message;
}

const Pose& CalibrationReport::T_M1_M2() const {
  return model == CalibrationModel::kKinematic && estimate ? estimate->T_M1_M2 : solve.T_M1_M2;
}

const Pose& CalibrationReport::T_E1_E2() const {
  return model == CalibrationModel::kKinematic && estimate ? estimate->T_E1_E2 : solve.T_E1_E2;
}

nlohmann::json ToJson(const CalibrationReport& report) {
  nlohmann::json j = SolveResultToJson(report.solve);
  j["pipeline"] = ToJson(report.counts);
  j["model"] = CalibrationModelName(report.model);
  if (report.estimate) {
    nlohmann::json e = ToJson(*report.estimate);
    if (report.model == CalibrationModel::kKinematic) {
      j["rigid_start"] = {{"method", MethodName(report.solve.method)},
                          {"T_M1_M2", j["T_M1_M2"]},
                          {"T_E1_E2", j["T_E1_E2"]},
                          {"residuals", j["residuals"]}};
      for (const char* key : {"status", "message", "T_M1_M2", "T_E1_E2", "kinematics",
                              "unobservable", "correlations", "warnings", "downweighted_poses"}) {
        j[key] = e[key];
      }
      j["residuals"] = e["residuals"];
      j["kinematic_summary"] = e["summary"];
    }
    // The rigid model's covariance is that of its weighted least-squares refit.
    j["covariance"] = e["covariance"];
  }
  // The session's dropped-data warnings first, then the kinematic model's own.
  nlohmann::json warnings = report.warnings;
  if (j.contains("warnings")) {
    for (const auto& w : j["warnings"]) warnings.push_back(w);
  }
  j["warnings"] = warnings;
  return j;
}

nlohmann::json ToJson(const Evaluation& evaluation) {
  nlohmann::json j = {{"samples", evaluation.stats.samples},
                      {"mean", ToJson(evaluation.stats.mean)},
                      {"std", ToJson(evaluation.stats.std)},
                      {"pipeline", ToJson(evaluation.counts)}};
  if (!evaluation.stats.ok()) j["message"] = evaluation.stats.message;
  j["warnings"] = evaluation.warnings;
  return j;
}

std::string DescribeCounts(const StageCounts& n) {
  std::ostringstream out;
  out << "  raw samples      robot 1: " << n.raw_robot1 << ", robot 2: " << n.raw_robot2 << "\n"
      << "  merged           " << n.merged << " (" << n.dropped_gap << " dropped at gaps, "
      << n.dropped_outside << " outside the other log)\n"
      << "  stationary       " << n.stationary << "\n"
      << "  dwells           " << n.dwells << " with " << n.dwell_samples << " samples ("
      << n.short_dwells << " too short)\n"
      << "  subsets          " << n.subsets << " (" << n.small_subsets << " with too few samples)\n"
      << "  used             " << n.used << "\n";
  return out.str();
}

std::string DescribeTable1(const CouplerStats& s) {
  char buf[512];
  const CouplerComponents& m = s.mean;
  const CouplerComponents& d = s.std;
  std::snprintf(buf, sizeof buf,
                "T_E1_E2 over M = %d evaluation poses (this cell's Table 1):\n"
                "%-10s%30s%30s\n%-10s%10s%10s%10s%10s%10s%10s\n"
                "%-10s%10.3f%10.3f%10.3f%10.3f%10.3f%10.3f\n"
                "%-10s%10.4f%10.4f%10.4f%10.4f%10.4f%10.4f\n",
                s.samples, "", "Translation [mm]", "Rotation [deg]", "", "x", "y", "z", "x", "y",
                "z", "  Mean", m.x_mm, m.y_mm, m.z_mm, m.rx_deg, m.ry_deg, m.rz_deg, "  Std dev",
                d.x_mm, d.y_mm, d.z_mm, d.rx_deg, d.ry_deg, d.rz_deg);
  return buf;
}

RobotModel LoadRobot(const std::string& urdf_path, const std::string& ur_calibration,
                     const std::string& root_link) {
  RobotModel model = RobotModel::FromUrdfFile(urdf_path, root_link);
  if (ur_calibration.empty()) return model;
  const DhDeltas deltas = ReadUrCalibration(ur_calibration);
  try {
    return model.WithDhDeltas(deltas);
  } catch (const std::invalid_argument& e) {
    throw InputError(ur_calibration, 0, "", std::string(e.what()) + " (URDF " + urdf_path + ")");
  }
}

}  // namespace kinecal
