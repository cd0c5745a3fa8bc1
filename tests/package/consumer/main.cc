// kinecal_consumer SHARE_DIR: what a user of the installed kinecal does, checked. SHARE_DIR is
// where kinecal's scenarios/ and models/ are (<prefix>/share/kinecal, or the source tree).
// Loads the UR10 model, checks its forward kinematics, solves AX = YB on synthetic poses made
// with it and checks the recovered transforms; with kinecal::sim also loads a scenario. Exit 0
// when every check holds, 1 otherwise.
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "kinecal/robot_model.h"
#include "kinecal/se3.h"
#include "kinecal/solver.h"
#ifdef KINECAL_CONSUMER_SIM
#include "kinecal/sim/scenario.h"
#endif

namespace {

int failures = 0;

void Check(bool ok, const std::string& what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
  if (!ok) ++failures;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: kinecal_consumer SHARE_DIR\n");
    return 2;
  }
  const std::string share = argv[1];
  try {
    const kinecal::RobotModel ur10 =
        kinecal::RobotModel::FromUrdfFile(share + "/models/ur10/ur10.urdf");
    Check(ur10.dof() == 6, "ur10.urdf has 6 joints");

    // At q = 0 the UR10's flange is at (a2 + a3, -(d4 + d6), d1 - d5) in DH frame 0.
    const Eigen::Vector3d p0 = ur10.Fk(Eigen::VectorXd::Zero(6)).translation();
    Check((p0 - Eigen::Vector3d(-1.1843, -0.256141, 0.0116)).norm() < 1e-9,
          "FK at q = 0 is the UR10's zero pose");

    // Synthetic session: T_M1_E1 = FK(q), T_M2_E2 = X^-1 T_M1_E1 Y for a known X and Y.
    const kinecal::Pose X = kinecal::Pose::FromQuaternion(
        Eigen::Quaterniond(0.9, 0.1, -0.3, 0.2).normalized(), Eigen::Vector3d(1.6, 0.2, 0.05));
    const kinecal::Pose Y = kinecal::Pose::FromQuaternion(
        Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0), Eigen::Vector3d(0.0, 0.0, 0.08));
    std::vector<kinecal::PosePair> pairs;
    for (int n = 0; n < 12; ++n) {
      Eigen::VectorXd q(6);
      for (int i = 0; i < 6; ++i) q[i] = 0.9 * std::sin(1.7 * n + 0.6 * i + 0.3);
      const kinecal::Pose A = ur10.Fk(q);
      pairs.push_back({A, X.inverse() * A * Y});
    }
    const kinecal::SolveResult result = kinecal::Solve(pairs, kinecal::Method::kRefined);
    Check(result.ok(), "refined solve: " + result.summary.BriefReport());
    const kinecal::PoseError ex = kinecal::PoseDistance(result.T_M1_M2, X);
    const kinecal::PoseError ey = kinecal::PoseDistance(result.T_E1_E2, Y);
    std::printf("T_M1_M2 error %.3g m %.3g rad, T_E1_E2 error %.3g m %.3g rad\n",
                ex.translation_m, ex.rotation_rad, ey.translation_m, ey.rotation_rad);
    Check(ex.translation_m < 1e-9 && ex.rotation_rad < 1e-9, "T_M1_M2 recovered");
    Check(ey.translation_m < 1e-9 && ey.rotation_rad < 1e-9, "T_E1_E2 recovered");

    // Two samples are too few: the solver says so instead of answering.
    const std::vector<kinecal::PosePair> two(pairs.begin(), pairs.begin() + 2);
    Check(!kinecal::Solve(two, kinecal::Method::kRefined).ok(), "two samples are refused");

#ifdef KINECAL_CONSUMER_SIM
    const kinecal::sim::Scenario scenario =
        kinecal::sim::LoadScenario(share + "/scenarios/paper_ur10_pair.yaml");
    Check(scenario.robots[0].urdf_path.find("models/ur10/ur10.urdf") != std::string::npos,
          "paper_ur10_pair.yaml: robot 1 is " + scenario.robots[0].urdf_path);
    const kinecal::RobotModel robot1 =
        kinecal::RobotModel::FromUrdfFile(scenario.robots[0].urdf_path);
    Check(robot1.dof() == 6, "the scenario's robot 1 loads");
#endif
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAILED: %s\n", e.what());
    return 1;
  }
  std::printf("%s\n", failures == 0 ? "kinecal_consumer: all checks passed"
                                    : "kinecal_consumer: some checks FAILED");
  return failures == 0 ? 0 : 1;
}
