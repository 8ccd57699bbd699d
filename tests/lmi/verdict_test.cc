// Tests of the solver-independent verdicts (lpv/lmi/verdict.h): the strict
// eigenvalue check of candidate points, the check of theorem-of-alternatives
// certificates, and Verify() on hand-built data and on CSDP's results.
//
// Tolerances. Quantities computed from exactly representable data by a few
// flops (2x2 eigenvalues, inner products of dyadic numbers) are compared to
// their closed forms to 1e-12: a few hundred ulps of the O(1) values, far
// below the O(0.1) differences a wrong formula gives. Exact zeros (the
// eigenvalues of an exactly zero matrix, a residual of exactly cancelling
// dyadic numbers) are compared exactly. Comparisons with CSDP's output use
// 1e-6 relative (CSDP stops at 1e-8 relative accuracy; see
// csdp_solver_test.cc).
#include "lpv/lmi/verdict.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "lpv/core/error.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/lmi_problem.h"
#include "lpv/lmi/lmi_solver.h"
#include "tests/support/input_error_of.h"

namespace lpv {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing_support::InputErrorOf;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();

MatrixXd Mat2(double a, double b, double c, double d) {
  MatrixXd M(2, 2);
  M << a, b, c, d;
  return M;
}

MatrixXd Identity2() { return MatrixXd::Identity(2, 2); }

/// Writes the symmetric matrix P into x at the scalars of variable v (the
/// upper triangle row by row, see lmi_problem.h) and checks the round trip.
void SetSymmetric(const LmiProblem& problem, VariableId v, const MatrixXd& P, VectorXd* x) {
  const DecisionVariable& d = problem.variable(v);
  int k = d.offset;
  for (int i = 0; i < d.rows; ++i) {
    for (int j = i; j < d.cols; ++j) (*x)(k++) = P(i, j);
  }
  EXPECT_EQ(problem.VariableValue(v, *x), P);
}

void SetScalar(const LmiProblem& problem, VariableId v, double value, VectorXd* x) {
  (*x)(problem.variable(v).offset) = value;
}

/// e_i e_i' (2x2).
MatrixXd UnitOuter(int i) {
  MatrixXd Z = MatrixXd::Zero(2, 2);
  Z(i, i) = 1.0;
  return Z;
}

// ---------------------------------------------------------------------------
// Feasibility check
// ---------------------------------------------------------------------------

// A = [[0, 1], [-2, -3]] (eigenvalues -1, -2) has the Lyapunov solution
// P_L = [[5/4, 1/4], [1/4, 1/4]] of A'P + PA = -I (all dyadic: exact).
// lambda(P_L) = (3/2 -+ sqrt(5/4)) / 2.
MatrixXd StableA() { return Mat2(0, 1, -2, -3); }
MatrixXd LyapunovPL() { return Mat2(1.25, 0.25, 0.25, 0.25); }

/// LMIs "decay": -(A'P + PA) >= 1 I and "P_pos": P >= 0.1 I.
struct DecayProblem {
  LmiProblem problem;
  VariableId P;
};

DecayProblem MakeDecayProblem() {
  DecayProblem dp;
  dp.P = dp.problem.AddSymmetric("P", 2);
  const LmiExpression P = dp.problem.Var(dp.P);
  const MatrixXd A = StableA();
  const MatrixXd At = A.transpose();
  dp.problem.AddLmi("decay", -(At * P + P * A), 1.0);
  dp.problem.AddLmi("P_pos", P, 0.1);
  return dp;
}

TEST(VerdictTest, Names) {
  EXPECT_STREQ(VerdictName(Verdict::kFeasible), "feasible");
  EXPECT_STREQ(VerdictName(Verdict::kInfeasible), "infeasible");
  EXPECT_STREQ(VerdictName(Verdict::kUnknown), "unknown");
}

// At P = 2 P_L: -(A'P + PA) = 2 I, slack 2 - 1 = 1; P_pos has slack
// 2 lambda_min(P_L) - 0.1 = 3/2 - sqrt(5/4) - 0.1 = 0.2820, the worst.
TEST(VerdictTest, LyapunovSolutionIsStrictlyFeasible) {
  const MatrixXd A = StableA();
  const MatrixXd PL = LyapunovPL();
  ASSERT_EQ(A.transpose() * PL + PL * A, -Identity2());  // exact in binary
  DecayProblem dp = MakeDecayProblem();
  VectorXd x(3);
  SetSymmetric(dp.problem, dp.P, 2.0 * PL, &x);
  const FeasibilityCheck check = CheckFeasible(dp.problem, x);
  EXPECT_TRUE(check.passed) << check.reason;
  EXPECT_EQ(check.reason, "");
  ASSERT_EQ(check.lmis.size(), 2u);
  EXPECT_EQ(check.lmis[0].name, "decay");
  EXPECT_EQ(check.lmis[0].size, 2);
  EXPECT_NEAR(check.lmis[0].slack, 1.0, 1e-12);
  const double p_slack = 1.5 - std::sqrt(1.25) - 0.1;
  EXPECT_NEAR(check.lmis[1].slack, p_slack, 1e-12);
  EXPECT_TRUE(check.lmis[0].passed);
  EXPECT_TRUE(check.lmis[1].passed);
  EXPECT_TRUE(check.lmis[0].cholesky_ok);
  EXPECT_TRUE(check.lmis[1].cholesky_ok);
  // "decay": F = 2 I exactly, Jacobi-scaled to H = I; delta = 10 * 2 * eps
  // ||H||_2 (the eigensolver) plus gamma ||Delta |F|_mag Delta||_F (the
  // rounding of F(x) = -(A'P + PA), here from |A'||P| + |P||A|, which exceeds
  // |F|): at least the eigensolver's 20 eps, and of the order of 1e-14.
  EXPECT_EQ(check.lmis[0].scaled_slack, 1.0);
  EXPECT_GT(check.lmis[0].rounding_allowance, 10 * 2 * kEps);
  EXPECT_LT(check.lmis[0].rounding_allowance, 1e-13);
  EXPECT_EQ(check.worst_lmi, 1);
  EXPECT_EQ(check.worst_slack, check.lmis[1].slack);
  EXPECT_TRUE(check.equalities_passed);  // no equalities: vacuous
  EXPECT_EQ(check.equality_residual, 0.0);

  LmiSolution sol;
  sol.x = x;
  const VerdictReport report = Verify(dp.problem, sol);
  EXPECT_EQ(report.verdict, Verdict::kFeasible);
  EXPECT_EQ(report.summary, "feasible: worst LMI slack 2.8e-01 (lmi 'P_pos')");
}

// P = 2 P_L + 10 I: -(A'P + PA) = 2 I - 10 (A + A'); -(A + A') =
// [[0, 1], [1, 6]] has lambda_min = 3 - sqrt(10), so the decay slack is
// 2 + 10 (3 - sqrt(10)) - 1 = -0.623 (violated); P_pos only improves.
TEST(VerdictTest, PerturbedPointFailsAtTheViolatedLmi) {
  DecayProblem dp = MakeDecayProblem();
  VectorXd x(3);
  SetSymmetric(dp.problem, dp.P, 2.0 * LyapunovPL() + 10.0 * Identity2(), &x);
  const FeasibilityCheck check = CheckFeasible(dp.problem, x);
  EXPECT_FALSE(check.passed);
  EXPECT_FALSE(check.lmis[0].passed);
  EXPECT_FALSE(check.lmis[0].cholesky_ok);
  EXPECT_TRUE(check.lmis[1].passed);
  EXPECT_EQ(check.worst_lmi, 0);
  EXPECT_NEAR(check.worst_slack, 1.0 + 10.0 * (3.0 - std::sqrt(10.0)), 1e-12);
  EXPECT_THAT(check.reason, HasSubstr("lmi 'decay'"));
  EXPECT_THAT(check.reason, HasSubstr("1 of 2 LMIs fail"));
}

// P >= I at P = I: F - m I is exactly the zero matrix (slack exactly 0),
// whether the bound is in the expression (P - I, margin 0) or in the margin
// (P, margin 1). A point on the boundary is not strictly feasible.
TEST(VerdictTest, BoundaryPointDoesNotPass) {
  LmiProblem problem;
  const VariableId pv = problem.AddSymmetric("P", 2);
  const LmiExpression P = problem.Var(pv);
  problem.AddLmi("P_minus_I", P - LmiExpression::Constant(Identity2()));
  problem.AddLmi("P_margin_1", P, 1.0);
  VectorXd x(3);
  SetSymmetric(problem, pv, Identity2(), &x);
  const FeasibilityCheck check = CheckFeasible(problem, x);
  EXPECT_FALSE(check.passed);
  for (const LmiFeasibility& lmi : check.lmis) {
    EXPECT_EQ(lmi.slack, 0.0) << lmi.name;
    EXPECT_FALSE(lmi.cholesky_ok) << lmi.name;
    EXPECT_FALSE(lmi.passed) << lmi.name;
  }
  EXPECT_EQ(check.worst_slack, 0.0);
}

// With margin 1, S = P - I. P = (1 + 8 eps) I has the exact, positive slack
// 8 eps, but the rounding of forming S is bounded by gamma (|P| + 1) ~ 2
// gamma per diagonal entry, gamma = gamma_8 ~ 8 eps here: scaled to a unit
// diagonal, that bound (~ 2 sqrt(2)) exceeds lambda_min(H) = 1, so it does
// not pass; P = (1 + 1e-12) I does (the bound is then ~ 5e-3).
TEST(VerdictTest, SlackMustExceedTheRoundingAllowance) {
  LmiProblem problem;
  const VariableId pv = problem.AddSymmetric("P", 2);
  problem.AddLmi("P_ge_I", problem.Var(pv), 1.0);
  VectorXd x(3);
  SetSymmetric(problem, pv, (1.0 + 8.0 * kEps) * Identity2(), &x);
  FeasibilityCheck check = CheckFeasible(problem, x);
  EXPECT_EQ(check.lmis[0].slack, 8.0 * kEps);
  EXPECT_GT(check.lmis[0].rounding_allowance, check.lmis[0].scaled_slack);
  EXPECT_FALSE(check.passed);

  SetSymmetric(problem, pv, (1.0 + 1e-12) * Identity2(), &x);
  check = CheckFeasible(problem, x);
  // The slack is 1e-12 up to the rounding of 1 + 1e-12 (relative 1e-4).
  EXPECT_NEAR(check.lmis[0].slack, 1e-12, 1e-16);
  EXPECT_TRUE(check.passed) << check.reason;
}

// P >= m I at P = diag(2, 3/4): slack = 3/4 - m (exact for these dyadics).
TEST(VerdictTest, MarginIsSubtracted) {
  for (const auto& [margin, passes] :
       std::vector<std::pair<double, bool>>{{0.0, true}, {0.5, true}, {0.8, false}}) {
    LmiProblem problem;
    const VariableId pv = problem.AddSymmetric("P", 2);
    problem.AddLmi("P_ge_mI", problem.Var(pv), margin);
    VectorXd x(3);
    SetSymmetric(problem, pv, Mat2(2.0, 0.0, 0.0, 0.75), &x);
    const FeasibilityCheck check = CheckFeasible(problem, x);
    EXPECT_NEAR(check.lmis[0].slack, 0.75 - margin, 1e-15) << margin;
    EXPECT_EQ(check.passed, passes) << margin;
  }
}

// Equality t - s = 0 (b = 0, |A|_inf = 2): the allowance is
// 1e-9 * max(1, 2 |x|_inf). At t, s ~ 1e6 it is 2e-3: a residual of 1e-3
// passes and one of 1e-2 fails; at t, s ~ 1 the same 1e-3 fails (2e-9).
TEST(VerdictTest, EqualityToleranceIsScaled) {
  LmiProblem problem;
  const VariableId tv = problem.AddScalar("t");
  const VariableId sv = problem.AddScalar("s");
  problem.AddLmi("t_pos", problem.Var(tv));
  problem.AddEquality("t_eq_s", problem.Var(tv) - problem.Var(sv));
  VectorXd x(2);
  const auto check_at = [&](double t, double s) {
    SetScalar(problem, tv, t, &x);
    SetScalar(problem, sv, s, &x);
    return CheckFeasible(problem, x);
  };
  FeasibilityCheck check = check_at(1e6, 1e6);
  EXPECT_TRUE(check.passed) << check.reason;
  EXPECT_EQ(check.equality_residual, 0.0);

  check = check_at(1e6 + 1e-3, 1e6);
  EXPECT_NEAR(check.equality_residual, 1e-3, 1e-9);  // rounding of 1e6 + 1e-3: 1e-10
  EXPECT_NEAR(check.equality_allowance, 1e-9 * 2.0 * (1e6 + 1e-3), 1e-15);
  EXPECT_TRUE(check.passed) << check.reason;

  check = check_at(1e6 + 1e-2, 1e6);
  EXPECT_FALSE(check.equalities_passed);
  EXPECT_FALSE(check.passed);
  EXPECT_THAT(check.reason, HasSubstr("equality residual"));

  check = check_at(1.0 + 1e-3, 1.0);
  EXPECT_NEAR(check.equality_allowance, 1e-9 * 2.0 * (1.0 + 1e-3), 1e-20);
  EXPECT_FALSE(check.passed);
  EXPECT_TRUE(check.lmis[0].passed);  // only the equality fails

  VerdictOptions loose;
  loose.equality_tolerance = 1e-3;  // allowance 2e-3 at |x| ~ 1
  EXPECT_TRUE(CheckFeasible(problem, x, loose).passed);
}

// NaN in x is a numerical outcome (a failed check), not an input error.
TEST(VerdictTest, NanInXFailsWithoutThrowing) {
  DecayProblem dp = MakeDecayProblem();
  VectorXd x = VectorXd::Constant(3, std::nan(""));
  const FeasibilityCheck check = CheckFeasible(dp.problem, x);
  EXPECT_FALSE(check.passed);
  EXPECT_EQ(check.worst_slack, -kInf);
  LmiSolution sol;
  sol.x = x;
  EXPECT_EQ(Verify(dp.problem, sol).verdict, Verdict::kUnknown);
}

// ---------------------------------------------------------------------------
// Infeasibility certificates, hand-built
// ---------------------------------------------------------------------------

// A = [[1/2, 1], [0, -1]] is unstable (eigenvalue 1/2, right eigenvector
// w = e1). LMIs: F_0(P) = P - I >= 0 and F_1(P) = -(A'P + PA) >= 0.
//
// Certificate. <Z_0, P - I> + <Z_1, -(A'P + PA)> = <Z_0 - (A Z_1 + Z_1 A'), P>
// - tr Z_0 (using <Z, A'P + PA> = <AZ + ZA', P>). Orthogonality (r = 0 for
// every P) needs Z_0 = A Z_1 + Z_1 A'; with Z_1 = w w', A w = w/2:
// A Z_1 + Z_1 A' = w w', so Z_0 = Z_1 = e1 e1' >= 0, and c = -tr Z_0 = -1.
// After the normalisation sum tr Z = 1: Z_i = e1 e1' / 2, c = -1/2, r = 0
// exactly (all entries dyadic). In words: P >= I gives P_00 >= 1 while the
// (0,0) entry of the Lyapunov LMI reads -P_00 >= 0.
struct UnstableProblem {
  LmiProblem problem;
  VariableId P;
};

MatrixXd UnstableA() { return Mat2(0.5, 1, 0, -1); }

UnstableProblem MakeUnstableProblem() {
  UnstableProblem up;
  up.P = up.problem.AddSymmetric("P", 2);
  const LmiExpression P = up.problem.Var(up.P);
  const MatrixXd A = UnstableA();
  const MatrixXd At = A.transpose();
  up.problem.AddLmi("P_ge_I", P - LmiExpression::Constant(Identity2()));
  up.problem.AddLmi("lyapunov", -(At * P + P * A));
  return up;
}

TEST(VerdictTest, HandBuiltCertificatePasses) {
  const MatrixXd A = UnstableA();
  ASSERT_EQ(A * UnitOuter(0) + UnitOuter(0) * A.transpose(), UnitOuter(0));  // the derivation
  UnstableProblem up = MakeUnstableProblem();
  // Scaled by 3: the normalisation must remove the scale.
  const CertificateCheck cert =
      CheckInfeasibilityCertificate(up.problem, {3.0 * UnitOuter(0), 3.0 * UnitOuter(0)});
  EXPECT_TRUE(cert.passed) << cert.reason;
  EXPECT_EQ(cert.reason, "");
  EXPECT_EQ(cert.trace, 6.0);
  EXPECT_NEAR(cert.constant, -0.5, 1e-15);
  EXPECT_EQ(cert.residual_norm, 0.0);
  // r is exactly 0 here, but the radius allows for the rounding bound of r
  // (a few eps on these O(1) products): finite, and far beyond any size.
  EXPECT_GT(cert.residual_allowance, 0.0);
  EXPECT_LT(cert.residual_allowance, 1e-14);
  EXPECT_NEAR(cert.certified_radius, 0.5 / cert.residual_allowance, 1e-3 * cert.certified_radius);
  EXPECT_GT(cert.certified_radius, 1e14);
  EXPECT_EQ(cert.psd_violation, 0.0);
  EXPECT_LT(cert.rounding_allowance, 1e-10);
  EXPECT_GT(cert.rounding_allowance, 0.0);
  EXPECT_EQ(cert.equality_multipliers.size(), 0);

  LmiSolution sol;
  sol.lmi_duals = {UnitOuter(0), UnitOuter(0)};
  const VerdictReport report = Verify(up.problem, sol);
  EXPECT_EQ(report.verdict, Verdict::kInfeasible);
  EXPECT_FALSE(report.feasibility_checked);  // no x
  EXPECT_THAT(report.summary,
              StartsWith("infeasible: certificate c = -5.0e-01, excludes every x with ||x|| < "));
  EXPECT_THAT(report.summary, HasSubstr("(r = 0 up to its rounding "));
}

// Z_0 = e1 e1', Z_1 = e2 e2' (normalised: / 2). Z_0 - (A Z_1 + Z_1 A') =
// [[1/2, -1/2], [-1/2, 1]], so with x = (P00, P01, P11) (P01 multiplies
// E01 + E10): r = (1/2, -1, 1), ||r|| = 3/2, c = -tr Z_0 = -1/2 and
// rho = 1/3. It proves only that no feasible x has ||x|| < 1/3 (true: P >= I
// gives ||x|| >= sqrt(2)), which is below the default 1e6.
TEST(VerdictTest, CertificateViolatingOrthogonalityFails) {
  UnstableProblem up = MakeUnstableProblem();
  const std::vector<MatrixXd> Z = {UnitOuter(0), UnitOuter(1)};
  const CertificateCheck cert = CheckInfeasibilityCertificate(up.problem, Z);
  EXPECT_FALSE(cert.passed);
  EXPECT_NEAR(cert.constant, -0.5, 1e-15);
  ASSERT_EQ(cert.residual.size(), 3);
  EXPECT_NEAR(cert.residual(0), 0.5, 1e-15);
  EXPECT_NEAR(cert.residual(1), -1.0, 1e-15);
  EXPECT_NEAR(cert.residual(2), 1.0, 1e-15);
  EXPECT_NEAR(cert.residual_norm, 1.5, 1e-15);
  EXPECT_NEAR(cert.certified_radius, 1.0 / 3.0, 1e-15);
  EXPECT_THAT(cert.reason, HasSubstr("certified radius"));

  // The radius threshold is the only thing that rejected it.
  VerdictOptions options;
  options.min_certified_radius = 0.3;
  EXPECT_TRUE(CheckInfeasibilityCertificate(up.problem, Z, options).passed);

  LmiSolution sol;
  sol.lmi_duals = Z;
  const VerdictReport report = Verify(up.problem, sol);
  EXPECT_EQ(report.verdict, Verdict::kUnknown);
  EXPECT_THAT(report.summary, StartsWith("unknown: "));
  EXPECT_THAT(report.summary, HasSubstr("certified radius"));
}

// Z_0 = diag(1, -1/2), Z_1 = e1 e1': the projection drops the -1/2 and
// leaves the certificate of HandBuiltCertificatePasses (without it, the
// entry -1/2 would give r_P11 = -1/2 / tr and a finite radius of ~1).
TEST(VerdictTest, NonPsdCertificateIsProjected) {
  UnstableProblem up = MakeUnstableProblem();
  const CertificateCheck cert =
      CheckInfeasibilityCertificate(up.problem, {Mat2(1.0, 0.0, 0.0, -0.5), UnitOuter(0)});
  EXPECT_TRUE(cert.passed) << cert.reason;
  EXPECT_EQ(cert.psd_violation, 0.5);  // -(-1/2) / 1
  EXPECT_EQ(cert.trace, 2.0);
  EXPECT_NEAR(cert.constant, -0.5, 1e-15);
  EXPECT_EQ(cert.residual_norm, 0.0);
}

TEST(VerdictTest, ZeroCertificateFails) {
  UnstableProblem up = MakeUnstableProblem();
  const MatrixXd zero = MatrixXd::Zero(2, 2);
  CertificateCheck cert = CheckInfeasibilityCertificate(up.problem, {zero, zero});
  EXPECT_FALSE(cert.passed);
  EXPECT_THAT(cert.reason, HasSubstr("all Z zero"));
  EXPECT_EQ(cert.trace, 0.0);
  // Negative definite matrices project to zero as well.
  cert = CheckInfeasibilityCertificate(up.problem, {-Identity2(), -Identity2()});
  EXPECT_FALSE(cert.passed);
  EXPECT_THAT(cert.reason, HasSubstr("all Z zero"));
  EXPECT_EQ(cert.psd_violation, 1.0);
}

// The LMIs of UnstableProblem with a scalar t added to the Lyapunov LMI,
// F_1 = -(A'P + PA) + t I, and (optionally) t fixed by t - 1/2 = 0.
// With Z_0 = Z_1 = e1 e1' / 2 (normalised): r_P = 0 as before, r_t =
// <Z_1, I> = 1/2. With the equality (row t - 1/2, E = e_t', e = -1/2) the
// least-squares y = -1/2 cancels r_t, and c = -1/2 + e y = -1/4 < 0: the
// problem with t = 1/2 is infeasible. Without the equality the same Z has
// r = (0, 0, 0, 1/2), c = -1/2, rho = 1, and indeed that problem is feasible
// (P = 2 I, t = 5 below), at a point of norm >= rho as the radius promises.
struct EqualityProblem {
  LmiProblem problem;
  VariableId P;
  VariableId t;
};

std::unique_ptr<EqualityProblem> MakeEqualityProblem(int equality_copies) {
  auto ep = std::make_unique<EqualityProblem>();
  ep->P = ep->problem.AddSymmetric("P", 2);
  ep->t = ep->problem.AddScalar("t");
  const LmiExpression P = ep->problem.Var(ep->P);
  const MatrixXd A = UnstableA();
  const MatrixXd At = A.transpose();
  ep->problem.AddLmi("P_ge_I", P - LmiExpression::Constant(Identity2()));
  ep->problem.AddLmi("lyapunov", -(At * P + P * A) + ep->problem.Scaled(ep->t, Identity2()));
  for (int i = 0; i < equality_copies; ++i) {
    ep->problem.AddEquality(
        "t_is_half_" + std::to_string(i),
        ep->problem.Var(ep->t) - LmiExpression::Constant(0.5 * MatrixXd::Ones(1, 1)));
  }
  return ep;
}

TEST(VerdictTest, CertificateWithEqualityMultipliers) {
  const std::vector<MatrixXd> Z = {UnitOuter(0), UnitOuter(0)};
  auto ep = MakeEqualityProblem(1);
  const CertificateCheck cert = CheckInfeasibilityCertificate(ep->problem, Z);
  EXPECT_TRUE(cert.passed) << cert.reason;
  ASSERT_EQ(cert.equality_multipliers.size(), 1);
  EXPECT_NEAR(cert.equality_multipliers(0), -0.5, 1e-15);
  EXPECT_NEAR(cert.constant, -0.25, 1e-15);
  EXPECT_LT(cert.residual_norm, 1e-15);
  EXPECT_GE(cert.certified_radius, 1e14);

  // Without the equality the certificate does not pass, and the problem is
  // in fact feasible.
  auto free_t = MakeEqualityProblem(0);
  const CertificateCheck loose = CheckInfeasibilityCertificate(free_t->problem, Z);
  EXPECT_FALSE(loose.passed);
  EXPECT_NEAR(loose.constant, -0.5, 1e-15);
  EXPECT_NEAR(loose.residual_norm, 0.5, 1e-15);
  // -c / (||r|| + delta): delta, the rounding bound of r, is ~1e-15 here.
  EXPECT_NEAR(loose.certified_radius, 1.0, 1e-14);
  VectorXd x(4);
  SetSymmetric(free_t->problem, free_t->P, 2.0 * Identity2(), &x);
  SetScalar(free_t->problem, free_t->t, 5.0, &x);
  // F_1 = -2 (A + A') + 5 I = [[3, -2], [-2, 9]] > 0, F_0 = I > 0.
  EXPECT_TRUE(CheckFeasible(free_t->problem, x).passed);
  EXPECT_GE(x.norm(), loose.certified_radius);
}

// The equality twice: E' has two equal columns (rank 1). The rank-revealing
// least-squares solve still finds the (minimum-norm) y = (-1/4, -1/4); a
// solve through the normal equations E E' y = -E g would be singular.
TEST(VerdictTest, RankDeficientEqualitiesAreHandled) {
  auto ep = MakeEqualityProblem(2);
  const CertificateCheck cert =
      CheckInfeasibilityCertificate(ep->problem, {UnitOuter(0), UnitOuter(0)});
  EXPECT_TRUE(cert.passed) << cert.reason;
  ASSERT_EQ(cert.equality_multipliers.size(), 2);
  EXPECT_NEAR(cert.equality_multipliers(0), -0.25, 1e-15);
  EXPECT_NEAR(cert.equality_multipliers(1), -0.25, 1e-15);
  EXPECT_NEAR(cert.constant, -0.25, 1e-15);
}

// ---------------------------------------------------------------------------
// Verify ignores the solver's status
// ---------------------------------------------------------------------------

TEST(VerdictTest, VerifyIgnoresSolverStatus) {
  UnstableProblem up = MakeUnstableProblem();
  VectorXd x(3);
  SetSymmetric(up.problem, up.P, Identity2(), &x);  // on the boundary of P >= I

  // "solved" with an x that is not feasible and no duals: unknown.
  LmiSolution claimed;
  claimed.status = SolverStatus::kSolved;
  claimed.x = x;
  VerdictReport report = Verify(up.problem, claimed);
  EXPECT_EQ(report.verdict, Verdict::kUnknown);
  EXPECT_EQ(report.solver_status, SolverStatus::kSolved);
  EXPECT_TRUE(report.feasibility_checked);
  EXPECT_FALSE(report.feasibility.passed);
  EXPECT_FALSE(report.certificate_checked);
  EXPECT_THAT(report.summary, StartsWith("unknown: "));
  EXPECT_THAT(report.summary, HasSubstr("no LMI duals"));

  // No status at all, but a valid certificate: infeasible.
  LmiSolution certificate;
  certificate.status = SolverStatus::kNotSet;
  certificate.lmi_duals = {UnitOuter(0), UnitOuter(0)};
  EXPECT_EQ(Verify(up.problem, certificate).verdict, Verdict::kInfeasible);

  // "primal infeasible" with a strictly feasible x: feasible.
  DecayProblem dp = MakeDecayProblem();
  LmiSolution wrong_claim;
  wrong_claim.status = SolverStatus::kPrimalInfeasible;
  wrong_claim.x = VectorXd(3);
  SetSymmetric(dp.problem, dp.P, 2.0 * LyapunovPL(), &wrong_claim.x);
  report = Verify(dp.problem, wrong_claim);
  EXPECT_EQ(report.verdict, Verdict::kFeasible);
  EXPECT_EQ(report.solver_status, SolverStatus::kPrimalInfeasible);
}

// Malformed solver output is a kUnknown verdict with the reason, not an
// exception (the check functions themselves throw, see BadInputThrows).
TEST(VerdictTest, VerifyReportsMalformedSolutionsAsUnknown) {
  UnstableProblem up = MakeUnstableProblem();
  LmiSolution sol;
  sol.status = SolverStatus::kSolved;
  sol.x = VectorXd::Ones(5);
  sol.lmi_duals = {UnitOuter(0)};
  const VerdictReport report = Verify(up.problem, sol);
  EXPECT_EQ(report.verdict, Verdict::kUnknown);
  EXPECT_FALSE(report.feasibility_checked);
  EXPECT_FALSE(report.certificate_checked);
  EXPECT_THAT(report.summary, HasSubstr("x has 5 entries"));
  EXPECT_THAT(report.summary, HasSubstr("malformed LMI duals"));
  EXPECT_THAT(report.summary, HasSubstr("one matrix per LMI"));

  LmiSolution empty;
  EXPECT_EQ(Verify(up.problem, empty).summary, "unknown: no x; no LMI duals");
}

// ---------------------------------------------------------------------------
// Verify on CSDP's results
// ---------------------------------------------------------------------------

LmiSolution SolveWithCsdp(const LmiProblem& problem) {
  auto solver = MakeCsdpSolver();
  return solver->Solve(problem, LmiSolveOptions{});
}

// A1 = [[-1, 10], [0, -1]] and A2 = A1' are Hurwitz but have no common
// quadratic Lyapunov function: adding A_i'P + P A_i <= 0 gives
// Amid'P + P Amid <= 0 for Amid = (A1 + A2)/2, which has eigenvalue +4, while
// P >= I > 0 (see csdp_solver_test.cc). CSDP returns an infeasibility
// certificate in lmi_duals; Verify must accept it whatever the status says.
TEST(VerdictTest, CsdpHurwitzPairWithoutCommonLyapunovFunctionIsInfeasible) {
  const MatrixXd A1 = Mat2(-1, 10, 0, -1);
  const MatrixXd A2 = A1.transpose();
  LmiProblem problem;
  const VariableId pv = problem.AddSymmetric("P", 2);
  const LmiExpression P = problem.Var(pv);
  problem.AddLmi("P_ge_I", P - LmiExpression::Constant(Identity2()));
  for (const MatrixXd& A : {A1, A2}) {
    const MatrixXd At = A.transpose();
    problem.AddLmi("lyapunov_" + std::to_string(problem.lmis().size()), -(At * P + P * A));
  }
  problem.SetObjective(problem.TraceFunctional(pv, Identity2()));
  LmiSolution sol = SolveWithCsdp(problem);
  ASSERT_EQ(sol.lmi_duals.size(), 3u) << sol.raw_status;
  const VerdictReport report = Verify(problem, sol);
  EXPECT_EQ(report.verdict, Verdict::kInfeasible) << report.summary;
  EXPECT_TRUE(report.certificate.passed) << report.certificate.reason;
  EXPECT_GE(report.certificate.certified_radius, 1e6);
  EXPECT_TRUE(report.feasibility_checked);
  EXPECT_FALSE(report.feasibility.passed);
  EXPECT_THAT(report.summary, StartsWith("infeasible: certificate c = -"));
  std::cout << "[verdict] csdp Hurwitz pair (" << SolverStatusName(sol.status)
            << "): " << report.summary << ", psd_violation " << report.certificate.psd_violation
            << "\n";

  sol.status = SolverStatus::kSolved;  // a lying status changes nothing
  EXPECT_EQ(Verify(problem, sol).verdict, Verdict::kInfeasible);
}

// The same pair with a scalar t in the Lyapunov LMIs,
// -(A_i'P + P A_i) + t I >= 0, fixed by the equality t - 1 = 0. Still
// infeasible: averaging gives Amid'P + P Amid <= t I, and the unit
// eigenvector v of the symmetric Amid (eigenvalue 4) gives 8 v'Pv <= t, so
// t >= 8 would be needed (P >= I). CSDP eliminates the equality, so its X
// satisfies the orthogonality only in P: r_t = sum_i tr X_i (lyapunov LMIs)
// != 0 is cancelled by the multiplier y, and e'y = -y enters c. Without the
// equality the problem is feasible (P = 2 I, t = 42: P - I = I and the
// Lyapunov LMIs have eigenvalues 46 -+ 20),
// and the same duals must not be accepted.
std::unique_ptr<LmiProblem> MakeHurwitzPairWithT(bool fix_t) {
  const MatrixXd A1 = Mat2(-1, 10, 0, -1);
  const MatrixXd A2 = A1.transpose();
  auto problem = std::make_unique<LmiProblem>();
  const VariableId pv = problem->AddSymmetric("P", 2);
  const VariableId tv = problem->AddScalar("t");
  const LmiExpression P = problem->Var(pv);
  problem->AddLmi("P_ge_I", P - LmiExpression::Constant(Identity2()));
  for (const MatrixXd& A : {A1, A2}) {
    const MatrixXd At = A.transpose();
    problem->AddLmi("lyapunov_" + std::to_string(problem->lmis().size()),
                    -(At * P + P * A) + problem->Scaled(tv, Identity2()));
  }
  if (fix_t) {
    problem->AddEquality("t_is_1",
                         problem->Var(tv) - LmiExpression::Constant(MatrixXd::Ones(1, 1)));
  }
  problem->SetObjective(problem->TraceFunctional(pv, Identity2()));
  return problem;
}

TEST(VerdictTest, CsdpInfeasibleWithEqualityNeedsMultipliers) {
  const auto problem = MakeHurwitzPairWithT(true);
  const LmiSolution sol = SolveWithCsdp(*problem);
  ASSERT_EQ(sol.lmi_duals.size(), 3u) << sol.raw_status;
  const VerdictReport report = Verify(*problem, sol);
  EXPECT_EQ(report.verdict, Verdict::kInfeasible) << report.summary;
  ASSERT_EQ(report.certificate.equality_multipliers.size(), 1);
  // y = -r_t before the multiplier = -(tr X_1 + tr X_2) / T: O(1), not noise.
  EXPECT_LT(report.certificate.equality_multipliers(0), -1e-3);
  std::cout << "[verdict] csdp Hurwitz pair with t = 1 (" << SolverStatusName(sol.status)
            << "): " << report.summary << ", y = " << report.certificate.equality_multipliers(0)
            << "\n";

  const auto free_t = MakeHurwitzPairWithT(false);
  const VerdictReport without = Verify(*free_t, sol);
  EXPECT_NE(without.verdict, Verdict::kInfeasible) << without.summary;
  VectorXd x(4);
  x << 2.0, 0.0, 2.0, 42.0;  // P = 2 I, t = 42
  EXPECT_TRUE(CheckFeasible(*free_t, x).passed);
  EXPECT_GE(x.norm(), without.certificate.certified_radius);
}

// Vertices A1 = [[-1, 1], [0, -2]], A2 = [[-2, 0], [1, -1]]: P = I gives
// -(A_i' + A_i) with lambda_min = 3 - sqrt(2) = 1.59, so min tr P s.t.
// -(A_i'P + P A_i) >= 0.2 I, P >= I has its optimum at P = I, on the boundary
// of P >= I. A solver's optimum is on the boundary of the problem it solved,
// so the design verifies against a looser stated margin: the LMIs
// -(A_i'P + P A_i) >= 0.1 I, P >= 0.5 I, which CSDP's x satisfies with
// slack ~0.5 (P_ge_I: 1 - 0.5).
TEST(VerdictTest, CsdpStablePolytopeIsFeasible) {
  const std::vector<MatrixXd> vertices = {Mat2(-1, 1, 0, -2), Mat2(-2, 0, 1, -1)};
  const auto make = [&](double lyapunov_margin, double p_margin) {
    auto problem = std::make_unique<LmiProblem>();
    const VariableId pv = problem->AddSymmetric("P", 2);
    const LmiExpression P = problem->Var(pv);
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      const MatrixXd At = vertices[i].transpose();
      problem->AddLmi("vertex " + std::to_string(i + 1), -(At * P + P * vertices[i]),
                      lyapunov_margin);
    }
    problem->AddLmi("P_ge_I", P, p_margin);
    problem->SetObjective(problem->TraceFunctional(pv, Identity2()));
    return problem;
  };
  const auto solved = make(0.2, 1.0);
  const auto stated = make(0.1, 0.5);
  const LmiSolution sol = SolveWithCsdp(*solved);
  ASSERT_EQ(sol.status, SolverStatus::kSolved) << sol.raw_status;
  const VerdictReport report = Verify(*stated, sol);
  EXPECT_EQ(report.verdict, Verdict::kFeasible) << report.summary;
  EXPECT_EQ(report.feasibility.worst_lmi, 2);
  EXPECT_NEAR(report.feasibility.worst_slack, 0.5, 1e-6);
  EXPECT_EQ(report.summary, "feasible: worst LMI slack 5.0e-01 (lmi 'P_ge_I')");

  // The duals of the solved problem are no infeasibility certificate: they
  // satisfy sum_i <X_i, F_ik> = c_k (the objective, c = (1, 0, 1) for tr P)
  // instead of 0, so r = c / T and c_cert = -p* / T (T = sum tr X_i): the
  // "certificate" is weak duality, c'x >= p*, and excludes exactly the x with
  // ||x|| < p* / ||c|| = 2 / sqrt(2) (P >= I: ||x|| >= sqrt(2), tight).
  const CertificateCheck cert = CheckInfeasibilityCertificate(*solved, sol.lmi_duals);
  EXPECT_FALSE(cert.passed);
  EXPECT_NEAR(cert.certified_radius, std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(sol.primal_objective, 2.0, 1e-6);
}

// ---------------------------------------------------------------------------
// Bad input
// ---------------------------------------------------------------------------

TEST(VerdictTest, BadInputThrows) {
  UnstableProblem up = MakeUnstableProblem();
  const LmiProblem& problem = up.problem;
  EXPECT_THAT(InputErrorOf([&] { CheckFeasible(problem, VectorXd::Zero(2)); }),
              HasSubstr("feasibility check: x: must have num_scalars() entries (got 2 entries, "
                        "3 scalars)"));
  EXPECT_THAT(InputErrorOf([&] { CheckInfeasibilityCertificate(problem, {UnitOuter(0)}); }),
              HasSubstr("Z: must have one matrix per LMI (got 1 matrices, 2 LMIs)"));
  EXPECT_THAT(InputErrorOf([&] {
                CheckInfeasibilityCertificate(problem, {UnitOuter(0), MatrixXd::Zero(3, 2)});
              }),
              HasSubstr("Z[1] (lmi 'lyapunov'): must be 2x2 (got 3x2)"));
  MatrixXd with_nan = UnitOuter(0);
  with_nan(1, 0) = std::nan("");
  EXPECT_THAT(InputErrorOf([&] {
                CheckInfeasibilityCertificate(problem, {with_nan, UnitOuter(0)});
              }),
              HasSubstr("Z[0] (lmi 'P_ge_I'): has a NaN or inf entry"));
  MatrixXd with_inf = UnitOuter(0);
  with_inf(0, 0) = kInf;
  EXPECT_THAT(InputErrorOf([&] {
                CheckInfeasibilityCertificate(problem, {UnitOuter(0), with_inf});
              }),
              HasSubstr("has a NaN or inf entry"));

  VectorXd x(3);
  SetSymmetric(problem, up.P, Identity2(), &x);
  VerdictOptions bad_radius;
  bad_radius.min_certified_radius = std::nan("");
  EXPECT_THAT(InputErrorOf([&] { CheckFeasible(problem, x, bad_radius); }),
              HasSubstr("min_certified_radius"));
  bad_radius.min_certified_radius = 0.0;
  EXPECT_THAT(InputErrorOf([&] { Verify(problem, LmiSolution{}, bad_radius); }),
              HasSubstr("min_certified_radius: must be > 0"));
  VerdictOptions bad_tolerance;
  bad_tolerance.equality_tolerance = -1.0;
  EXPECT_THAT(InputErrorOf([&] {
                CheckInfeasibilityCertificate(problem, {UnitOuter(0), UnitOuter(0)}, bad_tolerance);
              }),
              HasSubstr("equality_tolerance"));
}

}  // namespace
}  // namespace lpv
