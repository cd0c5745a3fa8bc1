#include "kinecal/solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>

#include "heap_counter.h"
#include "kinecal/input_error.h"
#include "kinecal/pose_pairs_io.h"
#include "kinecal_testing.h"
#include "synthetic_cell.h"

namespace kinecal {
namespace {

using testing::PoseNear;

constexpr double kDeg = M_PI / 180.0;

class SolverTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new RobotModel(RobotModel::FromUrdfFile(testing::SourcePath("models/ur10/ur10.urdf")));
    samples_ = new std::vector<testing::CoupledSample>(testing::MakeCoupledSamples(
        *model_, *model_, testing::TrueT_M1_M2(), testing::TrueT_E1_E2(), 37, /*seed=*/2018));
  }
  static void TearDownTestSuite() {
    delete model_;
    delete samples_;
  }
  static RobotModel* model_;
  static std::vector<testing::CoupledSample>* samples_;
};
RobotModel* SolverTest::model_ = nullptr;
std::vector<testing::CoupledSample>* SolverTest::samples_ = nullptr;

class SolverMethodTest : public SolverTest, public ::testing::WithParamInterface<Method> {};

TEST_P(SolverMethodTest, NoiseFreeRecovery) {
  const auto pairs = testing::PairsFromSamples(*model_, *model_, *samples_, 0.0, 1);
  const SolveResult r = Solve(pairs, GetParam());
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(PoseNear(r.T_M1_M2, testing::TrueT_M1_M2(), 1e-9, 1e-9)) << MethodName(GetParam());
  EXPECT_TRUE(PoseNear(r.T_E1_E2, testing::TrueT_E1_E2(), 1e-9, 1e-9)) << MethodName(GetParam());
  EXPECT_LT(r.residuals.translation_max_mm, 1e-6);
  EXPECT_EQ(r.residuals.samples.size(), pairs.size());
}

// Tolerances under sigma = 1e-4 rad joint noise on both robots (37 samples), per method:
// {rotation deg, translation mm} of T_M1_M2, chosen at ~2x the error seen over 10 seeds.
const std::map<Method, std::pair<double, double>> kNoiseTolerance = {
    {Method::kParkMartin, {0.05, 1.2}}, {Method::kParkMartinPairs, {0.015, 0.5}},
    {Method::kTsaiLenz, {0.015, 0.5}},  {Method::kHoraud, {0.015, 0.5}},
    {Method::kAndreff, {0.015, 0.5}},   {Method::kDaniilidis, {0.05, 2.0}},
    {Method::kShah, {0.015, 0.5}},      {Method::kLi, {0.015, 0.5}},
    {Method::kRefined, {0.015, 0.5}}};

TEST_P(SolverMethodTest, JointNoiseWithinPerMethodTolerance) {
  const auto [rot_tol_deg, trans_tol_mm] = kNoiseTolerance.at(GetParam());
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    const auto pairs = testing::PairsFromSamples(*model_, *model_, *samples_, 1e-4, seed);
    const SolveResult r = Solve(pairs, GetParam());
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_TRUE(PoseNear(r.T_M1_M2, testing::TrueT_M1_M2(), rot_tol_deg * kDeg, trans_tol_mm * 1e-3))
        << MethodName(GetParam()) << " seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(AllMethods, SolverMethodTest, ::testing::ValuesIn(AllMethods()),
                         [](const auto& param_info) {
                           std::string n = MethodName(param_info.param);
                           for (char& c : n) if (c == '-') c = '_';
                           return n;
                         });

/// Mean over seeds of a combined error (mm + mm-equivalent of rotation at 1 m).
double MeanError(const RobotModel& model, const std::vector<testing::CoupledSample>& samples,
                 Method method, int seeds) {
  double sum = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const auto pairs = testing::PairsFromSamples(model, model, samples, 1e-4, 100 + seed);
    const SolveResult r = Solve(pairs, method);
    EXPECT_TRUE(r.ok());
    const PoseError e = PoseDistance(r.T_M1_M2, testing::TrueT_M1_M2());
    sum += e.translation_m * 1e3 + e.rotation_rad * 1e3;
  }
  return sum / seeds;
}

TEST_F(SolverTest, AllPairsAndAxybAtLeastAsAccurateAsPaperFormulation) {
  constexpr int kSeeds = 20;
  const double paper = MeanError(*model_, *samples_, Method::kParkMartin, kSeeds);
  for (Method m : {Method::kParkMartinPairs, Method::kShah, Method::kLi, Method::kRefined}) {
    const double e = MeanError(*model_, *samples_, m, kSeeds);
    std::cout << MethodName(m) << " mean error " << e << " vs park-martin " << paper << "\n";
    EXPECT_LE(e, paper) << MethodName(m);
  }
}

TEST_F(SolverTest, DefaultMethodIsTheMostAccurate) {
  constexpr int kSeeds = 20;
  const double best = MeanError(*model_, *samples_, DefaultMethod(), kSeeds);
  for (Method m : AllMethods()) {
    EXPECT_LE(best, MeanError(*model_, *samples_, m, kSeeds) * (1 + 1e-9)) << MethodName(m);
  }
}

TEST_F(SolverTest, ZeroRotationAndNearPiMotionsAreHandled) {
  // Samples related by pure translations, exact half turns, and one generic set.
  const Pose X = testing::TrueT_M1_M2(), Y = testing::TrueT_E1_E2();
  std::vector<PosePair> pairs;
  std::mt19937_64 rng(9);
  const Pose base = testing::RandomPose(rng, 0.5);
  const std::vector<Pose> moves = {
      Pose::Identity(),
      Pose::Translation(Eigen::Vector3d(0.1, 0, 0)),  // zero rotation
      Pose::Rotation(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix()),
      Pose::Rotation(Eigen::AngleAxisd(M_PI - 1e-7, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix()),
      Pose(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix(), Eigen::Vector3d(0, 0.2, 0)),
      Pose(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(), Eigen::Vector3d(0.1, 0.1, 0))};
  for (const Pose& m : moves) {
    const Pose T_M1_E1 = base * m;
    pairs.push_back({T_M1_E1, X.inverse() * T_M1_E1 * Y});
  }
  for (Method method : AllMethods()) {
    const SolveResult r = Solve(pairs, method);
    ASSERT_TRUE(r.ok()) << MethodName(method) << ": " << r.message;
    EXPECT_TRUE(PoseNear(r.T_M1_M2, X, 1e-7, 1e-7)) << MethodName(method);
    EXPECT_TRUE(PoseNear(r.T_E1_E2, Y, 1e-7, 1e-7)) << MethodName(method);
  }
}

std::vector<PosePair> PairsAboutOneAxis(int n, double noise) {
  const Pose X = testing::TrueT_M1_M2(), Y = testing::TrueT_E1_E2();
  std::mt19937_64 rng(17);
  std::normal_distribution<double> g(0, 1);
  std::vector<PosePair> pairs;
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.2, 1).normalized();
  for (int i = 0; i < n; ++i) {
    const Pose T_M1_E1(Eigen::AngleAxisd(0.2 * i, axis).toRotationMatrix(),
                       Eigen::Vector3d(0.5 + 0.01 * i, 0.02 * i, 0.3));
    const Eigen::Vector3d dn(g(rng), g(rng), g(rng));
    pairs.push_back({T_M1_E1 * Pose::Rotation(ExpSO3(noise * dn)), X.inverse() * T_M1_E1 * Y});
  }
  return pairs;
}

TEST_F(SolverTest, DegenerateDataIsReportedNotGuessed) {
  for (Method m : AllMethods()) {
    const SolveResult one_axis = Solve(PairsAboutOneAxis(10, 0.0), m);
    EXPECT_EQ(one_axis.status, SolveStatus::kDegenerate) << MethodName(m);
    EXPECT_NE(one_axis.message.find("one axis"), std::string::npos) << one_axis.message;
    const SolveResult noisy_axis = Solve(PairsAboutOneAxis(10, 1e-6), m);
    EXPECT_EQ(noisy_axis.status, SolveStatus::kDegenerate) << MethodName(m);

    const auto pairs = testing::PairsFromSamples(*model_, *model_, *samples_, 0.0, 1);
    const SolveResult too_few = Solve({pairs[0], pairs[1]}, m);
    EXPECT_EQ(too_few.status, SolveStatus::kDegenerate);
    EXPECT_NE(too_few.message.find("too few samples"), std::string::npos);

    const SolveResult none = Solve({}, m);
    EXPECT_EQ(none.status, SolveStatus::kDegenerate);

    std::vector<PosePair> translations;
    for (int i = 0; i < 5; ++i) {
      const Pose T = Pose::Translation(Eigen::Vector3d(0.1 * i, 0.05 * i * i, 0.3));
      translations.push_back({T, testing::TrueT_M1_M2().inverse() * T * testing::TrueT_E1_E2()});
    }
    const SolveResult no_rotation = Solve(translations, m);
    EXPECT_EQ(no_rotation.status, SolveStatus::kDegenerate);
    EXPECT_NE(no_rotation.message.find("too little rotation"), std::string::npos);
  }
}

const std::vector<Method> kAllPairsMethods = {Method::kParkMartinPairs, Method::kTsaiLenz,
                                              Method::kHoraud, Method::kAndreff,
                                              Method::kDaniilidis};

/// n noise-free samples with uniformly random flange orientations (so many i<j motions rotate by
/// more than 150 deg and some near pi: every method's sign resolution is exercised).
std::vector<PosePair> RandomConsistentPairs(int n, uint64_t seed) {
  const Pose X = testing::TrueT_M1_M2(), Y = testing::TrueT_E1_E2();
  std::mt19937_64 rng(seed);
  std::vector<PosePair> pairs;
  for (int i = 0; i < n; ++i) {
    const Pose T_M1_E1 = testing::RandomPose(rng, 0.5);
    pairs.push_back({T_M1_E1, X.inverse() * T_M1_E1 * Y});
  }
  return pairs;
}

TEST(SolverAllPairsTest, ManySamplesUseEveryMotionAndRecoverTheTruth) {
  constexpr int kSamples = 300;
  const auto pairs = RandomConsistentPairs(kSamples, 400);
  for (Method m : kAllPairsMethods) {
    const SolveResult r = Solve(pairs, m);
    ASSERT_TRUE(r.ok()) << MethodName(m) << ": " << r.message;
    EXPECT_EQ(r.motions_used, int64_t{kSamples} * (kSamples - 1) / 2) << MethodName(m);
    EXPECT_TRUE(PoseNear(r.T_M1_M2, testing::TrueT_M1_M2(), 1e-9, 1e-9)) << MethodName(m);
    EXPECT_TRUE(PoseNear(r.T_E1_E2, testing::TrueT_E1_E2(), 1e-9, 1e-9)) << MethodName(m);
  }
}

TEST(SolverAllPairsTest, HeapGrowsWithTheSamplesNotWithTheMotions) {
  // 300 samples have 44 850 motions: held as before (two poses and two rotation vectors each),
  // they took 11 MB, 36 kB per sample; streamed, the solvers keep a few poses per sample.
  constexpr int kSamples = 300;
  constexpr std::size_t kMaxBytesPerSample = 4096;
  const auto pairs = RandomConsistentPairs(kSamples, 300);
  for (Method m : kAllPairsMethods) {
    testing::ResetHeapPeak();
    const std::size_t before = testing::HeapBytesInUse();
    const SolveResult r = Solve(pairs, m);
    const std::size_t peak = testing::HeapPeakBytes() - before;
    ASSERT_TRUE(r.ok()) << MethodName(m) << ": " << r.message;
    EXPECT_LT(peak, kMaxBytesPerSample * kSamples) << MethodName(m) << " held " << peak << " bytes";
  }
}

/// Park & Martin over all i<j motions, computed directly as solver.cc did before it streamed the
/// motions: every motion stored, M = sum beta alpha^T, R_X = (M^T M)^(-1/2) M^T (the orthogonal
/// polar factor of M^T), p_X from the stacked (I - R_A) p_X = p_A - R_X p_B (Gaspar et al. Eqs.
/// 9-11). Valid when no motion is near pi (no sign flips).
Pose DirectParkMartinPairs(const std::vector<PosePair>& pairs) {
  std::vector<std::pair<Pose, Pose>> motions;
  for (size_t i = 0; i < pairs.size(); ++i) {
    for (size_t j = i + 1; j < pairs.size(); ++j) {
      motions.emplace_back(pairs[j].T_M1_E1 * pairs[i].T_M1_E1.inverse(),
                           pairs[j].T_M2_E2 * pairs[i].T_M2_E2.inverse());
    }
  }
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (const auto& [A, B] : motions) {
    EXPECT_LT(RotationAngle(A.rotation()), 150 * kDeg);
    M += LogSO3(B.rotation()) * LogSO3(A.rotation()).transpose();
  }
  const Eigen::Matrix3d R_X = ProjectToSO3(M.transpose());
  Eigen::MatrixXd C(3 * motions.size(), 3);
  Eigen::VectorXd D(3 * motions.size());
  for (size_t k = 0; k < motions.size(); ++k) {
    const auto& [A, B] = motions[k];
    C.block<3, 3>(3 * k, 0) = Eigen::Matrix3d::Identity() - A.rotation();
    D.segment<3>(3 * k) = A.translation() - R_X * B.translation();
  }
  return Pose(R_X, C.colPivHouseholderQr().solve(D));
}

TEST_F(SolverTest, StreamedAllPairsMatchDirectAccumulationOverStoredMotions) {
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const auto pairs = testing::PairsFromSamples(*model_, *model_, *samples_, 1e-4, seed);
    const SolveResult r = Solve(pairs, Method::kParkMartinPairs);
    ASSERT_TRUE(r.ok()) << r.message;
    // Round-off only: the noise moves the answer by ~1e-4, not 1e-11.
    EXPECT_TRUE(PoseNear(r.T_M1_M2, DirectParkMartinPairs(pairs), 1e-11, 1e-11)) << "seed " << seed;
  }
}

TEST_F(SolverTest, NonFiniteInputIsRejectedNamingTheSample) {
  const auto good = testing::PairsFromSamples(*model_, *model_, *samples_, 0.0, 1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto nan_translation = good;
  nan_translation[5].T_M2_E2 =
      Pose::FromProjected(good[5].T_M2_E2.rotation(), Eigen::Vector3d(0.1, nan, 0.2));
  auto inf_translation = good;  // as when a product upstream overflowed
  inf_translation[12].T_M1_E1 = Pose::Translation(Eigen::Vector3d(0, 0, 1e308)) *
                                Pose::Translation(Eigen::Vector3d(0, 0, 1e308)) * good[12].T_M1_E1;
  ASSERT_EQ(inf_translation[12].T_M1_E1.translation().z(), inf);
  for (Method m : AllMethods()) {
    const SolveResult a = Solve(nan_translation, m);
    EXPECT_EQ(a.status, SolveStatus::kDegenerate) << MethodName(m);
    EXPECT_NE(a.message.find("sample 5 "), std::string::npos) << a.message;
    EXPECT_NE(a.message.find("T_M2_E2"), std::string::npos) << a.message;
    const SolveResult b = Solve(inf_translation, m);
    EXPECT_EQ(b.status, SolveStatus::kDegenerate) << MethodName(m);
    EXPECT_NE(b.message.find("sample 12 "), std::string::npos) << b.message;
    EXPECT_NE(b.message.find("T_M1_E1"), std::string::npos) << b.message;
  }
}

TEST_F(SolverTest, OverflowingInputGivesNoOkAnswer) {
  // Finite but absurd: 1e308 m squared overflows, so answers and residuals cannot be finite.
  auto pairs = testing::PairsFromSamples(*model_, *model_, *samples_, 0.0, 1);
  pairs[3].T_M2_E2 = Pose(pairs[3].T_M2_E2.rotation(), Eigen::Vector3d(1e308, 0.0, 0.0));
  for (Method m : AllMethods()) {
    const SolveResult r = Solve(pairs, m);
    EXPECT_EQ(r.status, SolveStatus::kDegenerate) << MethodName(m) << ": " << r.message;
  }
  // Shah's method itself succeeds here (a 6e305 m translation); the answer check stops it.
  const SolveResult shah = Solve(pairs, Method::kShah);
  EXPECT_NE(shah.message.find("shah: solution is"), std::string::npos) << shah.message;
}

TEST(SolverPlausibilityTest, NonFiniteOrFarSolutionsAreImplausible) {
  const SolveOptions options;
  const Pose X = testing::TrueT_M1_M2(), Y = testing::TrueT_E1_E2();
  Residuals fine;
  fine.rotation_rms_deg = fine.rotation_max_deg = 0.1;
  fine.translation_rms_mm = fine.translation_max_mm = 0.5;
  EXPECT_EQ(ImplausibleSolutionReason(X, Y, fine, options), "");

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Pose nan_X = Pose::FromProjected(X.rotation(), Eigen::Vector3d(nan, 0, 0));
  EXPECT_NE(ImplausibleSolutionReason(nan_X, Y, fine, options).find("T_M1_M2"), std::string::npos);
  const double inf = std::numeric_limits<double>::infinity();
  const Pose inf_Y = Pose::FromProjected(Y.rotation(), Eigen::Vector3d(0, -inf, 0));
  EXPECT_NE(ImplausibleSolutionReason(X, inf_Y, fine, options).find("T_E1_E2 has a NaN"),
            std::string::npos);
  const Pose far_X(X.rotation(), Eigen::Vector3d(6e305, 0, 0));
  EXPECT_NE(ImplausibleSolutionReason(far_X, Y, fine, options).find("implausible"),
            std::string::npos);
  Residuals overflowed = fine;
  overflowed.translation_rms_mm = inf;
  EXPECT_NE(ImplausibleSolutionReason(X, Y, overflowed, options).find("residuals"),
            std::string::npos);
  overflowed = fine;
  overflowed.rotation_max_deg = nan;
  EXPECT_NE(ImplausibleSolutionReason(X, Y, overflowed, options), "");
}

/// Reads the shared datasets' matrix CSV (A_00..A_33, B_00..B_33).
std::vector<PosePair> ReadDataset(const std::string& rel) {
  const std::string path = testing::SharedPath(rel);
  const std::vector<PosePair> pairs = ReadPosePairsCsv(path);
  EXPECT_FALSE(pairs.empty()) << path;
  return pairs;
}

TEST(SolverRealDataTest, MoveItEyeToHandEveryMethodMatchesPublishedAnswer) {
  KINECAL_REQUIRE_SHARED_DATASETS();
  // pose1 = base_T_flange = T_M1_E1, pose2 = cam_T_target = T_M2_E2; T_M1_M2 = base_T_cam.
  const auto pairs = ReadDataset("datasets/moveit_eye_to_hand_50/pairs_normalized.csv");
  ASSERT_EQ(pairs.size(), 50u);
  const Pose published(RotationFromRpy(Eigen::Vector3d::Zero()) *
                           (Eigen::AngleAxisd(0.230, Eigen::Vector3d::UnitX()) *
                            Eigen::AngleAxisd(-2.540, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(1.950, Eigen::Vector3d::UnitZ()))
                               .toRotationMatrix(),
                       Eigen::Vector3d(0.659, -0.249, 0.830));
  for (Method m : AllMethods()) {
    const SolveResult r = Solve(pairs, m);
    ASSERT_TRUE(r.ok()) << MethodName(m) << ": " << r.message;
    const PoseError e = PoseDistance(r.T_M1_M2, published);
    std::cout << MethodName(m) << ": " << e.rotation_rad / kDeg << " deg, "
              << e.translation_m * 1e3 << " mm from published; rms " << r.residuals.rotation_rms_deg
              << " deg " << r.residuals.translation_rms_mm << " mm\n";
    EXPECT_TRUE(PoseNear(r.T_M1_M2, published, 0.5 * kDeg, 3e-3)) << MethodName(m);
  }
}

TEST(SolverRealDataTest, CamodocalOutliersAreTheLargestResiduals) {
  KINECAL_REQUIRE_SHARED_DATASETS();
  const auto pairs = ReadDataset("datasets/camodocal_ur_artag_42/pairs_normalized.csv");
  ASSERT_EQ(pairs.size(), 42u);
  std::vector<PosePair> inliers;
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (i != 36 && i != 21) inliers.push_back(pairs[i]);
  }
  for (Method m : {Method::kParkMartinPairs, Method::kShah, Method::kLi, Method::kRefined,
                   Method::kAndreff, Method::kHoraud, Method::kTsaiLenz, Method::kDaniilidis}) {
    const SolveResult all = Solve(pairs, m);
    ASSERT_TRUE(all.ok()) << all.message;
    size_t worst = 0;
    for (size_t i = 0; i < pairs.size(); ++i) {
      if (all.residuals.samples[i].rotation_deg > all.residuals.samples[worst].rotation_deg) worst = i;
    }
    EXPECT_EQ(worst, 36u) << MethodName(m);
    const SolveResult in = Solve(inliers, m);
    ASSERT_TRUE(in.ok()) << in.message;
    std::cout << MethodName(m) << " inliers rms " << in.residuals.rotation_rms_deg << " deg "
              << in.residuals.translation_rms_mm << " mm\n";
    EXPECT_LT(in.residuals.rotation_rms_deg, 2.5) << MethodName(m);
    EXPECT_LT(in.residuals.translation_rms_mm, 8.0) << MethodName(m);
  }
}

// ---- The summary (Ceres' Solver::Summary) -----------------------------------------------------

TEST_P(SolverMethodTest, SummaryReportsTheSolve) {
  const Method m = GetParam();
  const auto pairs = testing::PairsFromSamples(*model_, *model_, *samples_, 1e-4, 3);
  const SolveResult r = Solve(pairs, m);
  ASSERT_TRUE(r.ok()) << r.message;
  const SolveSummary& s = r.summary;
  EXPECT_EQ(s.method, m);
  EXPECT_GE(s.wall_time_s, 0.0);
  // The cost is half the sum of squared closure residuals [m, rad] of the answer: at least the
  // translation part the residuals report, in mm.
  double translation_m2 = 0;
  for (const auto& sample : r.residuals.samples) {
    translation_m2 += std::pow(sample.translation_mm * 1e-3, 2);
  }
  EXPECT_GE(s.final_cost, 0.5 * translation_m2 * (1 - 1e-9));
  EXPECT_GT(s.final_cost, 0.0);  // noisy data cannot be fitted exactly
  const std::string brief = s.BriefReport();
  EXPECT_EQ(brief.find('\n'), std::string::npos) << brief;
  EXPECT_EQ(brief.rfind(MethodName(m) + ": " + TerminationName(s.termination), 0), 0u) << brief;
  if (m == Method::kRefined) {
    EXPECT_EQ(s.termination, Termination::kConverged) << s.termination_message;
    EXPECT_GE(s.iterations, 1);
    EXPECT_LE(s.final_cost, s.initial_cost);
    EXPECT_GE(s.gradient_max_norm, 0.0);
    // The count the message has always carried is the field's.
    EXPECT_NE(r.message.find("converged in " + std::to_string(s.iterations) + " Levenberg"),
              std::string::npos)
        << r.message;
    EXPECT_NE(brief.find("iterations " + std::to_string(s.iterations)), std::string::npos);
  } else {
    EXPECT_EQ(s.termination, Termination::kClosedForm);
    EXPECT_EQ(s.iterations, 0);
    EXPECT_EQ(s.initial_cost, s.final_cost);
    EXPECT_LT(s.gradient_max_norm, 0.0);
  }
}

TEST_F(SolverTest, RefinementLowersTheCostOfItsShahStart) {
  const auto pairs = testing::PairsFromSamples(*model_, *model_, *samples_, 1e-4, 4);
  const SolveResult shah = Solve(pairs, Method::kShah);
  const SolveResult refined = Solve(pairs, Method::kRefined);
  ASSERT_TRUE(shah.ok() && refined.ok()) << shah.message << refined.message;
  EXPECT_NEAR(refined.summary.initial_cost, shah.summary.final_cost,
              1e-12 * shah.summary.final_cost);
  EXPECT_LT(refined.summary.final_cost, shah.summary.final_cost);
}

TEST_F(SolverTest, DegenerateDataHaveADegenerateSummaryWithNoCost) {
  for (Method m : AllMethods()) {
    const SolveResult r = Solve(PairsAboutOneAxis(10, 0.0), m);
    ASSERT_EQ(r.status, SolveStatus::kDegenerate) << MethodName(m);
    EXPECT_EQ(r.summary.termination, Termination::kDegenerate) << MethodName(m);
    EXPECT_NE(r.summary.termination_message.find("one axis"), std::string::npos)
        << r.summary.termination_message;
    EXPECT_EQ(r.summary.final_cost, -1.0);
    EXPECT_NE(r.summary.BriefReport().find("degenerate (data rejected: all rotations"),
              std::string::npos)
        << r.summary.BriefReport();
  }
  const SolveSummary never;
  EXPECT_EQ(never.termination, Termination::kNotSolved);
  EXPECT_NE(never.BriefReport().find("not-solved"), std::string::npos) << never.BriefReport();
}

// With no damped step allowed the loop only decides about Shah's start: on exact data that is
// the minimum (convergence, ok), on noisy data it is not, and that must not be called converged.
TEST_F(SolverTest, RefinementThatMakesNoProgressIsNotReportedConverged) {
  SolveOptions no_steps;
  no_steps.max_damping_tries = 0;
  const auto noisy = testing::PairsFromSamples(*model_, *model_, *samples_, 1e-4, 5);
  const SolveResult stalled = Solve(noisy, Method::kRefined, no_steps);
  EXPECT_EQ(stalled.status, SolveStatus::kNotConverged) << stalled.message;
  EXPECT_EQ(stalled.summary.termination, Termination::kNoProgress);
  EXPECT_NE(stalled.message.find("no progress"), std::string::npos) << stalled.message;
  EXPECT_EQ(stalled.message.find("converged in"), std::string::npos) << stalled.message;
  EXPECT_EQ(stalled.summary.final_cost, stalled.summary.initial_cost);

  // Built exactly (not through IK, which converges to ~1e-10): Shah's answer is the minimum.
  const SolveResult at_minimum = Solve(RandomConsistentPairs(37, 7), Method::kRefined, no_steps);
  EXPECT_TRUE(at_minimum.ok()) << at_minimum.message;
  EXPECT_EQ(at_minimum.summary.termination, Termination::kConverged);
  EXPECT_NE(at_minimum.summary.termination_message.find("at a minimum"), std::string::npos)
      << at_minimum.summary.termination_message;
}

TEST_F(SolverTest, RefinementOutOfIterationsSaysSo) {
  SolveOptions one;
  one.max_iterations = 1;
  const auto noisy = testing::PairsFromSamples(*model_, *model_, *samples_, 1e-4, 6);
  const SolveResult r = Solve(noisy, Method::kRefined, one);
  EXPECT_EQ(r.status, SolveStatus::kNotConverged) << r.message;
  EXPECT_EQ(r.summary.termination, Termination::kMaxIterations);
  EXPECT_EQ(r.summary.iterations, 1);
  EXPECT_LT(r.summary.final_cost, r.summary.initial_cost);
}

TEST(SolverPlausibilityTest, NonFiniteRotationOfEitherSolutionIsImplausible) {
  const SolveOptions options;
  const Pose X = testing::TrueT_M1_M2(), Y = testing::TrueT_E1_E2();
  Residuals fine;
  fine.rotation_rms_deg = fine.rotation_max_deg = 0.1;
  fine.translation_rms_mm = fine.translation_max_mm = 0.5;
  Eigen::Matrix3d nan_block = Y.rotation();
  nan_block(1, 2) = std::numeric_limits<double>::quiet_NaN();
  const Pose nan_Y = Pose::FromProjected(nan_block, Y.translation());
  ASSERT_FALSE(nan_Y.rotation().allFinite());
  ASSERT_TRUE(nan_Y.translation().allFinite());
  EXPECT_NE(ImplausibleSolutionReason(X, nan_Y, fine, options).find("T_E1_E2 has a NaN"),
            std::string::npos);
  const Pose nan_X = Pose::FromProjected(nan_block, X.translation());
  EXPECT_NE(ImplausibleSolutionReason(nan_X, Y, fine, options).find("T_M1_M2 has a NaN"),
            std::string::npos);
}

// Andreff, Shah and Li solve for 3x3 blocks and project them onto SO(3): how far they were is
// reported. Robot 2's poses unrelated to robot 1's fit no rotation; consistent data fit exactly.
TEST(SolverProjectionTest, HowFarALinearSolutionWasFromARotationIsReported) {
  const auto consistent = RandomConsistentPairs(20, 31);
  std::vector<PosePair> unrelated = consistent;
  std::mt19937_64 rng(32);
  for (auto& p : unrelated) p.T_M2_E2 = testing::RandomPose(rng, 0.5);
  for (Method m : {Method::kAndreff, Method::kShah, Method::kLi, Method::kRefined}) {
    const SolveResult good = Solve(consistent, m);
    ASSERT_TRUE(good.ok()) << good.message;
    EXPECT_LT(good.summary.so3_projection_distance, 1e-9) << MethodName(m);
    const SolveResult bad = Solve(unrelated, m);
    std::cout << MethodName(m) << " on unrelated poses: " << bad.summary.BriefReport() << "\n";
    EXPECT_GT(bad.summary.so3_projection_distance, 0.1) << MethodName(m) << ": " << bad.message;
    if (bad.ok()) {
      EXPECT_NE(bad.summary.BriefReport().find("SO(3) projection"), std::string::npos);
    }
  }
  for (Method m : {Method::kParkMartin, Method::kTsaiLenz, Method::kHoraud}) {
    EXPECT_EQ(Solve(unrelated, m).summary.so3_projection_distance, 0.0) << MethodName(m);
  }
}

// ---- Known failure modes of hand-eye methods (OpenCV's 2024 fixes) ---------------------------

/// Pairs T_M1_E1[n], T_M2_E2[n] = inverse(X) T_M1_E1[n] Y, with robot 2's pose perturbed by
/// sigma_rad and sigma_m (Gaussian, seeded).
std::vector<PosePair> PairsFromFlangePoses(const std::vector<Pose>& T_M1_E1, double sigma_rad,
                                           double sigma_m, uint64_t seed) {
  const Pose X = testing::TrueT_M1_M2(), Y = testing::TrueT_E1_E2();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  std::vector<PosePair> pairs;
  for (const Pose& T : T_M1_E1) {
    Vector6d xi;
    for (int k = 0; k < 3; ++k) xi(k) = sigma_m * g(rng);
    for (int k = 3; k < 6; ++k) xi(k) = sigma_rad * g(rng);
    pairs.push_back({T, X.inverse() * T * Y * ExpSE3(xi)});
  }
  return pairs;
}

// opencv/opencv#24871: Tsai-Lenz broke when many motion pairs rotate very little (their
// Rodrigues vectors are mostly noise); OpenCV now drops pairs below 17.3 deg. Here 24 of 30
// samples sit within 0.3 deg of each other, so 276 of the 435 motions rotate by less than
// 0.6 deg, under 0.01 deg / 0.1 mm of noise.
TEST(SolverKnownFailureTest, TsaiLenzWithManyMotionsOfTooLittleRotation) {
  std::mt19937_64 rng(24871);
  std::uniform_real_distribution<double> u(-1, 1);
  const Pose base = testing::RandomPose(rng, 0.5);
  std::vector<Pose> flange;
  for (int i = 0; i < 24; ++i) {
    const Eigen::Vector3d w(u(rng), u(rng), u(rng));
    flange.push_back(base * Pose::Rotation(ExpSO3(0.3 * kDeg / std::sqrt(3.0) * w)));
  }
  for (int i = 0; i < 6; ++i) flange.push_back(testing::RandomPose(rng, 0.5));
  int small = 0;
  for (size_t i = 0; i < flange.size(); ++i) {
    for (size_t j = i + 1; j < flange.size(); ++j) {
      small += RotationAngle((flange[j] * flange[i].inverse()).rotation()) < 0.6 * kDeg;
    }
  }
  ASSERT_GE(small, 276);
  const auto pairs = PairsFromFlangePoses(flange, 0.01 * kDeg, 1e-4, 1);
  const SolveResult tsai = Solve(pairs, Method::kTsaiLenz);
  const SolveResult park = Solve(pairs, Method::kParkMartinPairs);
  ASSERT_TRUE(tsai.ok()) << tsai.message;
  ASSERT_TRUE(park.ok()) << park.message;
  const PoseError e = PoseDistance(tsai.T_M1_M2, testing::TrueT_M1_M2());
  const PoseError e_park = PoseDistance(park.T_M1_M2, testing::TrueT_M1_M2());
  std::cout << "tsai-lenz " << e.rotation_rad / kDeg << " deg " << e.translation_m * 1e3
            << " mm; park-martin-pairs " << e_park.rotation_rad / kDeg << " deg "
            << e_park.translation_m * 1e3 << " mm\n";
  EXPECT_TRUE(PoseNear(tsai.T_M1_M2, testing::TrueT_M1_M2(), 0.05 * kDeg, 2e-3));
  // No worse than Park-Martin on the same motions by more than noise would explain.
  EXPECT_LT(e.rotation_rad, 3 * e_park.rotation_rad + 0.005 * kDeg);
}

// opencv/opencv#24897: Horaud and Daniilidis compare the quaternions of A and B, and q, -q are
// one rotation; OpenCV now flips a quaternion with a negative real part. The hard case is a
// motion by ~pi, where the real part is ~0 and noise gives A's and B's opposite signs. The
// samples are three copies of {I, Rx(pi), Ry(pi), Rz(pi)} (a group: each motion within a copy
// is an exact half turn), so 18 of the 66 motions rotate by pi before noise.
TEST(SolverKnownFailureTest, QuaternionMethodsWithHalfTurnsOfEitherSign) {
  std::mt19937_64 rng(24897);
  const Pose base = testing::RandomPose(rng, 0.5);
  const Eigen::Matrix3d half_turns[4] = {
      Eigen::Matrix3d::Identity(),
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix(),
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix(),
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix()};
  std::vector<Pose> flange;
  for (int copy = 0; copy < 3; ++copy) {
    const Pose offset = testing::RandomPose(rng, 0.3);
    for (const auto& G : half_turns) {
      flange.push_back(base * offset * Pose(G, Eigen::Vector3d(0.05 * copy, 0.02, -0.03)));
    }
  }
  const auto pairs = PairsFromFlangePoses(flange, 0.01 * kDeg, 1e-4, 2);
  // The failure mode is present: motions whose quaternions, each taken with a real part >= 0,
  // disagree in sign (q_A . (w_B, R_X v_B) < 0 for the true R_X).
  const Eigen::Matrix3d R_X = testing::TrueT_M1_M2().rotation();
  int opposite = 0;
  for (size_t i = 0; i < pairs.size(); ++i) {
    for (size_t j = i + 1; j < pairs.size(); ++j) {
      auto unit = [](const Eigen::Matrix3d& R) {
        Eigen::Quaterniond q(R);
        if (q.w() < 0) q.coeffs() *= -1.0;
        return q;
      };
      const Eigen::Quaterniond qa =
          unit((pairs[j].T_M1_E1 * pairs[i].T_M1_E1.inverse()).rotation());
      const Eigen::Quaterniond qb =
          unit((pairs[j].T_M2_E2 * pairs[i].T_M2_E2.inverse()).rotation());
      opposite += qa.w() * qb.w() + qa.vec().dot(R_X * qb.vec()) < 0;
    }
  }
  ASSERT_GE(opposite, 3) << "no motion exercises the sign";
  for (Method m : {Method::kHoraud, Method::kDaniilidis, Method::kTsaiLenz,
                   Method::kParkMartinPairs}) {
    const SolveResult r = Solve(pairs, m);
    ASSERT_TRUE(r.ok()) << MethodName(m) << ": " << r.message;
    EXPECT_TRUE(PoseNear(r.T_M1_M2, testing::TrueT_M1_M2(), 0.05 * kDeg, 2e-3)) << MethodName(m);
    EXPECT_TRUE(PoseNear(r.T_E1_E2, testing::TrueT_E1_E2(), 0.05 * kDeg, 2e-3)) << MethodName(m);
  }
}

TEST(SolverNamesTest, RoundTrip) {
  for (Method m : AllMethods()) {
    Method parsed;
    ASSERT_TRUE(ParseMethod(MethodName(m), &parsed));
    EXPECT_EQ(parsed, m);
  }
  Method unused;
  EXPECT_FALSE(ParseMethod("opencv", &unused));
}

TEST(SolverNamesTest, AnUnknownNameIsAnInputErrorListingTheMethods) {
  EXPECT_EQ(MethodFromName("tsai-lenz", "--method"), Method::kTsaiLenz);
  try {
    MethodFromName("opencv", "--method");
    ADD_FAILURE() << "an unknown method was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--method"), std::string::npos) << what;
    EXPECT_NE(what.find("unknown method 'opencv'"), std::string::npos) << what;
    for (Method m : AllMethods()) EXPECT_NE(what.find(MethodName(m)), std::string::npos) << what;
  }
  EXPECT_EQ(MethodNames().find("park-martin"), 0u);
}

}  // namespace
}  // namespace kinecal
