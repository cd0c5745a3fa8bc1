#include "kinecal/solver.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <sstream>
#include <utility>

#include "kinecal/input_error.h"
#include "kinecal/levenberg_marquardt.h"

namespace kinecal {
namespace {

using Matrix9d = Eigen::Matrix<double, 9, 9>;
using Vector9d = Eigen::Matrix<double, 9, 1>;
using Matrix4d = Eigen::Matrix4d;
using Vector4d = Eigen::Vector4d;

/// Relative motions with A X = X B, X = T_M1_M2:
/// A = T_M1_E1[j] inverse(T_M1_E1[i]), B = T_M2_E2[j] inverse(T_M2_E2[i]).
struct Motion {
  Pose A, B;
  Eigen::Vector3d alpha, beta;  ///< log(R_A), log(R_B) (Gašpar et al. Eq. 9), computed once
};

/// The relative-to-first (Gašpar et al. Eqs. 5-7) or all i<j motions of a set of samples,
/// generated on demand in a fixed order (i, then j) and never stored: all-pairs solvers
/// accumulate their normal equations over ForEach, so memory stays O(n) for n(n-1)/2 motions.
class Motions {
 public:
  Motions(const std::vector<PosePair>& pairs, bool all_pairs)
      : pairs_(pairs), first_limit_(all_pairs ? pairs.size() : std::min<size_t>(pairs.size(), 1)) {
    inv1_.reserve(first_limit_);
    inv2_.reserve(first_limit_);
    for (size_t i = 0; i < first_limit_; ++i) {
      inv1_.push_back(pairs[i].T_M1_E1.inverse());
      inv2_.push_back(pairs[i].T_M2_E2.inverse());
    }
  }

  /// Number of motions: n(n-1)/2 for all pairs, n-1 relative to the first sample.
  std::int64_t size() const {
    const auto n = static_cast<std::int64_t>(pairs_.size());
    return first_limit_ == pairs_.size() ? n * (n - 1) / 2 : std::max<std::int64_t>(n - 1, 0);
  }

  /// Calls visit(motion) for every motion, always in the same order.
  template <typename Visit>
  void ForEach(Visit&& visit) const {
    const size_t n = pairs_.size();
    for (size_t i = 0; i < first_limit_; ++i) {
      for (size_t j = i + 1; j < n; ++j) {
        Motion m{pairs_[j].T_M1_E1 * inv1_[i], pairs_[j].T_M2_E2 * inv2_[i], {}, {}};
        m.alpha = LogSO3(m.A.rotation());
        m.beta = LogSO3(m.B.rotation());
        visit(m);
      }
    }
  }

 private:
  const std::vector<PosePair>& pairs_;
  size_t first_limit_;
  std::vector<Pose> inv1_, inv2_;  ///< inverse(T_M1_E1[i]), inverse(T_M2_E2[i]), i < first_limit_
};

// Rank tests: a positive semi-definite system counts as singular when an eigenvalue that must
// be nonzero is below a ratio times the largest. Sums of n unit-size terms carry round-off of
// about n * 2.2e-16 relative to the largest eigenvalue, so every ratio sits above that.

/// Translation normal equations (3x3, 6x6), solved by LDLT: the ratio is 1 / cond, and at 1e-12
/// the solve's round-off (~eps * cond ~ 1e-4 relative) would start to show in the answer, so the
/// translation is reported unobservable instead.
constexpr double kMinNormalEigenRatio = 1e-12;
/// Rotation systems (Park-Martin M^T M, Tsai-Lenz, Horaud, Andreff, Daniilidis) whose answer is
/// a null or extreme eigenvector: the next eigenvalue below 1e-14 of the largest is round-off,
/// i.e. the null space has more dimensions than the method allows (rotation about one axis).
constexpr double kMinRotationEigenRatio = 1e-14;
/// Li's joint 24x24 system is solved like the translations but half its unknowns are rotation
/// entries: a ratio between the two above.
constexpr double kMinJointEigenRatio = 1e-13;
/// Floor for the largest eigenvalue in those ratios: a system that is zero up to round-off (its
/// largest eigenvalue ~0, or slightly negative) is singular whatever the ratio.
constexpr double kTinyEigenvalue = 1e-300;
/// Shah: the top singular value of K is isolated unless the next one is within this fraction
/// (a repeated top value: rotation about one axis leaves vec R_X undetermined).
constexpr double kRepeatedSingularValue = 1e-9;
/// Daniilidis: the quadratic coefficients u.v of the constraint q . q' = 0 count as zero below
/// this (they are dot products of unit eigenvector halves, so absolute).
constexpr double kZeroQuadraticCoefficient = 1e-12;
/// Smallest |det M| of a 3x3 block that RotationFromVec9 rescales (below it the block is
/// numerically rank deficient and not a scaled rotation).
constexpr double kMinBlockDeterminant = 1e-300;

/// The lower eigenvalue `low` of a system whose largest is `high` is round-off.
bool Singular(double low, double high, double ratio) {
  return low <= ratio * std::max(high, kTinyEigenvalue);
}

/// Motions rotating less than this pi-distance are used in the first pass of methods whose
/// rotation-vector or quaternion sign is ambiguous near pi [rad].
constexpr double kUnambiguousMaxAngle = 150.0 * M_PI / 180.0;

/// Least-squares p_X from (I - R_A) p_X = p_A - R_X p_B (Gašpar et al. Eq. 11), with C = I - R_A,
/// D = p_A - R_X p_B. The normal equations are accumulated before R_X is known (in a rotation
/// solver's first pass over the motions): C^T D = sum C^T p_A - sum_b G_b R_X e_b with
/// G_b = sum p_B(b) C^T, which is the same sum regrouped.
class TranslationAxxb {
 public:
  void Add(const Motion& m) {
    const Eigen::Matrix3d C = Eigen::Matrix3d::Identity() - m.A.rotation();
    const Eigen::Vector3d& p_B = m.B.translation();
    CtC_ += C.transpose() * C;
    Ctp_A_ += C.transpose() * m.A.translation();
    for (int b = 0; b < 3; ++b) G_.block<3, 3>(0, 3 * b) += p_B(b) * C.transpose();
  }

  bool Solve(const Eigen::Matrix3d& R_X, Eigen::Vector3d* p_X, std::string* why) const {
    Eigen::Vector3d CtD = Ctp_A_;
    for (int b = 0; b < 3; ++b) CtD -= G_.block<3, 3>(0, 3 * b) * R_X.col(b);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(CtC_);
    if (Singular(es.eigenvalues()(0), es.eigenvalues()(2), kMinNormalEigenRatio)) {
      *why = "translation of T_M1_M2 is unobservable: C^T C is singular (rotation axes do not "
             "span enough directions)";
      return false;
    }
    *p_X = CtC_.ldlt().solve(CtD);
    return true;
  }

 private:
  Eigen::Matrix3d CtC_ = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Ctp_A_ = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 3, 9> G_ = Eigen::Matrix<double, 3, 9>::Zero();  ///< [G_0 G_1 G_2]
};

/// Recovers Y = T_E1_E2 given X by averaging Y_n = inverse(T_M1_E1[n]) X T_M2_E2[n]
/// (chordal mean of rotations, arithmetic mean of translations).
Pose RecoverY(const std::vector<PosePair>& pairs, const Pose& X) {
  std::vector<Eigen::Matrix3d> Rs;
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (const auto& p : pairs) {
    const Pose Y = p.T_M1_E1.inverse() * X * p.T_M2_E2;
    Rs.push_back(Y.rotation());
    t += Y.translation();
  }
  return Pose::FromProjected(ChordalMean(Rs), t / static_cast<double>(pairs.size()));
}

/// Least-squares translations of AX=YB with fixed rotations:
/// R_A t_X - t_Y = R_Y t_B - t_A, with A = T_M1_E1, X = T_E1_E2, Y = T_M1_M2, B = T_M2_E2.
bool SolveTranslationAxyb(const std::vector<PosePair>& pairs, const Eigen::Matrix3d& R_X,
                          const Eigen::Matrix3d& R_Y, Pose* X, Pose* Y, std::string* why) {
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  Vector6d g = Vector6d::Zero();
  for (const auto& p : pairs) {
    Eigen::Matrix<double, 3, 6> J;
    J << p.T_M1_E1.rotation(), -Eigen::Matrix3d::Identity();
    const Eigen::Vector3d r = R_Y * p.T_M2_E2.translation() - p.T_M1_E1.translation();
    H += J.transpose() * J;
    g += J.transpose() * r;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(H);
  if (Singular(es.eigenvalues()(0), es.eigenvalues()(5), kMinNormalEigenRatio)) {
    *why = "translations are unobservable: the normal matrix is singular (too little rotation)";
    return false;
  }
  const Vector6d t = H.ldlt().solve(g);
  *X = Pose::FromProjected(R_X, t.head<3>());
  *Y = Pose::FromProjected(R_Y, t.tail<3>());
  return true;
}

/// Column-major reshape of a 9-vector into a rotation: scale so det = +1, then project. Raises
/// *so3_distance (if given) to the Frobenius distance between the scaled block and the rotation,
/// so that a projection from far off is reported, not silent.
bool RotationFromVec9(const Vector9d& v, Eigen::Matrix3d* R, double* so3_distance) {
  Eigen::Matrix3d M = Eigen::Map<const Eigen::Matrix3d>(v.data());
  const double det = M.determinant();
  if (!std::isfinite(det) || std::abs(det) < kMinBlockDeterminant) return false;
  M *= (det > 0 ? 1.0 : -1.0) / std::cbrt(std::abs(det));
  *R = ProjectToSO3(M);
  if (so3_distance) *so3_distance = std::max(*so3_distance, (M - *R).norm());
  return true;
}

// ---- quaternion helpers (Hamilton, stored as (w, x, y, z) in a Vector4d) ---------------------
Vector4d QuatVec(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  return Vector4d(q.w(), q.x(), q.y(), q.z());
}
/// Matrix of left multiplication: p * q = L(p) q.
Matrix4d QuatL(const Vector4d& p) {
  Matrix4d L;
  L << p(0), -p(1), -p(2), -p(3),  //
      p(1), p(0), -p(3), p(2),     //
      p(2), p(3), p(0), -p(1),     //
      p(3), -p(2), p(1), p(0);
  return L;
}
/// Matrix of right multiplication: p * q = R(q) p.
Matrix4d QuatR(const Vector4d& q) {
  Matrix4d R;
  R << q(0), -q(1), -q(2), -q(3),  //
      q(1), q(0), q(3), -q(2),     //
      q(2), -q(3), q(0), q(1),     //
      q(3), q(2), -q(1), q(0);
  return R;
}
Eigen::Matrix3d QuatToRotation(const Vector4d& q) {
  return Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized().toRotationMatrix();
}
/// Sign of B's quaternion relative to A's for one motion: +1 or -1 so that
/// q_A ~ q_X q_B q_X^-1 for an estimate R_X (without one both are taken with w >= 0, which is right
/// away from pi).
double AlignSign(const Motion& m, const Eigen::Matrix3d& R_X) {
  // q_X q_B q_X^-1 = (w_B, R_X v_B): compare it with q_A.
  const Vector4d qa = QuatVec(m.A.rotation());
  const Vector4d qb = QuatVec(m.B.rotation());
  const Eigen::Vector3d v_img = R_X * qb.tail<3>();
  const Vector4d qb_img(qb(0), v_img.x(), v_img.y(), v_img.z());
  return qa.dot(qb_img) >= 0.0 ? 1.0 : -1.0;
}

/// For near-pi motions the sign of log(R) is ambiguous: flip beta so that alpha . (R_X beta) >= 0
/// for an estimate R_X (without one, +1).
double RotationVectorSign(const Motion& m, const Eigen::Matrix3d& R_X) {
  return m.alpha.dot(R_X * m.beta) < 0 ? -1.0 : 1.0;
}

bool Shah(const std::vector<PosePair>& pairs, Pose* T_E1_E2, Pose* T_M1_M2, std::string* why,
          double* so3_distance);

/// The two passes of a sign-sensitive AX=XB rotation solver, streamed over the motions.
/// `Accumulator` holds one method's normal equations: Add(motion, sign), Solve(R_X, why).
/// Pass 1 accumulates, unsigned, the motions rotating less than kUnambiguousMaxAngle (their
/// rotation-vector and quaternion signs are unambiguous) and hands every motion to `each_motion`
/// (the translation's normal equations); its solution is the reference rotation that resolves the
/// signs. When those motions are fewer than two or too poorly spread, the reference is Shah's
/// method on the absolute poses, which has no such ambiguity, or failing that every motion
/// unsigned (one more pass). Pass 2 accumulates every motion with sign(motion, reference) into
/// `*solved`, whose solution is the answer.
template <typename Accumulator, typename Sign, typename EachMotion>
bool SolveWithResolvedSigns(const Motions& motions, const std::vector<PosePair>& pairs, Sign sign,
                            EachMotion each_motion, Accumulator* solved, Eigen::Matrix3d* R_X,
                            std::string* why) {
  Accumulator first;
  std::int64_t unambiguous = 0;
  motions.ForEach([&](const Motion& m) {
    each_motion(m);
    if (m.alpha.norm() < kUnambiguousMaxAngle) {
      first.Add(m, 1.0);
      ++unambiguous;
    }
  });
  if (unambiguous < 2 || !first.Solve(R_X, why)) {
    Pose shah_X, shah_Y;
    std::string shah_why;
    if (Shah(pairs, &shah_Y, &shah_X, &shah_why, /*so3_distance=*/nullptr)) {
      *R_X = shah_X.rotation();
    } else {
      Accumulator all;
      motions.ForEach([&](const Motion& m) { all.Add(m, 1.0); });
      if (!all.Solve(R_X, why)) return false;
    }
  }
  const Eigen::Matrix3d reference = *R_X;
  motions.ForEach([&](const Motion& m) { solved->Add(m, sign(m, reference)); });
  return solved->Solve(R_X, why);
}

// ---- AX=XB rotation solvers: normal equations accumulated motion by motion --------------------

/// Park & Martin 1994: R_X = (M^T M)^(-1/2) M^T with M = sum beta_j alpha_j^T. (Gašpar et al.
/// print Eq. 10 as (M^T M)^(-1/2) M; with their M the transpose is what makes alpha = R_X beta.)
class ParkMartinRotation {
 public:
  void Add(const Motion& m, double sign) { M_ += (sign * m.beta) * m.alpha.transpose(); }

  bool Solve(Eigen::Matrix3d* R_X, std::string* why) const {
    const Eigen::Matrix3d MtM = M_.transpose() * M_;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(MtM);
    const Eigen::Vector3d ev = es.eigenvalues();
    if (Singular(ev(0), ev(2), kMinRotationEigenRatio)) {
      *why = "M^T M is singular: the rotation axes do not span three directions";
      return false;
    }
    const Eigen::Matrix3d inv_sqrt = es.eigenvectors() *
                                     ev.cwiseSqrt().cwiseInverse().asDiagonal() *
                                     es.eigenvectors().transpose();
    const Eigen::Matrix3d R = inv_sqrt * M_.transpose();
    if (R.determinant() < 0) {
      *why = "(M^T M)^(-1/2) M^T has det -1: the rotation data are inconsistent";
      return false;
    }
    *R_X = ProjectToSO3(R);  // removes round-off only
    return true;
  }

 private:
  Eigen::Matrix3d M_ = Eigen::Matrix3d::Zero();
};

/// Tsai & Lenz 1989 with modified Rodrigues vectors P = 2 sin(theta/2) n:
/// skew(P_A + P_B) P'_X = P_B - P_A, P'_X = tan(theta_X / 2) n_X. P'_X diverges when X rotates by
/// pi (robots facing each other!), so X is solved as X' = X R0 for the R0 in {I, Rx(pi), Ry(pi),
/// Rz(pi)} that keeps |P'_X| smallest: A X' = X' B' with B' = R0^T B R0. The four systems are
/// accumulated side by side.
class TsaiLenzRotation {
 public:
  void Add(const Motion& m, double sign) {
    const Eigen::Vector3d P_A = ModifiedRodrigues(m.alpha);
    const Eigen::Vector3d signed_P_B = sign * ModifiedRodrigues(m.beta);
    for (int c = 0; c < kCandidates; ++c) {
      // The Rodrigues vector of B' = R0^T B R0 is R0^T P_B; conjugating the vector (rather than
      // taking the log of B') keeps the sign chosen for B near pi.
      const Eigen::Vector3d P_B = Candidates()[c].transpose() * signed_P_B;
      const Eigen::Matrix3d S = Hat(P_A + P_B);
      H_[c] += S.transpose() * S;
      g_[c] += S.transpose() * (P_B - P_A);
    }
  }

  bool Solve(Eigen::Matrix3d* R_X, std::string* why) const {
    double best_norm = std::numeric_limits<double>::infinity();
    bool any = false;
    for (int c = 0; c < kCandidates; ++c) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(H_[c]);
      if (Singular(es.eigenvalues()(0), es.eigenvalues()(2), kMinRotationEigenRatio)) continue;
      const Eigen::Vector3d Pp = H_[c].ldlt().solve(g_[c]);
      if (!Pp.allFinite() || Pp.norm() >= best_norm) continue;
      best_norm = Pp.norm();
      const double theta = 2.0 * std::atan(Pp.norm());
      const Eigen::Matrix3d R_Xp =
          Pp.norm() < kSmallAngle ? ExpSO3(2.0 * Pp)
                                  : Eigen::AngleAxisd(theta, Pp.normalized()).toRotationMatrix();
      *R_X = R_Xp * Candidates()[c].transpose();
      any = true;
    }
    if (!any) *why = "Tsai-Lenz system is singular for every pre-rotation";
    return any;
  }

 private:
  static constexpr int kCandidates = 4;
  static const Eigen::Matrix3d* Candidates() {
    static const Eigen::Matrix3d kR0[kCandidates] = {
        Eigen::Matrix3d::Identity(),
        Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix(),
        Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix(),
        Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix()};
    return kR0;
  }
  static Eigen::Vector3d ModifiedRodrigues(const Eigen::Vector3d& w) {
    const double theta = w.norm();
    if (theta < kSmallAngle) return w;  // 2 sin(theta/2) ~ theta
    return 2.0 * std::sin(0.5 * theta) / theta * w;
  }
  Eigen::Matrix3d H_[kCandidates] = {Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero(),
                                     Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero()};
  Eigen::Vector3d g_[kCandidates] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                     Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
};

/// Horaud & Dornaika 1995 (linear form): q_A q_X = q_X q_B, i.e. (L(q_A) - R(q_B)) q_X = 0;
/// q_X is the eigenvector of the smallest eigenvalue of sum (L - R)^T (L - R).
class HoraudRotation {
 public:
  void Add(const Motion& m, double sign) {
    const Matrix4d D = QuatL(QuatVec(m.A.rotation())) - QuatR(sign * QuatVec(m.B.rotation()));
    S_ += D.transpose() * D;
  }

  bool Solve(Eigen::Matrix3d* R_X, std::string* why) const {
    Eigen::SelfAdjointEigenSolver<Matrix4d> es(S_);
    if (Singular(es.eigenvalues()(1), es.eigenvalues()(3), kMinRotationEigenRatio)) {
      *why = "quaternion system has a null space of dimension > 1 (rotation about one axis)";
      return false;
    }
    *R_X = QuatToRotation(es.eigenvectors().col(0));
    return true;
  }

 private:
  Matrix4d S_ = Matrix4d::Zero();
};

/// Andreff et al. 2001 (rotation part): (I (x) R_A - R_B^T (x) I) vec(R_X) = 0, column-major vec;
/// vec(R_X) is the null vector of the stacked system, rescaled to det +1 and projected. Free of
/// sign ambiguities: one pass.
class AndreffRotation {
 public:
  void Add(const Motion& m) {
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    Matrix9d K;
    const Eigen::Matrix3d& R_A = m.A.rotation();
    const Eigen::Matrix3d R_Bt = m.B.rotation().transpose();
    for (int c = 0; c < 3; ++c) {
      for (int r = 0; r < 3; ++r) {
        K.block<3, 3>(3 * r, 3 * c) = I(r, c) * R_A - R_Bt(r, c) * I;
      }
    }
    S_ += K.transpose() * K;
  }

  bool Solve(Eigen::Matrix3d* R_X, std::string* why, double* so3_distance) const {
    Eigen::SelfAdjointEigenSolver<Matrix9d> es(S_);
    if (Singular(es.eigenvalues()(1), es.eigenvalues()(8), kMinRotationEigenRatio)) {
      *why = "Kronecker system has a null space of dimension > 1 (rotation about one axis)";
      return false;
    }
    if (!RotationFromVec9(es.eigenvectors().col(0), R_X, so3_distance)) {
      *why = "Kronecker null vector is not a rotation";
      return false;
    }
    return true;
  }

 private:
  Matrix9d S_ = Matrix9d::Zero();
};

/// Daniilidis 1999: unit dual quaternions a = (q_A, q'_A), q' = 1/2 t q. Each motion gives six
/// rows of T (6 x 8) acting on (q_X, q'_X); the solution lies in the span of the two right
/// singular vectors of the smallest singular values, fixed by |q| = 1 and q . q' = 0. Solves the
/// whole of X: Solve gives its rotation, X() the pose.
class DaniilidisPose {
 public:
  void Add(const Motion& m, double sign) {
    const Vector4d qa = QuatVec(m.A.rotation());
    const Vector4d qb = sign * QuatVec(m.B.rotation());
    auto dual = [](const Vector4d& q, const Eigen::Vector3d& t) {
      return Vector4d(0.5 * QuatL(Vector4d(0, t.x(), t.y(), t.z())) * q);
    };
    const Vector4d da = dual(qa, m.A.translation());
    const Vector4d db = dual(qb, m.B.translation());
    Eigen::Matrix<double, 6, 8> T = Eigen::Matrix<double, 6, 8>::Zero();
    const Eigen::Vector3d av = qa.tail<3>(), bv = qb.tail<3>();
    const Eigen::Vector3d dav = da.tail<3>(), dbv = db.tail<3>();
    T.block<3, 1>(0, 0) = av - bv;
    T.block<3, 3>(0, 1) = Hat(av + bv);
    T.block<3, 1>(3, 0) = dav - dbv;
    T.block<3, 3>(3, 1) = Hat(dav + dbv);
    T.block<3, 1>(3, 4) = av - bv;
    T.block<3, 3>(3, 5) = Hat(av + bv);
    S_ += T.transpose() * T;
  }

  bool Solve(Eigen::Matrix3d* R_X, std::string* why) {
    if (!SolvePose(why)) return false;
    *R_X = X_.rotation();
    return true;
  }
  const Pose& X() const { return X_; }

 private:
  bool SolvePose(std::string* why);

  Eigen::Matrix<double, 8, 8> S_ = Eigen::Matrix<double, 8, 8>::Zero();
  Pose X_;
};

bool DaniilidisPose::SolvePose(std::string* why) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 8, 8>> es(S_);
  if (Singular(es.eigenvalues()(2), es.eigenvalues()(7), kMinRotationEigenRatio)) {
    *why = "dual-quaternion system has a null space of dimension > 2 (rotation about one axis)";
    return false;
  }
  const Vector4d u1 = es.eigenvectors().col(0).head<4>(), v1 = es.eigenvectors().col(0).tail<4>();
  const Vector4d u2 = es.eigenvectors().col(1).head<4>(), v2 = es.eigenvectors().col(1).tail<4>();
  // lambda1 v_1 + lambda2 v_2 with q . q' = 0:  s^2 u1.v1 + s (u1.v2 + u2.v1) + u2.v2 = 0,
  // s = lambda1 / lambda2 (or its inverse when u1.v1 vanishes).
  const double a = u1.dot(v1), b = u1.dot(v2) + u2.dot(v1), c = u2.dot(v2);
  Vector4d q, qd;
  auto finish = [&](const Vector4d& uu1, const Vector4d& vv1, const Vector4d& uu2,
                    const Vector4d& vv2, double aa, double bb, double cc) {
    double disc = bb * bb - 4 * aa * cc;
    if (disc < 0) disc = 0;  // noise can push a double root slightly negative
    const double sq = std::sqrt(disc);
    double best = -1;
    for (double s : {(-bb + sq) / (2 * aa), (-bb - sq) / (2 * aa)}) {
      const double val = s * s * uu1.dot(uu1) + 2 * s * uu1.dot(uu2) + uu2.dot(uu2);
      if (val > best) {
        best = val;
        const double l2 = 1.0 / std::sqrt(val);
        const double l1 = s * l2;
        q = l1 * uu1 + l2 * uu2;
        qd = l1 * vv1 + l2 * vv2;
      }
    }
  };
  if (std::abs(a) > kZeroQuadraticCoefficient) {
    finish(u1, v1, u2, v2, a, b, c);
  } else if (std::abs(c) > kZeroQuadraticCoefficient) {
    finish(u2, v2, u1, v1, c, b, a);
  } else {
    // a = c = 0: q . q' = 0 forces lambda1 lambda2 b = 0; take the vector with larger |u|.
    const bool first = u1.norm() >= u2.norm();
    q = first ? u1 : u2;
    qd = first ? v1 : v2;
    const double n = q.norm();
    q /= n;
    qd /= n;
  }
  if (!q.allFinite() || !qd.allFinite()) {
    *why = "dual-quaternion constraint has no real solution";
    return false;
  }
  // t = 2 q' q^*
  const Vector4d qconj(q(0), -q(1), -q(2), -q(3));
  const Vector4d t = 2.0 * QuatL(qd) * qconj;
  X_ = Pose::FromProjected(QuatToRotation(q), t.tail<3>());  // no throw: Solve checks finiteness
  return true;
}

/// X = Pose(R_X, p_X) with p_X from the translation's normal equations.
bool FinishAxxb(const TranslationAxxb& translation, const Eigen::Matrix3d& R_X, Pose* X,
                std::string* why) {
  Eigen::Vector3d p_X;
  if (!translation.Solve(R_X, &p_X, why)) return false;
  *X = Pose::FromProjected(R_X, p_X);  // never throws: Solve checks finiteness
  return true;
}

/// AX=XB by a sign-sensitive `Rotation` (SolveWithResolvedSigns), then the translation, whose
/// normal equations are accumulated in the rotation's first pass.
template <typename Rotation, typename Sign>
bool SolveAxxb(const Motions& motions, const std::vector<PosePair>& pairs, Sign sign, Pose* X,
               std::string* why) {
  TranslationAxxb translation;
  Rotation rotation;
  Eigen::Matrix3d R_X;
  auto add_translation = [&translation](const Motion& m) { translation.Add(m); };
  if (!SolveWithResolvedSigns(motions, pairs, sign, add_translation, &rotation, &R_X, why)) {
    return false;
  }
  return FinishAxxb(translation, R_X, X, why);
}

/// Andreff's rotation and the translation in one pass.
bool Andreff(const Motions& motions, Pose* X, std::string* why, double* so3_distance) {
  TranslationAxxb translation;
  AndreffRotation rotation;
  motions.ForEach([&](const Motion& m) {
    rotation.Add(m);
    translation.Add(m);
  });
  Eigen::Matrix3d R_X;
  if (!rotation.Solve(&R_X, why, so3_distance)) return false;
  return FinishAxxb(translation, R_X, X, why);
}

bool Daniilidis(const Motions& motions, const std::vector<PosePair>& pairs, Pose* X,
                std::string* why) {
  DaniilidisPose solved;
  Eigen::Matrix3d R_X;
  auto nothing_more = [](const Motion&) {};
  if (!SolveWithResolvedSigns(motions, pairs, AlignSign, nothing_more, &solved, &R_X, why)) {
    return false;
  }
  *X = solved.X();
  return true;
}

// ---- AX=YB solvers on absolute poses -----------------------------------------------------------
// Here A = T_M1_E1, X = T_E1_E2, Y = T_M1_M2, B = T_M2_E2: A X = Y B.

/// Shah 2013: K = sum R_B (x) R_A; vec(R_X) and vec(R_Y) are its top right / left singular
/// vectors (column-major vec).
bool Shah(const std::vector<PosePair>& pairs, Pose* T_E1_E2, Pose* T_M1_M2, std::string* why,
          double* so3_distance) {
  Matrix9d K = Matrix9d::Zero();
  for (const auto& p : pairs) {
    const Eigen::Matrix3d& R_A = p.T_M1_E1.rotation();
    const Eigen::Matrix3d& R_B = p.T_M2_E2.rotation();
    for (int c = 0; c < 3; ++c) {
      for (int r = 0; r < 3; ++r) K.block<3, 3>(3 * r, 3 * c) += R_B(r, c) * R_A;
    }
  }
  // Top right singular vector of K from the eigenvectors of K^T K (cheaper than a 9x9 SVD);
  // the left one is K v / |K v|.
  Eigen::SelfAdjointEigenSolver<Matrix9d> es(K.transpose() * K);
  const auto& ev = es.eigenvalues();  // ascending: ev(8) = sigma_1^2
  if (ev(7) >= (1.0 - kRepeatedSingularValue) * ev(8)) {
    *why = "Kronecker matrix has a repeated top singular value (rotation about one axis)";
    return false;
  }
  Eigen::Matrix3d R_X, R_Y;
  Vector9d x = es.eigenvectors().col(8);
  Vector9d y = K * x;
  y.normalize();
  if (Eigen::Map<const Eigen::Matrix3d>(x.data()).determinant() < 0) {
    x = -x;
    y = -y;
  }
  if (!RotationFromVec9(x, &R_X, so3_distance) || !RotationFromVec9(y, &R_Y, so3_distance)) {
    *why = "Kronecker singular vectors are not rotations";
    return false;
  }
  return SolveTranslationAxyb(pairs, R_X, R_Y, T_E1_E2, T_M1_M2, why);
}

/// Li, Wang & Wu 2010: one linear least-squares problem in z = [vec R_X; vec R_Y; t_X; t_Y]:
///   (I (x) R_A) vec R_X - (R_B^T (x) I) vec R_Y = 0,
///   R_A t_X - t_Y - (t_B^T (x) I) vec R_Y = -t_A;
/// rotations are then projected onto SO(3) and translations re-solved with them fixed.
bool Li(const std::vector<PosePair>& pairs, Pose* T_E1_E2, Pose* T_M1_M2, std::string* why,
        double* so3_distance) {
  using Matrix24d = Eigen::Matrix<double, 24, 24>;
  using Vector24d = Eigen::Matrix<double, 24, 1>;
  Matrix24d H = Matrix24d::Zero();
  Vector24d g = Vector24d::Zero();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  for (const auto& p : pairs) {
    const Eigen::Matrix3d& R_A = p.T_M1_E1.rotation();
    const Eigen::Matrix3d R_Bt = p.T_M2_E2.rotation().transpose();
    const Eigen::Vector3d& t_A = p.T_M1_E1.translation();
    const Eigen::Vector3d& t_B = p.T_M2_E2.translation();
    Eigen::Matrix<double, 12, 24> J = Eigen::Matrix<double, 12, 24>::Zero();
    Eigen::Matrix<double, 12, 1> r = Eigen::Matrix<double, 12, 1>::Zero();
    for (int c = 0; c < 3; ++c) {
      for (int rr = 0; rr < 3; ++rr) {
        J.block<3, 3>(3 * rr, 3 * c) = I(rr, c) * R_A;
        J.block<3, 3>(3 * rr, 9 + 3 * c) = -R_Bt(rr, c) * I;
      }
      J.block<3, 3>(9, 9 + 3 * c) = -t_B(c) * I;
    }
    J.block<3, 3>(9, 18) = R_A;
    J.block<3, 3>(9, 21) = -I;
    r.tail<3>() = -t_A;
    H += J.transpose() * J;
    g += J.transpose() * r;
  }
  Eigen::SelfAdjointEigenSolver<Matrix24d> es(H);
  if (Singular(es.eigenvalues()(0), es.eigenvalues()(23), kMinJointEigenRatio)) {
    *why = "joint linear system is singular (rotation about one axis or too little rotation)";
    return false;
  }
  const Vector24d z = H.ldlt().solve(g);
  Eigen::Matrix3d R_X, R_Y;
  if (!RotationFromVec9(z.segment<9>(0), &R_X, so3_distance) ||
      !RotationFromVec9(z.segment<9>(9), &R_Y, so3_distance)) {
    *why = "linear solution is not close to a pair of rotations";
    return false;
  }
  return SolveTranslationAxyb(pairs, R_X, R_Y, T_E1_E2, T_M1_M2, why);
}

/// Closure residual of one sample for X = T_M1_M2, Y = T_E1_E2: [translation; rotation vector] of
/// inverse(T_M1_E1 Y) (X T_M2_E2), translation scaled by 1 / kRefineLength.
constexpr double kRefineLength = 1.0;  // [m]: 1 rad of rotation weighs like 1 m of translation
Vector6d ClosureResidual(const PosePair& p, const Pose& X, const Pose& Y) {
  const Pose E = (p.T_M1_E1 * Y).inverse() * (X * p.T_M2_E2);
  Vector6d r;
  r.head<3>() = E.translation() / kRefineLength;
  r.tail<3>() = LogSO3(E.rotation());
  return r;
}

/// Half the sum of squared closure residuals (the cost kRefined minimises).
double ClosureCost(const std::vector<PosePair>& pairs, const Pose& X, const Pose& Y) {
  double sum = 0;
  for (const auto& p : pairs) sum += ClosureResidual(p, X, Y).squaredNorm();
  return 0.5 * sum;
}

/// Levenberg-Marquardt on SE(3) x SE(3) with right perturbations X Exp(dx), Y Exp(dy); the
/// Jacobian is taken by central differences (12 parameters, cheap).
LevenbergMarquardtReport Refine(const std::vector<PosePair>& pairs, const SolveOptions& options,
                                Pose* X, Pose* Y) {
  // Central-difference step [m, rad]: truncation error ~kStep^2, round-off ~1e-16 / kStep; both
  // about 1e-9 relative or better at 1e-7.
  constexpr double kStep = 1e-7;
  using XY = std::pair<Pose, Pose>;
  const int n = static_cast<int>(pairs.size());
  auto residual = [&](const XY& xy) {
    Eigen::VectorXd r(6 * n);
    for (int i = 0; i < n; ++i) r.segment<6>(6 * i) = ClosureResidual(pairs[i], xy.first, xy.second);
    return r;
  };
  auto jacobian = [&](const XY& xy) {
    const Pose &x = xy.first, &y = xy.second;
    Eigen::MatrixXd J(6 * n, 12);
    for (int k = 0; k < 12; ++k) {
      Vector6d d = Vector6d::Zero();
      d(k % 6) = kStep;
      const Pose Xp = k < 6 ? x * ExpSE3(d) : x, Xm = k < 6 ? x * ExpSE3(-d) : x;
      const Pose Yp = k >= 6 ? y * ExpSE3(d) : y, Ym = k >= 6 ? y * ExpSE3(-d) : y;
      J.col(k) = (residual({Xp, Yp}) - residual({Xm, Ym})) / (2 * kStep);
    }
    return J;
  };
  auto plus = [](const XY& xy, const Eigen::Matrix<double, 12, 1>& step) {
    return XY{xy.first * ExpSE3(step.head<6>()), xy.second * ExpSE3(step.tail<6>())};
  };
  XY xy{*X, *Y};
  const LevenbergMarquardtReport report =
      LevenbergMarquardt<12>(residual, jacobian, plus, options, &xy);
  *X = xy.first;
  *Y = xy.second;
  return report;
}

using NamedPose = std::pair<const char*, const Pose*>;

bool AllFinite(const Pose& T) { return T.rotation().allFinite() && T.translation().allFinite(); }

}  // namespace

const std::vector<Method>& AllMethods() {
  static const std::vector<Method> kAll = {
      Method::kParkMartin, Method::kParkMartinPairs, Method::kTsaiLenz, Method::kHoraud,
      Method::kAndreff,    Method::kDaniilidis,      Method::kShah,     Method::kLi,
      Method::kRefined};
  return kAll;
}

std::string MethodName(Method m) {
  switch (m) {
    case Method::kParkMartin: return "park-martin";
    case Method::kParkMartinPairs: return "park-martin-pairs";
    case Method::kTsaiLenz: return "tsai-lenz";
    case Method::kHoraud: return "horaud";
    case Method::kAndreff: return "andreff";
    case Method::kDaniilidis: return "daniilidis";
    case Method::kShah: return "shah";
    case Method::kLi: return "li";
    case Method::kRefined: return "refined";
  }
  return "unknown";
}

bool ParseMethod(const std::string& name, Method* m) {
  for (Method candidate : AllMethods()) {
    if (MethodName(candidate) == name) {
      *m = candidate;
      return true;
    }
  }
  return false;
}

std::string MethodNames() {
  std::string names;
  for (Method m : AllMethods()) names += (names.empty() ? "" : ", ") + MethodName(m);
  return names;
}

Method MethodFromName(const std::string& name, const std::string& source) {
  Method method;
  if (!ParseMethod(name, &method)) {
    throw InputError(source, 0, "", "unknown method '" + name + "' (one of " + MethodNames() + ")");
  }
  return method;
}

Method DefaultMethod() { return Method::kRefined; }

std::string StatusName(SolveStatus s) {
  switch (s) {
    case SolveStatus::kOk: return "ok";
    case SolveStatus::kDegenerate: return "degenerate";
    case SolveStatus::kNotConverged: return "not-converged";
  }
  return "unknown";
}

Residuals ComputeResiduals(const std::vector<PosePair>& pairs, const Pose& T_M1_M2,
                           const Pose& T_E1_E2) {
  Residuals res;
  double sum_r2 = 0, sum_t2 = 0;
  for (const auto& p : pairs) {
    const Pose E = (p.T_M1_E1 * T_E1_E2).inverse() * (T_M1_M2 * p.T_M2_E2);
    SampleResidual s{RotationAngle(E.rotation()) * 180.0 / M_PI, E.translation().norm() * 1e3};
    res.samples.push_back(s);
    sum_r2 += s.rotation_deg * s.rotation_deg;
    sum_t2 += s.translation_mm * s.translation_mm;
    res.rotation_max_deg = std::max(res.rotation_max_deg, s.rotation_deg);
    res.translation_max_mm = std::max(res.translation_max_mm, s.translation_mm);
  }
  if (!pairs.empty()) {
    res.rotation_rms_deg = std::sqrt(sum_r2 / pairs.size());
    res.translation_rms_mm = std::sqrt(sum_t2 / pairs.size());
  }
  return res;
}

std::string ImplausibleSolutionReason(const Pose& T_M1_M2, const Pose& T_E1_E2,
                                      const Residuals& residuals, const SolveOptions& options) {
  std::ostringstream why;
  const NamedPose solution[] = {{"T_M1_M2", &T_M1_M2}, {"T_E1_E2", &T_E1_E2}};
  for (const auto& [name, T] : solution) {
    if (!AllFinite(*T)) {
      why << "solution is not finite: " << name << " has a NaN or infinite entry";
      return why.str();
    }
    if (T->translation().stableNorm() > options.max_translation_m) {
      why << "solution is implausible: " << name << " translates " << T->translation().stableNorm()
          << " m (more than " << options.max_translation_m << " m)";
      return why.str();
    }
  }
  for (double r : {residuals.rotation_rms_deg, residuals.rotation_max_deg,
                   residuals.translation_rms_mm, residuals.translation_max_mm}) {
    if (!std::isfinite(r)) {
      why << "solution is not finite: its closure residuals overflow (rms "
          << residuals.rotation_rms_deg << " deg, " << residuals.translation_rms_mm << " mm)";
      return why.str();
    }
  }
  return "";
}

std::string DegeneracyReason(const std::vector<PosePair>& pairs, const SolveOptions& options) {
  std::ostringstream why;
  for (size_t n = 0; n < pairs.size(); ++n) {
    const NamedPose sample[] = {{"T_M1_E1", &pairs[n].T_M1_E1}, {"T_M2_E2", &pairs[n].T_M2_E2}};
    for (const auto& [name, T] : sample) {
      if (!AllFinite(*T)) {
        const Eigen::Vector3d& t = T->translation();
        why << "sample " << n << " (counting from 0): " << name
            << " has a NaN or infinite coordinate (translation " << t.x() << ", " << t.y() << ", "
            << t.z() << "; rotation " << (T->rotation().allFinite() ? "finite" : "not finite")
            << ")";
        return why.str();
      }
    }
  }
  if (static_cast<int>(pairs.size()) < options.min_samples) {
    why << "too few samples: " << pairs.size() << " given, at least " << options.min_samples
        << " with rotations about different axes are needed";
    return why.str();
  }
  // Angle-weighted scatter of the rotation axes of robot 1's flange motions relative to sample 0
  // (sign-free: alpha alpha^T). If these are all about one axis, so is every motion between any
  // two samples, so the N-1 motions from sample 0 decide degeneracy for all methods.
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  double max_angle = 0;
  Motions(pairs, /*all_pairs=*/false).ForEach([&](const Motion& m) {
    S += m.alpha * m.alpha.transpose();
    max_angle = std::max(max_angle, m.alpha.norm());
  });
  if (max_angle < options.min_rotation_rad) {
    why << "too little rotation: the largest rotation between samples is "
        << max_angle * 180.0 / M_PI << " deg (need at least "
        << options.min_rotation_rad * 180.0 / M_PI
        << " deg); rotate the coupled flanges about several axes";
    return why.str();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S);
  const Eigen::Vector3d ev = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();  // ascending
  if (ev(1) < options.min_axis_spread * ev(2)) {
    const Eigen::Vector3d axis = es.eigenvectors().col(2);
    why << "all rotations are about one axis (" << axis.x() << ", " << axis.y() << ", "
        << axis.z() << " in robot 1's base frame; spread " << ev(1) / ev(2)
        << "): T_M1_M2 is unobservable along it; rotate about more than one axis";
    return why.str();
  }
  if (ev(0) < options.min_axis_spread * ev(2)) {
    const Eigen::Vector3d normal = es.eigenvectors().col(0);
    why << "rotation axes span only a plane (normal " << normal.x() << ", " << normal.y() << ", "
        << normal.z() << "; spread " << ev(0) / ev(2)
        << "); rotate about a third, out-of-plane axis as well";
    return why.str();
  }
  return "";
}

std::string TerminationName(Termination t) {
  switch (t) {
    case Termination::kNotSolved: return "not-solved";
    case Termination::kDegenerate: return "degenerate";
    case Termination::kClosedForm: return "closed-form";
    case Termination::kConverged: return "converged";
    case Termination::kNoProgress: return "no-progress";
    case Termination::kMaxIterations: return "max-iterations";
  }
  return "unknown";
}

std::string SolveSummary::BriefReport() const {
  // Ceres: "Ceres Solver Report: Iterations: 5, Initial cost: 1.2e+01, Final cost: 3.4e-10,
  // Termination: CONVERGENCE".
  std::ostringstream out;
  out << MethodName(method) << ": " << TerminationName(termination);
  if (termination == Termination::kNotSolved || termination == Termination::kDegenerate) {
    out << " (" << termination_message << ")";
  } else {
    char buf[256];
    std::snprintf(buf, sizeof buf, ", iterations %d, initial cost %.6e, final cost %.6e",
                  iterations, initial_cost, final_cost);
    out << buf;
    if (gradient_max_norm >= 0) {
      std::snprintf(buf, sizeof buf, ", gradient %.3e", gradient_max_norm);
      out << buf;
    }
    if (so3_projection_distance > 0) {
      std::snprintf(buf, sizeof buf, ", SO(3) projection %.3e", so3_projection_distance);
      out << buf;
    }
    if (termination != Termination::kClosedForm) out << " (" << termination_message << ")";
  }
  char time[64];
  std::snprintf(time, sizeof time, ", %.3f s", wall_time_s);
  out << time;
  return out.str();
}

namespace {

/// Solve without the clock.
SolveResult SolveUntimed(const std::vector<PosePair>& pairs, Method method,
                         const SolveOptions& options) {
  SolveResult result;
  result.method = method;
  SolveSummary& summary = result.summary;
  summary.method = method;
  auto degenerate = [&](const std::string& message, const std::string& termination_message) {
    result.status = SolveStatus::kDegenerate;
    result.message = message;
    summary.termination = Termination::kDegenerate;
    summary.termination_message = termination_message;
    summary.initial_cost = summary.final_cost = summary.gradient_max_norm = -1;
    return result;
  };
  const std::string reason = DegeneracyReason(pairs, options);
  if (!reason.empty()) return degenerate(reason, "data rejected: " + reason);
  summary.termination = Termination::kClosedForm;
  summary.termination_message = "closed form";
  std::string why;
  bool ok = false;
  Pose X, Y;  // X = T_M1_M2, Y = T_E1_E2
  double* so3 = &summary.so3_projection_distance;
  switch (method) {
    case Method::kParkMartin:
    case Method::kParkMartinPairs:
    case Method::kTsaiLenz:
    case Method::kHoraud:
    case Method::kAndreff:
    case Method::kDaniilidis: {
      const Motions motions(pairs, /*all_pairs=*/method != Method::kParkMartin);
      result.motions_used = motions.size();
      if (method == Method::kDaniilidis) ok = Daniilidis(motions, pairs, &X, &why);
      else if (method == Method::kAndreff) ok = Andreff(motions, &X, &why, so3);
      else if (method == Method::kTsaiLenz) {
        ok = SolveAxxb<TsaiLenzRotation>(motions, pairs, RotationVectorSign, &X, &why);
      } else if (method == Method::kHoraud) {
        ok = SolveAxxb<HoraudRotation>(motions, pairs, AlignSign, &X, &why);
      } else {
        ok = SolveAxxb<ParkMartinRotation>(motions, pairs, RotationVectorSign, &X, &why);
      }
      if (ok) Y = RecoverY(pairs, X);
      break;
    }
    case Method::kShah:
      result.motions_used = static_cast<int>(pairs.size());
      ok = Shah(pairs, &Y, &X, &why, so3);
      break;
    case Method::kLi:
      result.motions_used = static_cast<int>(pairs.size());
      ok = Li(pairs, &Y, &X, &why, so3);
      break;
    case Method::kRefined: {
      result.motions_used = static_cast<int>(pairs.size());
      ok = Shah(pairs, &Y, &X, &why, so3);
      if (!ok) break;
      const LevenbergMarquardtReport lm = Refine(pairs, options, &X, &Y);
      summary.termination = lm.termination;
      summary.termination_message = lm.message;
      summary.iterations = lm.iterations;
      summary.initial_cost = lm.initial_cost;
      summary.final_cost = lm.final_cost;
      summary.gradient_max_norm = lm.gradient_max_norm;
      if (lm.termination == Termination::kDegenerate) {
        ok = false;
        why = lm.message;
        break;
      }
      if (lm.termination == Termination::kMaxIterations ||
          lm.termination == Termination::kNoProgress) {
        result.status = SolveStatus::kNotConverged;
        result.message =
            lm.termination == Termination::kMaxIterations
                ? "Levenberg-Marquardt did not converge in " +
                      std::to_string(options.max_iterations) + " iterations"
                : "Levenberg-Marquardt made no progress in iteration " +
                      std::to_string(lm.iterations) + ": " + lm.message;
        result.T_M1_M2 = X;
        result.T_E1_E2 = Y;
        result.residuals = ComputeResiduals(pairs, X, Y);
        return result;
      }
      why = "converged in " + std::to_string(lm.iterations) + " Levenberg-Marquardt iterations";
      break;
    }
  }
  if (!ok) {
    const std::string message = MethodName(method) + ": " + why;
    return degenerate(message, message);
  }
  // The one check every method's answer passes before it is reported ok.
  Residuals residuals = ComputeResiduals(pairs, X, Y);
  const std::string implausible = ImplausibleSolutionReason(X, Y, residuals, options);
  if (!implausible.empty()) {
    const std::string message = MethodName(method) + ": " + implausible;
    return degenerate(message, message);
  }
  if (method != Method::kRefined) summary.initial_cost = summary.final_cost = ClosureCost(pairs, X, Y);
  result.status = SolveStatus::kOk;
  result.message = MethodName(method) + ": ok" + (why.empty() ? "" : " (" + why + ")");
  result.T_M1_M2 = X;
  result.T_E1_E2 = Y;
  result.residuals = std::move(residuals);
  return result;
}

}  // namespace

SolveResult Solve(const std::vector<PosePair>& pairs, Method method, const SolveOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  SolveResult result = SolveUntimed(pairs, method, options);
  result.summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace kinecal
