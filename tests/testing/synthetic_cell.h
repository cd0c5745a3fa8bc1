// Seeded synthetic data for two coupled UR-10s facing each other: closed-chain-consistent joint
// configurations (both robots solved by IK for the same coupler pose), and pose pairs with joint
// noise pushed through forward kinematics.
#pragma once

#include <random>
#include <vector>

#include "kinecal/robot_model.h"
#include "kinecal/solver.h"
#include "kinecal_testing.h"

namespace kinecal::testing {

struct CoupledSample {
  Eigen::VectorXd q1, q2;  ///< joint angles of robot 1 and robot 2 [rad]
};

/// The truth used throughout the tests: robot 2 faces robot 1 at 1.4 m (rotation ~pi about z,
/// slightly tilted); the coupler is the paper's Table 1 mean.
inline Pose TrueT_M1_M2() {
  return Pose(RotationFromRpy(Eigen::Vector3d(0.004, -0.003, M_PI - 0.02)),
              Eigen::Vector3d(1.4, 0.03, 0.012));
}
inline Pose TrueT_E1_E2() {
  return Pose(RotationFromRpy(Eigen::Vector3d(-179.95, -0.15, -1.10) * M_PI / 180.0),
              Eigen::Vector3d(-0.94, -0.92, 25.82) * 1e-3);
}

/// Draws `n` coupler poses with rotation about all three axes, reachable by both arms, and
/// solves both arms' joints. Throws std::runtime_error if IK fails (it should not).
inline std::vector<CoupledSample> MakeCoupledSamples(const RobotModel& robot1,
                                                     const RobotModel& robot2, const Pose& T_M1_M2,
                                                     const Pose& T_E1_E2, int n, uint64_t seed,
                                                     double max_rotation_rad = 0.6) {
  constexpr double kMaxJointJump = 1.5;  // [rad]
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // Robot 1's flange near the middle of the cell, its z axis pointing at robot 2 (+x).
  const Pose T_M1_E1_nominal(RotationFromRpy(Eigen::Vector3d(0, M_PI / 2, 0)),
                             Eigen::Vector3d(0.70, 0.0, 0.35));
  Eigen::VectorXd seed1(6), seed2(6);
  seed1 << 0.0, -1.9, 1.9, -1.57, -1.57, 0.0;
  seed2 = seed1;
  std::vector<CoupledSample> out;
  int attempts = 0;
  while (static_cast<int>(out.size()) < n) {
    if (++attempts > 50 * n) throw std::runtime_error("MakeCoupledSamples: IK keeps failing");
    const Eigen::Vector3d dp(0.15 * u(rng), 0.25 * u(rng), 0.2 * u(rng));
    const Eigen::Vector3d dw(max_rotation_rad * u(rng), max_rotation_rad * u(rng),
                             max_rotation_rad * u(rng));
    const Pose T_M1_E1 = Pose::Translation(dp) * T_M1_E1_nominal * Pose::Rotation(ExpSO3(dw));
    const Pose T_M2_E2 = T_M1_M2.inverse() * T_M1_E1 * T_E1_E2;
    const IkResult ik1 = SolveIk(robot1, T_M1_E1, seed1);
    const IkResult ik2 = SolveIk(robot2, T_M2_E2, seed2);
    if (!ik1.converged || !ik2.converged) continue;
    if (ik1.q.cwiseAbs().maxCoeff() > 2 * M_PI || ik2.q.cwiseAbs().maxCoeff() > 2 * M_PI) continue;
    // Stay on one IK branch, as a guided arm does: reject jumps from the previous solution.
    if (!out.empty() && ((ik1.q - seed1).cwiseAbs().maxCoeff() > kMaxJointJump ||
                         (ik2.q - seed2).cwiseAbs().maxCoeff() > kMaxJointJump)) {
      continue;
    }
    out.push_back({ik1.q, ik2.q});
    seed1 = ik1.q;
    seed2 = ik2.q;
  }
  return out;
}

/// Pose pairs from joint samples through FK, with Gaussian joint noise sigma [rad] on both arms.
inline std::vector<PosePair> PairsFromSamples(const RobotModel& robot1, const RobotModel& robot2,
                                              const std::vector<CoupledSample>& samples,
                                              double sigma, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma > 0 ? sigma : 1.0);
  std::vector<PosePair> pairs;
  for (const auto& s : samples) {
    Eigen::VectorXd q1 = s.q1, q2 = s.q2;
    if (sigma > 0) {
      for (int i = 0; i < q1.size(); ++i) q1[i] += noise(rng);
      for (int i = 0; i < q2.size(); ++i) q2[i] += noise(rng);
    }
    pairs.push_back({robot1.Fk(q1), robot2.Fk(q2)});
  }
  return pairs;
}

}  // namespace kinecal::testing
