// kinecal advise --robot1 URDF --robot2 URDF (--log1 F --log2 F | --log MERGED) [--config FILE]
//   [--method NAME] [--model rigid|kinematic] [--calibration1 F] [--calibration2 F]
//   [--candidates N] [--seed N] [--target-mm X] [--target-deg Y] [--out advice.json]
// Calibrates from the poses so far and says which pose to visit next (kinecal/next_pose.h).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.h"
#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"
#include "kinecal/next_pose.h"
#include "kinecal/pipeline.h"
#include "session_args.h"

namespace kinecal::cli {
namespace {

std::string Degrees(const Eigen::VectorXd& q) {
  std::string out;
  char buf[32];
  for (int i = 0; i < q.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%.2f", i ? " " : "", q[i] * 180.0 / 3.14159265358979323846);
    out += buf;
  }
  return out;
}

}  // namespace

RunFn AddAdviseCommand(CLI::App& app) {
  struct Args {
    std::string robot1, robot2, log1, log2, log, config, method, model, calibration1, calibration2;
    std::string out;
    int candidates = 300;
    std::uint64_t seed = 1;
    double target_mm = UncertaintyTarget{}.mm, target_deg = UncertaintyTarget{}.deg;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "advise",
      "Which pose to visit next: calibrate from the poses recorded so far and advise the "
      "reachable pose that most reduces the predicted uncertainty (docs/enough-data.md)");
  sub->add_option("--robot1", args->robot1, "URDF of robot 1 (chain base -> tool0)")->required();
  sub->add_option("--robot2", args->robot2, "URDF of robot 2 (chain base -> tool0)")->required();
  AddSessionOptions(sub, "", "", &args->log1, &args->log2, &args->log);
  sub->add_option("--config", args->config, "pipeline parameters (YAML; see docs/pipeline.md)");
  AddMethodOption(sub, &args->method);
  AddModelOptions(sub, &args->model, &args->calibration1, &args->calibration2);
  sub->add_option("--candidates", args->candidates, "candidate poses drawn and scored")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  sub->add_option("--seed", args->seed, "seed of the candidates' draws")->capture_default_str();
  sub->add_option("--target-mm", args->target_mm,
                  "target std [mm]: of T_M1_M2 (rigid model) or of the observable relative flange "
                  "pose (kinematic model)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--target-deg", args->target_deg, "target std [deg], the same quantities")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--out", args->out, "write the advice as JSON to this file");

  return [args]() {
    const Method method = MethodFromName(args->method, "--method");
    const PipelineConfig config =
        ConfigFromArgs(args->config, args->model, args->calibration1, args->calibration2);
    const RobotModel r1 = LoadRobot(args->robot1, config.robot1_calibration);
    const RobotModel r2 = LoadRobot(args->robot2, config.robot2_calibration);
    const SessionLogs logs = ReadSession(args->log1, args->log2, args->log, "session");
    if (logs.empty()) {
      throw InputError("--log1", 0, "", "give the session so far: --log1 F --log2 F, or --log F");
    }
    const CalibrationReport report =
        logs.merged ? RunCalibration(*logs.merged, r1, r2, config, method)
                    : RunCalibration(*logs.log1, *logs.log2, r1, r2, config, method);
    std::cout << "session so far:\n" << DescribeCounts(report.counts);
    if (!report.ok() || !report.estimate || !report.estimate->ok()) {
      std::cerr << "kinecal advise: the poses so far do not give a calibration to advise from: "
                << report.message() << "\n";
      return static_cast<int>(kExitDegenerate);
    }
    NextPoseOptions options;
    options.candidates = args->candidates;
    options.seed = args->seed;
    options.target = {args->target_mm, args->target_deg};
    options.expected_samples = MedianSamples(report.subsets);
    const NextPoseAdvice advice =
        AdviseNextPose(*report.estimate, report.subsets, config.kinematic, options);
    nlohmann::json j = ToJson(advice);
    j["model"] = CalibrationModelName(report.model);
    j["poses"] = report.subsets.size();
    j["target"] = {{"mm", args->target_mm}, {"deg", args->target_deg}};
    // AdviseNextPose has summarised the poses so far when it advised.
    const PredictedUncertainty now =
        advice.ok ? advice.before
                  : SummarizeUncertainty(*report.estimate, report.subsets, config.kinematic);
    j["before"] = ToJson(now);
    const bool met = MeetsTarget(now, report.model, args->target_mm, args->target_deg);
    j["target_met"] = met;
    j["model_fits"] = now.model_fits();
    j["variance_factor"] = now.variance_factor;
    std::cout << report.subsets.size() << " poses (" << CalibrationModelName(report.model)
              << " model); predicted std: " << DescribeUncertainty(now) << "; target "
              << args->target_mm << " mm / " << args->target_deg << " deg: "
              << (met ? "met" : "not yet") << MisfitNote(now) << "\n";
    int code = kExitOk;
    if (!advice.ok) {
      std::cerr << "kinecal advise: " << advice.message << "\n";
      code = kExitDegenerate;
    } else {
      std::cout << "next pose (best of " << advice.candidates_feasible << " reachable of "
                << advice.candidates_drawn << " candidates): " << advice.instruction << "\n"
                << "  robot 1 joints [deg]: " << Degrees(advice.q1) << "\n"
                << "  robot 2 joints [deg]: " << Degrees(advice.q2) << "\n"
                << "  predicted std with it: " << DescribeUncertainty(advice.after) << "\n";
    }
    if (!args->out.empty()) WriteFileAtomic(args->out, j.dump(2) + "\n");
    return code;
  };
}

}  // namespace kinecal::cli
