#include "kinecal/se3.h"

#include <gtest/gtest.h>

#include <limits>

#include "kinecal_testing.h"

namespace kinecal {
namespace {

using testing::RandomRotation;

TEST(Se3Test, ExpLogRoundTripOnNamedEdgeCases) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  for (double angle : {0.0, 1e-12, 1e-8, 1e-6, 0.3, 2.0, M_PI - 1e-3, M_PI - 1e-6, M_PI - 1e-9}) {
    const Eigen::Vector3d w = angle * axis;
    const Eigen::Matrix3d R = ExpSO3(w);
    EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0, 1e-14);
    const Eigen::Vector3d w2 = LogSO3(R);
    EXPECT_NEAR((w2 - w).norm(), 0, 1e-9) << "angle " << angle;
    EXPECT_NEAR(RotationAngle(R), angle, 1e-9);
  }
}

TEST(Se3Test, LogAtExactlyPiGivesAValidAxis) {
  for (const Eigen::Vector3d& axis :
       std::vector<Eigen::Vector3d>{Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                    Eigen::Vector3d(1, 1, 1).normalized()}) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI, axis).toRotationMatrix();
    const Eigen::Vector3d w = LogSO3(R);
    EXPECT_NEAR(w.norm(), M_PI, 1e-12);
    EXPECT_NEAR((ExpSO3(w) - R).norm(), 0, 1e-12);
  }
}

TEST(Se3Test, RandomRotationsRoundTrip) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Matrix3d R = RandomRotation(rng);
    EXPECT_NEAR((ExpSO3(LogSO3(R)) - R).norm(), 0, 1e-12);
  }
}

TEST(Se3Test, Se3ExpLogRoundTrip) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 100; ++i) {
    Vector6d xi;
    for (int k = 0; k < 6; ++k) xi(k) = n(rng);
    if (xi.tail<3>().norm() > 3.0) continue;
    const Pose T = ExpSE3(xi);
    EXPECT_NEAR((LogSE3(T) - xi).norm(), 0, 1e-9);
  }
  Vector6d tiny;
  tiny << 0.1, 0.2, 0.3, 1e-10, 0, 0;
  EXPECT_NEAR((LogSE3(ExpSE3(tiny)) - tiny).norm(), 0, 1e-14);
}

TEST(Se3Test, PoseRejectsNonRotations) {
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  M(0, 0) = 1.1;
  EXPECT_THROW(Pose(M, Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(Pose(-Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()), std::invalid_argument);
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T(3, 0) = 1;
  EXPECT_THROW(Pose::FromMatrix(T), std::invalid_argument);
  EXPECT_THROW(Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(NAN, 0, 0)), std::invalid_argument);
  // Finite entries whose R^T R and determinant overflow to NaN (inf - inf) are no rotation either.
  M << 0, 0, 0, 0, 1e200, 1e200, 0, 1e200, -1e200;
  EXPECT_THROW(Pose(M, Eigen::Vector3d::Zero()), std::invalid_argument);
}

TEST(Se3Test, FromMatrixKeepingRotationReturnsAPoseHandedOutBitForBit) {
  std::mt19937_64 rng(5);
  for (int i = 0; i < 20; ++i) {
    const Pose P = testing::RandomPose(rng, 1.0);
    const Pose Q = Pose::FromMatrixKeepingRotation(P.matrix());
    EXPECT_EQ(Q.matrix(), P.matrix());
  }
  // Further from a rotation than round-off: projected, as FromMatrix does; and checked alike.
  Eigen::Matrix4d T = testing::RandomPose(rng, 1.0).matrix();
  T(0, 1) += 1e-9;
  EXPECT_EQ(Pose::FromMatrixKeepingRotation(T).matrix(), Pose::FromMatrix(T).matrix());
  EXPECT_NE(Pose::FromMatrixKeepingRotation(T).matrix(), T);
  T(3, 0) = 1;
  EXPECT_THROW(Pose::FromMatrixKeepingRotation(T), std::invalid_argument);
}

TEST(Se3Test, CompositionFollowsFrameConvention) {
  std::mt19937_64 rng(3);
  const Pose T_a_b = testing::RandomPose(rng, 1.0), T_b_c = testing::RandomPose(rng, 1.0);
  const Eigen::Vector3d p_c(0.1, -0.2, 0.3);
  EXPECT_NEAR(((T_a_b * T_b_c) * p_c - T_a_b * (T_b_c * p_c)).norm(), 0, 1e-15);
  EXPECT_TRUE(testing::PoseNear(T_a_b * T_a_b.inverse(), Pose::Identity(), 1e-14, 1e-15));
}

TEST(Se3Test, ProjectionAndChordalMean) {
  std::mt19937_64 rng(5);
  const Eigen::Matrix3d R = RandomRotation(rng);
  Eigen::Matrix3d noisy = R;
  noisy(0, 1) += 1e-3;
  const Eigen::Matrix3d P = ProjectToSO3(noisy);
  EXPECT_NEAR(P.determinant(), 1.0, 1e-12);
  EXPECT_LT(RotationAngle(P.transpose() * R), 1e-3);
  // A reflection projects to a rotation, never to det -1.
  EXPECT_NEAR(ProjectToSO3(-Eigen::Matrix3d::Identity()).determinant(), 1.0, 1e-12);
  // Mean of symmetric perturbations is the centre.
  const Eigen::Vector3d d(0.01, -0.02, 0.015);
  const Eigen::Matrix3d mean = ChordalMean({R * ExpSO3(d), R * ExpSO3(-d)});
  EXPECT_LT(RotationAngle(mean.transpose() * R), 1e-9);
  EXPECT_THROW(ChordalMean({}), std::invalid_argument);
}

// Eigen's SVD of a matrix with a NaN returns arbitrary (even uninitialised) numbers; the
// projection must not turn them into a "rotation" that later finiteness checks would pass.
TEST(Se3Test, ProjectionOfANonFiniteMatrixIsNaN) {
  for (double bad : {std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
    Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
    M(1, 2) = bad;
    EXPECT_TRUE(ProjectToSO3(M).array().isNaN().all()) << ProjectToSO3(M);
    EXPECT_FALSE(Pose::FromProjected(M, Eigen::Vector3d::Zero()).rotation().allFinite());
  }
}

TEST(Se3Test, RpyRoundTripIncludingNearGimbalAndPi) {
  for (const Eigen::Vector3d& rpy : std::vector<Eigen::Vector3d>{Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(-3.1, 0.1, 2.0),
                                    Eigen::Vector3d(M_PI, 0, 0), Eigen::Vector3d(0.2, 1.5, -0.4),
                                    // within 1e-6 and 1e-9 of gimbal lock, and at it
                                    Eigen::Vector3d(0.3, M_PI / 2 - 1e-6, -0.2),
                                    Eigen::Vector3d(0.3, M_PI / 2 - 1e-9, -0.2),
                                    Eigen::Vector3d(-2.5, -M_PI / 2 + 1e-9, 1.0),
                                    Eigen::Vector3d(0.3, M_PI / 2, -0.2)}) {
    const Eigen::Matrix3d R = RotationFromRpy(rpy);
    EXPECT_NEAR((RotationFromRpy(RpyFromRotation(R)) - R).norm(), 0, 1e-12);
  }
}

// T Exp(xi) T^-1 = Exp(Ad(T) xi): the adjoint carries a twist from one frame to another.
TEST(Se3Test, AdjointMovesTwistsAcrossFrames) {
  Vector6d a, xi;
  a << 0.3, -0.2, 0.5, 0.4, -0.7, 1.1;
  xi << 0.05, 0.02, -0.04, 0.3, 0.1, -0.2;
  const Pose T = ExpSE3(a);
  EXPECT_TRUE(testing::PoseNear(T * ExpSE3(xi) * T.inverse(), ExpSE3(Adjoint(T) * xi), 1e-12, 1e-12));
  EXPECT_TRUE((Adjoint(T.inverse()) * Adjoint(T)).isIdentity(1e-12));
}

}  // namespace
}  // namespace kinecal
