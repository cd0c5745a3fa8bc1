// kinecal solve PAIRS.csv --method NAME [--out result.json] [--ros FILE] [--ros-link NAME]
//   [--ros-prefix1 P] [--ros-prefix2 P] [--ros-joint NAME] (ros_args.cc)
#include <iostream>
#include <memory>

#include "commands.h"
#include "ros_args.h"
#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"
#include "kinecal/pose_pairs_io.h"
#include "kinecal/result_json.h"

namespace kinecal::cli {

RunFn AddSolveCommand(CLI::App& app) {
  struct Args {
    std::string pairs, method, out;
    RosArgs ros;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "solve", "Solve T_M1_M2 and T_E1_E2 from pose pairs (T_M1_E1, T_M2_E2) in a CSV file");
  sub->add_option("pairs", args->pairs,
                  "CSV with columns x1,y1,z1,qx1,qy1,qz1,qw1 (T_M1_E1) and x2..qw2 (T_M2_E2), m")
      ->required();
  AddMethodOption(sub, &args->method);
  sub->add_option("--out", args->out, "write the result as JSON to this file");
  AddRosOptions(sub, &args->ros, /*with_urdf=*/false);
  return [args]() {
    const Method method = MethodFromName(args->method, "--method");
    const RosFrames ros = RosFramesWithoutUrdfs(args->ros);
    const std::vector<PosePair> pairs = ReadPosePairsCsv(args->pairs);
    const SolveResult result = Solve(pairs, method);
    std::cout << "read " << pairs.size() << " pose pairs from " << args->pairs << "\n"
              << DescribeSolveResult(result) << "solver: " << result.summary.BriefReport() << "\n";
    EmitRosOutput(args->ros, ros, result.T_M1_M2, result.ok(), "solve");
    if (!args->out.empty()) WriteFileAtomic(args->out, SolveResultToJson(result).dump(2) + "\n");
    if (result.status == SolveStatus::kDegenerate) {
      std::cerr << "kinecal solve: degenerate data: " << result.message << "\n";
      return static_cast<int>(kExitDegenerate);
    }
    if (result.status == SolveStatus::kNotConverged) {
      std::cerr << "kinecal solve: not-converged: " << result.message << "\n";
      return static_cast<int>(kExitDegenerate);
    }
    return static_cast<int>(kExitOk);
  };
}

}  // namespace kinecal::cli
