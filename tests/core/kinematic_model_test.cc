#include "kinecal/kinematic_model.h"

#include <gtest/gtest.h>

#include <random>

#include "kinecal_testing.h"

namespace kinecal {
namespace {

using testing::PoseNear;
using testing::SourcePath;

RobotModel Ur10() { return RobotModel::FromUrdfFile(SourcePath("models/ur10/ur10.urdf")); }

// A chain that is not in DH form: joints about y and x, with offsets in every direction.
RobotModel NonDhChain() {
  const std::string urdf = R"(<robot name="bent">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="tool0"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0.1 0.02 0.3" rpy="0.1 0 0.2"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.4 -0.05 0.01" rpy="0 0.3 0"/><axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j3" type="prismatic"><parent link="l2"/><child link="tool0"/>
    <origin xyz="0.2 0 0" rpy="0 0 0.5"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)";
  return RobotModel::FromUrdfString(urdf, "bent.urdf", "base", "tool0");
}

Eigen::VectorXd Random(int n, double scale, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = g(rng);
  return v;
}

// Central differences of the body-frame pose change: Log(T^-1 T(x + h e_i)) / h.
template <typename F>
Eigen::MatrixXd NumericBodyJacobian(const F& fk, const Eigen::VectorXd& x) {
  constexpr double h = 1e-6;
  const Pose T = fk(x);
  Eigen::MatrixXd J(6, x.size());
  for (int i = 0; i < x.size(); ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    J.col(i) = (LogSE3(T.inverse() * fk(xp)) - LogSE3(T.inverse() * fk(xm))) / (2 * h);
  }
  return J;
}

void ExpectConsistent(const RobotModel& nominal, uint64_t seed) {
  const KinematicModel km(nominal);
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd p = Random(km.size(), 2e-3, rng);
    const Eigen::VectorXd q = Random(nominal.dof(), 1.0, rng);
    Eigen::MatrixXd J_p, J_q;
    const Pose T = km.Fk(p, q, &J_p, &J_q);
    // The corrected model gives the same pose as the factor chain.
    EXPECT_TRUE(PoseNear(T, km.Apply(p).Fk(q), 1e-12, 1e-12));
    EXPECT_TRUE(PoseNear(T, km.Fk(p, q), 1e-15, 1e-15));
    const Eigen::MatrixXd Jp_num =
        NumericBodyJacobian([&](const Eigen::VectorXd& x) { return km.Fk(x, q); }, p);
    const Eigen::MatrixXd Jq_num =
        NumericBodyJacobian([&](const Eigen::VectorXd& x) { return km.Fk(p, x); }, q);
    EXPECT_LT((J_p - Jp_num).cwiseAbs().maxCoeff(), 1e-7) << "trial " << trial;
    EXPECT_LT((J_q - Jq_num).cwiseAbs().maxCoeff(), 1e-7) << "trial " << trial;
    // J_q is RobotModel::Jacobian of the corrected model in the tip's frame.
    const Eigen::MatrixXd Jg = km.Apply(p).Jacobian(q);
    Eigen::MatrixXd Jb(6, nominal.dof());
    Jb.topRows<3>() = T.rotation().transpose() * Jg.topRows<3>();
    Jb.bottomRows<3>() = T.rotation().transpose() * Jg.bottomRows<3>();
    EXPECT_LT((J_q - Jb).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(KinematicModelTest, Ur10IsCorrectedInUrForm) {
  const KinematicModel km(Ur10());
  EXPECT_TRUE(km.dh_form());
  ASSERT_EQ(km.size(), 24);
  EXPECT_EQ(km.parameters()[0].name, "delta_theta[0]");
  EXPECT_FALSE(km.parameters()[0].is_length);
  EXPECT_EQ(km.parameters()[7].name, "delta_a[1]");
  EXPECT_TRUE(km.parameters()[7].is_length);
  EXPECT_EQ(km.parameters()[14].name, "delta_d[2]");
  EXPECT_EQ(km.parameters()[23].name, "delta_alpha[5]");
  EXPECT_EQ(km.parameters()[23].joint, 5);
}

TEST(KinematicModelTest, DhCorrectionsAreUrCalibrationDeltas) {
  const RobotModel nominal = Ur10();
  const KinematicModel km(nominal);
  std::mt19937_64 rng(3);
  const Eigen::VectorXd p = Random(24, 1e-3, rng);
  const DhDeltas d = km.ToDhDeltas(p);
  EXPECT_DOUBLE_EQ(d.delta_theta[2], p[2]);
  EXPECT_DOUBLE_EQ(d.delta_a[4], p[10]);
  EXPECT_DOUBLE_EQ(d.delta_d[1], p[13]);
  EXPECT_DOUBLE_EQ(d.delta_alpha[5], p[23]);
  EXPECT_EQ(km.FromDhDeltas(d), p);
  const Eigen::VectorXd q = Random(6, 1.0, rng);
  EXPECT_TRUE(PoseNear(km.Fk(p, q), nominal.WithDhDeltas(d).Fk(q), 1e-12, 1e-12));
}

TEST(KinematicModelTest, DhJacobiansMatchFiniteDifferences) { ExpectConsistent(Ur10(), 11); }

TEST(KinematicModelTest, OtherChainsGetOriginCorrections) {
  const RobotModel nominal = NonDhChain();
  const KinematicModel km(nominal);
  EXPECT_FALSE(km.dh_form());
  ASSERT_EQ(km.size(), 6 * (3 + 1));
  EXPECT_EQ(km.parameters()[0].name, "j1.origin.x");
  EXPECT_EQ(km.parameters()[11].name, "j2.origin.rz");
  EXPECT_EQ(km.parameters()[18].name, "tool0.origin.x");
  EXPECT_EQ(km.parameters()[18].joint, 3);
  EXPECT_THROW(km.ToDhDeltas(Eigen::VectorXd::Zero(km.size())), std::invalid_argument);
  ExpectConsistent(nominal, 12);
}

TEST(KinematicModelTest, ZeroCorrectionsAreTheNominalModel) {
  for (const RobotModel& nominal : {Ur10(), NonDhChain()}) {
    const KinematicModel km(nominal);
    std::mt19937_64 rng(5);
    const Eigen::VectorXd q = Random(nominal.dof(), 1.0, rng);
    EXPECT_TRUE(PoseNear(km.Fk(Eigen::VectorXd::Zero(km.size()), q), nominal.Fk(q), 1e-14, 1e-14));
  }
}

TEST(KinematicModelTest, WrongSizesThrow) {
  const KinematicModel km(Ur10());
  EXPECT_THROW(km.Fk(Eigen::VectorXd::Zero(23), Eigen::VectorXd::Zero(6)), std::invalid_argument);
  EXPECT_THROW(km.Fk(Eigen::VectorXd::Zero(24), Eigen::VectorXd::Zero(5)), std::invalid_argument);
  EXPECT_THROW(km.Apply(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  DhDeltas short_deltas;
  short_deltas.delta_theta = short_deltas.delta_a = short_deltas.delta_d = short_deltas.delta_alpha = {0, 0};
  EXPECT_THROW(km.FromDhDeltas(short_deltas), std::invalid_argument);
}

}  // namespace
}  // namespace kinecal
