// Tests of lpv/analysis/lyapunov_lmi.h: the structure of the problem, a
// closed-form margin, the homogeneous feasibility form's verified
// infeasibility certificate, and the rate-bounded problem solved by both
// backends (Ipopt and CSDP must agree).
//
// Tolerance for optima: 1e-6 absolute on margins of order 1, two orders
// above the solvers' stopping tolerance 1e-8 (see csdp_solver_test.cc).
#include "lpv/analysis/lyapunov_lmi.h"

#include <gtest/gtest.h>

#include "lpv/core/error.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/lmi/verdict.h"

namespace lpv {
namespace {

ParameterSet OneParameter(RateBound rate) {
  return ParameterSet({Parameter("rho", "", -1.0, 1.0, std::nullopt, rate)});
}

// dx/dt = A(rho) x with A(rho) = A0 + rho A1.
MatrixFunctionPtr AffineA(const Eigen::MatrixXd& A0, const Eigen::MatrixXd& A1) {
  return MakePolynomialFunction({{{0}, A0}, {{1}, A1}}, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1));
}

std::vector<std::shared_ptr<LmiSolver>> Backends() {
  return {std::shared_ptr<LmiSolver>(MakeIpoptSolver()), std::shared_ptr<LmiSolver>(MakeCsdpSolver())};
}

std::vector<Eigen::VectorXd> Samples(std::initializer_list<double> values) {
  std::vector<Eigen::VectorXd> s;
  for (double v : values) s.push_back(Eigen::VectorXd::Constant(1, v));
  return s;
}

TEST(LyapunovLmiTest, StructureAndNames) {
  const ParameterSet set = OneParameter(RateBound::Symmetric(0.5));
  const LyapunovBasis basis = MakeLyapunovBasis(LyapunovClass::Parse("affine"), set);
  const MatrixFunctionPtr A = AffineA(-Eigen::MatrixXd::Identity(2, 2), 0.1 * Eigen::MatrixXd::Ones(2, 2));
  LyapunovLmiOptions options;
  options.parameter_names = {"rho"};
  const LyapunovLmi lmi = BuildLyapunovLmi(*A, basis, Samples({-1, 0, 1}), RateVertices(basis, set), options);
  // 3 samples x (2 bounds) + 3 samples x 2 rate vertices + the cap.
  ASSERT_EQ(lmi.problem.lmis().size(), 3u * 2 + 3u * 2 + 1);
  EXPECT_EQ(lmi.problem.lmis()[0].name, "P >= I/kappa at rho=-1");
  EXPECT_EQ(lmi.problem.lmis()[1].name, "P <= I at rho=-1");
  EXPECT_EQ(lmi.problem.lmis()[6].name, "lyapunov at rho=-1, rate=(-0.5)");
  EXPECT_EQ(lmi.problem.lmis()[6].role, LmiRole::kSampled);
  EXPECT_EQ(lmi.problem.lmis().back().name, "t <= cap");
  EXPECT_EQ(lmi.P.size(), 2u);
  EXPECT_EQ(lmi.problem.num_scalars(), 2 * 3 + 1);
}

TEST(LyapunovLmiTest, ScalarMarginHasClosedForm) {
  // dx/dt = a x, constant P in [1/kappa, 1]: M = -2 (a + alpha) P >= t,
  // so t* = -2 (a + alpha) at P = 1.
  const ParameterSet none;
  const LyapunovBasis basis = MakeLyapunovBasis(LyapunovClass{}, none);
  const MatrixFunctionPtr A = MakeConstantFunction(Eigen::MatrixXd::Constant(1, 1, -1.5), 0);
  LyapunovLmiOptions options;
  options.decay_rate = 0.25;
  const LyapunovLmi lmi = BuildLyapunovLmi(*A, basis, {Eigen::VectorXd(0)}, {Eigen::VectorXd(0)}, options);
  for (const std::shared_ptr<LmiSolver>& solver : Backends()) {
    const LmiSolution s = solver->Solve(lmi.problem, {});
    ASSERT_EQ(s.status, SolverStatus::kSolved) << solver->name();
    EXPECT_NEAR(s.x(lmi.problem.variable(lmi.t).offset), 2.5, 1e-6) << solver->name();
    EXPECT_NEAR(lmi.Matrices(s.x)[0](0, 0), 1.0, 1e-6) << solver->name();
  }
}

TEST(LyapunovLmiTest, FeasibilityFormOfAnUnstablePointHasAVerifiedCertificate) {
  // A frozen point with an eigenvalue +0.1: no P > 0 with A'P + PA < 0.
  const ParameterSet set = OneParameter(RateBound::Symmetric(1.0));
  const LyapunovBasis basis = MakeLyapunovBasis(LyapunovClass::Parse("affine"), set);
  Eigen::MatrixXd A0(2, 2), A1(2, 2);
  A0 << -0.45, 1, -1, -0.45;
  A1 << 0.55, 0, 0, 0.55;  // at rho = 1: real part +0.1
  const MatrixFunctionPtr A = AffineA(A0, A1);
  LyapunovLmiOptions options;
  options.form = LyapunovLmiOptions::Form::kFeasibility;
  const LyapunovLmi lmi = BuildLyapunovLmi(*A, basis, Samples({-1, 0, 1}), RateVertices(basis, set), options);
  for (const std::shared_ptr<LmiSolver>& solver : Backends()) {
    const LmiSolution s = solver->Solve(lmi.problem, {});
    const VerdictReport v = Verify(lmi.problem, s);
    EXPECT_EQ(v.verdict, Verdict::kInfeasible) << solver->name() << ": " << v.summary;
  }
}

TEST(LyapunovLmiTest, RateBoundedMarginAgreesBetweenBackends) {
  // A lightly damped oscillator whose stiffness moves with rho: an affine P
  // helps at low rates; the two backends must find the same optimum.
  const ParameterSet set = OneParameter(RateBound::Symmetric(0.3));
  const LyapunovBasis basis = MakeLyapunovBasis(LyapunovClass::Parse("poly:2"), set);
  Eigen::MatrixXd A0(2, 2), A1(2, 2);
  A0 << 0, 1, -2, -0.4;
  A1 << 0, 0, -1.5, 0.2;
  const MatrixFunctionPtr A = AffineA(A0, A1);
  const LyapunovLmi lmi =
      BuildLyapunovLmi(*A, basis, Samples({-1, -0.5, 0, 0.5, 1}), RateVertices(basis, set), {});
  auto ipopt = MakeIpoptSolver();
  auto csdp = MakeCsdpSolver();
  const LmiSolution a = ipopt->Solve(lmi.problem, {});
  const LmiSolution b = csdp->Solve(lmi.problem, {});
  ASSERT_EQ(a.status, SolverStatus::kSolved);
  ASSERT_EQ(b.status, SolverStatus::kSolved);
  const int t = lmi.problem.variable(lmi.t).offset;
  EXPECT_GT(b.x(t), 0.01);
  EXPECT_NEAR(a.x(t), b.x(t), 1e-6);
}

// P(rho) = P_0 + rho P_1 with the bounds active: P(0) = I exactly and
// P(1) = I/kappa exactly. The pull makes both strict, by s m (1 - 1/kappa)
// ~ 5e-7 relative here, and keeps P(rho) = (1 - s) P(rho) + s m I.
TEST(LyapunovLmiTest, PullInsideUnitBoundsMakesActiveBoundsStrict) {
  const double kappa = 100.0;
  LmiProblem problem;
  const VariableId p0 = problem.AddSymmetric("P0", 2), p1 = problem.AddSymmetric("P1", 2);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(problem.num_scalars());
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(2, 2);
  problem.SetVariableValue(p0, I, &x);
  problem.SetVariableValue(p1, (1.0 / kappa - 1.0) * I, &x);
  PullInsideUnitBounds(problem, {p0}, {p1}, kappa, &x);
  const Eigen::MatrixXd at0 = problem.VariableValue(p0, x);
  const Eigen::MatrixXd at1 = at0 + problem.VariableValue(p1, x);
  const double s = 1e-6, m = 0.5 * (1.0 + 1.0 / kappa);
  EXPECT_NEAR(at0(0, 0), 1.0 - s * (1.0 - m), 1e-15);
  EXPECT_NEAR(at1(1, 1), 1.0 / kappa + s * (m - 1.0 / kappa), 1e-15);
  EXPECT_LT(at0.diagonal().maxCoeff(), 1.0);
  EXPECT_GT(at1.diagonal().minCoeff(), 1.0 / kappa);
  EXPECT_EQ(at0(0, 1), 0.0);
  // Weights scale the identity's share per variable (simplex coefficients).
  Eigen::VectorXd y = Eigen::VectorXd::Zero(problem.num_scalars());
  PullInsideUnitBounds(problem, {p0, p1}, {}, kappa, &y, {1.0, 2.0});
  EXPECT_NEAR(problem.VariableValue(p1, y)(0, 0), 2.0 * s * m, 1e-18);
  EXPECT_THROW(PullInsideUnitBounds(problem, {p0}, {}, 1.0, &y), std::invalid_argument);
  EXPECT_THROW(PullInsideUnitBounds(problem, {p0}, {}, kappa, &y, {1.0, 2.0}), std::invalid_argument);
}

TEST(LyapunovLmiTest, RejectsBadInput) {
  const ParameterSet set = OneParameter(RateBound::Symmetric(0.3));
  const LyapunovBasis basis = MakeLyapunovBasis(LyapunovClass::Parse("affine"), set);
  const MatrixFunctionPtr A = AffineA(-Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(2, 2));
  const auto rates = RateVertices(basis, set);
  EXPECT_THROW(BuildLyapunovLmi(*A, basis, {}, rates), InputError);
  EXPECT_THROW(BuildLyapunovLmi(*A, basis, Samples({0}), {}), InputError);
  EXPECT_THROW(BuildLyapunovLmi(*A, basis, {Eigen::Vector2d(0, 0)}, rates), InputError);
  EXPECT_THROW(BuildLyapunovLmi(*A, basis, Samples({std::nan("")}), rates), InputError);
  LyapunovLmiOptions bad;
  bad.decay_rate = -1.0;
  EXPECT_THROW(BuildLyapunovLmi(*A, basis, Samples({0}), rates, bad), InputError);
  bad = {};
  bad.condition_bound = 1.0;
  EXPECT_THROW(BuildLyapunovLmi(*A, basis, Samples({0}), rates, bad), InputError);
  const MatrixFunctionPtr A2 = MakeConstantFunction(Eigen::MatrixXd::Identity(2, 2), 2);
  EXPECT_THROW(BuildLyapunovLmi(*A2, basis, Samples({0}), rates), InputError);
}

}  // namespace
}  // namespace lpv
