// `kinecal calibrate --follow`: the calibration pipeline on two RTDE logs while the recorder
// appends to them, with the predicted uncertainty after every new pose (docs/pipeline.md,
// "Following a live recording").
#pragma once

#include <string>

#include "kinecal/pipeline.h"
#include "kinecal/pipeline_config.h"
#include "kinecal/robot_model.h"
#include "kinecal/solver.h"

namespace kinecal::cli {

struct FollowOptions {
  std::string log1, log2;  ///< the two RTDE logs being recorded
  std::string out;         ///< result.json (empty: none)
  double target_mm = 0, target_deg = 0;
  double poll_s = 0.2;  ///< time between two reads of the logs [s]
  double idle_s = 0;    ///< neither log grew for this long: the end of input [s]; 0: never
  bool advise = false;  ///< after each new pose short of the target: the next pose's advice
};

/// Throws InputError for a poll time, idle time or target that is not a positive number (idle
/// time: not negative).
void CheckFollowOptions(const FollowOptions& options);

/// Follows the logs until the target is met (exit 0), the input ends (--idle-s: exit 0 if the
/// target is met, kExitDegenerate if not) or SIGINT (exit 130); each writes the result then.
int RunCalibrateFollow(const FollowOptions& options, const RobotModel& r1, const RobotModel& r2,
                       const PipelineConfig& config, Method method);

}  // namespace kinecal::cli
