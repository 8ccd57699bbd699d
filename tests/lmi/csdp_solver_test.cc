// Tests of the CSDP backend (solvers/csdp/csdp_solver.cc) on problems whose
// answers are known in closed form or from an independent computation.
//
// Tolerances. CSDP stops when the relative primal and dual infeasibilities
// and the relative duality gap are below 1e-8 (axtol, atytol, objtol: our
// default LmiSolveOptions::tolerance). Quantities compared below are allowed
// 1e-6 (relative where the scale is not 1): two orders of magnitude above
// the stopping tolerance, to leave room for the conditioning of the problem
// (a gap of 1e-8 in the objective moves a solution by up to about
// cond * 1e-8), yet far below any difference a wrong formulation produces
// (those are O(1) on these problems).
#include "lpv/lmi/csdp_solver.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "lpv/core/error.h"
#include "lpv/lmi/lmi_problem.h"
#include "lpv/lmi/lmi_solver.h"
#include "lpv/lmi/sdpa_export.h"
#include "tests/support/input_error_of.h"
#include "tests/support/lmi_test_problems.h"

namespace lpv {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::LyapunovSolution;
using testing::MinLmiEigenvalue;

/// Checks that the solver's lmi_duals are a theorem-of-alternatives
/// certificate of infeasibility: X_b >= 0, sum_b tr(F_kb X_b) = 0 for every
/// scalar k and sum_b tr((F0_b - m_b I) X_b) < 0 (then for any x,
/// 0 <= sum_b tr((F_b(x) - m_b I) X_b) < 0 would follow: no x is feasible).
/// Tolerance: normalised by sum_b tr(X_b), the orthogonality must hold to
/// 1e-6 and the constant term be below -1e-6 (CSDP's infeasibility
/// certificates satisfy their equations to ~1e-8).
void ExpectInfeasibilityCertificate(const LmiProblem& problem, const LmiSolution& sol) {
  ASSERT_EQ(sol.lmi_duals.size(), problem.lmis().size());
  double trace = 0.0;
  for (const MatrixXd& X : sol.lmi_duals) {
    Eigen::SelfAdjointEigenSolver<MatrixXd> eig(X, Eigen::EigenvaluesOnly);
    EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-9 * std::max(1.0, X.trace()));
    trace += X.trace();
  }
  ASSERT_GT(trace, 0.0);
  VectorXd g = VectorXd::Zero(problem.num_scalars());
  double constant = 0.0;
  for (std::size_t b = 0; b < problem.lmis().size(); ++b) {
    const LmiConstraint& lmi = problem.lmis()[b];
    const AffineCoefficients co = problem.Coefficients(lmi.F);
    const MatrixXd& X = sol.lmi_duals[b];
    const MatrixXd C0 = co.constant - lmi.margin * MatrixXd::Identity(X.rows(), X.cols());
    constant += (C0.cwiseProduct(X)).sum();
    for (std::size_t s = 0; s < co.scalars.size(); ++s) {
      g(co.scalars[s]) += (MatrixXd(co.terms[s]).cwiseProduct(X)).sum();
    }
  }
  EXPECT_LT(g.cwiseAbs().maxCoeff() / trace, 1e-6) << "g = " << g.transpose();
  EXPECT_LT(constant / trace, -1e-6);
}

LmiSolution SolveWithCsdp(const LmiProblem& problem, LmiSolveOptions options = {}) {
  auto solver = MakeCsdpSolver();
  return solver->Solve(problem, options);
}

/// min tr(P) s.t. -(A'P + PA) - I >= 0 and P >= 0.
struct LyapunovProblem {
  LmiProblem problem;
  VariableId P;
};

std::unique_ptr<LyapunovProblem> MakeLyapunovTraceProblem(const MatrixXd& A) {
  auto lp = std::make_unique<LyapunovProblem>();
  const Eigen::Index n = A.rows();
  lp->P = lp->problem.AddSymmetric("P", static_cast<int>(n));
  const LmiExpression P = lp->problem.Var(lp->P);
  const MatrixXd At = A.transpose();
  lp->problem.AddLmi("lyapunov",
                     -(At * P + P * A) - LmiExpression::Constant(MatrixXd::Identity(n, n)));
  lp->problem.AddLmi("P_psd", P);
  lp->problem.SetObjective(lp->problem.TraceFunctional(lp->P, MatrixXd::Identity(n, n)));
  return lp;
}

TEST(CsdpSolverTest, NameAndAvailability) {
  auto solver = MakeCsdpSolver();
  EXPECT_EQ(solver->name(), "csdp");
  EXPECT_TRUE(solver->available());
}

// (a) Every feasible P satisfies A'P + PA = -Q with Q >= I, hence
// P = int e^{A't} Q e^{At} dt >= int e^{A't} e^{At} dt = P_L (the solution
// of A'P + PA = -I). So tr P >= tr P_L with equality only at P = P_L: the
// optimum is P_L, and ||P - P_L||_2 <= tr(P - P_L) = the objective error.
TEST(CsdpSolverTest, SingleStableMatrixGivesLyapunovSolution) {
  MatrixXd A(2, 2);
  A << 0, 1, -2, -3;
  auto lp = MakeLyapunovTraceProblem(A);
  const LmiSolution sol = SolveWithCsdp(lp->problem);
  ASSERT_EQ(sol.status, SolverStatus::kSolved) << sol.raw_status;
  const MatrixXd PL = LyapunovSolution(A, MatrixXd::Identity(2, 2));
  // Independent check of the closed form itself.
  ASSERT_LT((A.transpose() * PL + PL * A + MatrixXd::Identity(2, 2)).norm(), 1e-12);
  const MatrixXd P = lp->problem.VariableValue(lp->P, sol.x);
  EXPECT_LT((P - PL).cwiseAbs().maxCoeff(), 1e-6) << "P =\n" << P << "\nP_L =\n" << PL;
  EXPECT_NEAR(sol.primal_objective, PL.trace(), 1e-6 * PL.trace());
  EXPECT_NEAR(sol.dual_objective, PL.trace(), 1e-6 * PL.trace());
  EXPECT_EQ(sol.solver, "csdp");
  EXPECT_GT(sol.iterations, 0);
  EXPECT_GE(sol.seconds, 0.0);
  ASSERT_EQ(sol.lmi_duals.size(), 2u);
  std::cout << "[csdp] Lyapunov 2x2: tr P = " << sol.primal_objective << " vs closed form "
            << PL.trace() << ", max |P - P_L| = " << (P - PL).cwiseAbs().maxCoeff() << ", "
            << sol.iterations << " iterations, " << sol.seconds << " s\n";
}

// (b) A'P + PA <= -I with P >= I > 0 implies A Hurwitz; A has eigenvalue +1.
TEST(CsdpSolverTest, UnstableMatrixIsReportedInfeasibleWithCertificate) {
  MatrixXd A(2, 2);
  A << 1, 1, 0, -2;
  LmiProblem problem;
  const VariableId pv = problem.AddSymmetric("P", 2);
  const LmiExpression P = problem.Var(pv);
  const MatrixXd At = A.transpose();
  const MatrixXd I = MatrixXd::Identity(2, 2);
  problem.AddLmi("lyapunov", -(At * P + P * A) - LmiExpression::Constant(I));
  problem.AddLmi("P_ge_I", P - LmiExpression::Constant(I));
  const LmiSolution sol = SolveWithCsdp(problem);
  // CSDP code 2, (D) infeasible: our LMI set is empty.
  EXPECT_EQ(sol.status, SolverStatus::kPrimalInfeasible) << sol.raw_status;
  // The returned x is not a feasible point (by more than roundoff).
  EXPECT_LT(MinLmiEigenvalue(problem, sol.x), -1e-6);
  ExpectInfeasibilityCertificate(problem, sol);
}

// (c) A1 = [[-1, 10], [0, -1]] and A2 = A1' are Hurwitz (eigenvalues -1, -1)
// but (A1 + A2)/2 = [[-1, 5], [5, -1]] has eigenvalue +4. A common P > 0
// with A_i'P + PA_i < 0 would give, averaging the two inequalities,
// A'P + PA < 0 for A = (A1 + A2)/2, so A would be Hurwitz: no common
// quadratic Lyapunov function exists, and (the conditions being homogeneous
// in P) none with the margins -(A_i'P + PA_i) >= I, P >= I.
TEST(CsdpSolverTest, HurwitzPairWithoutCommonLyapunovFunctionIsInfeasible) {
  MatrixXd A1(2, 2);
  A1 << -1, 10, 0, -1;
  const MatrixXd A2 = A1.transpose();
  const MatrixXd Amid = 0.5 * (A1 + A2);
  EXPECT_LT(A1.eigenvalues().real().maxCoeff(), 0.0);
  EXPECT_LT(A2.eigenvalues().real().maxCoeff(), 0.0);
  EXPECT_NEAR(Amid.eigenvalues().real().maxCoeff(), 4.0, 1e-12);

  LmiProblem problem;
  const VariableId pv = problem.AddSymmetric("P", 2);
  const LmiExpression P = problem.Var(pv);
  const MatrixXd I = MatrixXd::Identity(2, 2);
  const std::vector<MatrixXd> vertices = {A1, A2};
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const MatrixXd At = vertices[i].transpose();
    problem.AddLmi("lyapunov_" + std::to_string(i + 1), -(At * P + P * vertices[i]), 1.0);
  }
  problem.AddLmi("P_ge_I", P, 1.0);
  problem.SetObjective(problem.TraceFunctional(pv, I));
  const LmiSolution sol = SolveWithCsdp(problem);
  EXPECT_EQ(sol.status, SolverStatus::kPrimalInfeasible) << sol.raw_status;
  EXPECT_LT(MinLmiEigenvalue(problem, sol.x), -1e-6);
  ExpectInfeasibilityCertificate(problem, sol);
}

// (d) The Lyapunov problem of (a) posed with a full 2x2 matrix M, the
// equality M - M' = 0 (two rows that say the same thing: a rank-deficient E)
// and a scalar t fixed by the equality t - 2 = 0 (its LMI t >= 1 is
// inactive). The optimum is M = P_L, t = 2, objective tr(P_L) + 2.
TEST(CsdpSolverTest, FullAndScalarVariablesWithEqualities) {
  MatrixXd A(2, 2);
  A << 0, 1, -2, -3;
  const MatrixXd I = MatrixXd::Identity(2, 2);
  LmiProblem problem;
  const VariableId mv = problem.AddFull("M", 2, 2);
  const VariableId tv = problem.AddScalar("t");
  const LmiExpression M = problem.Var(mv);
  const MatrixXd At = A.transpose();
  problem.AddLmi("lyapunov", -(At * M + M.Transposed() * A) - LmiExpression::Constant(I));
  problem.AddLmi("M_psd", 0.5 * M.Symmetrized());
  problem.AddLmi("t_ge_1", problem.Var(tv) - LmiExpression::Constant(MatrixXd::Ones(1, 1)));
  problem.AddEquality("M_symmetric", M - M.Transposed());
  problem.AddEquality("t_is_2",
                      problem.Var(tv) - LmiExpression::Constant(2.0 * MatrixXd::Ones(1, 1)));
  VectorXd c = problem.TraceFunctional(mv, I);
  c(problem.variable(tv).offset) = 1.0;
  problem.SetObjective(c);

  const LmiSolution sol = SolveWithCsdp(problem);
  ASSERT_EQ(sol.status, SolverStatus::kSolved) << sol.raw_status;
  const MatrixXd PL = LyapunovSolution(A, I);
  const MatrixXd Mx = problem.VariableValue(mv, sol.x);
  EXPECT_LT((Mx - PL).cwiseAbs().maxCoeff(), 1e-6) << "M =\n" << Mx;
  // The equalities hold to roundoff (they are eliminated exactly: 1e-12).
  EXPECT_NEAR(sol.x(problem.variable(tv).offset), 2.0, 1e-12);
  for (const EqualityConstraint& eq : problem.equalities()) {
    EXPECT_LT(problem.Evaluate(eq.F, sol.x).cwiseAbs().maxCoeff(), 1e-12) << eq.name;
  }
  EXPECT_NEAR(sol.primal_objective, PL.trace() + 2.0, 1e-6 * (PL.trace() + 2.0));
  EXPECT_GE(MinLmiEigenvalue(problem, sol.x), -1e-7);
  // Equality multipliers: one per row of EqualityRows(); the stationarity
  // c = sum_b F_b*(X_b) - E'lambda must hold (to 1e-6 relative to |c|).
  const LinearEqualities rows = problem.EqualityRows();
  ASSERT_EQ(sol.equality_duals.size(), rows.b.size());
  VectorXd g = -c - MatrixXd(rows.A).transpose() * sol.equality_duals;
  for (std::size_t b = 0; b < problem.lmis().size(); ++b) {
    const AffineCoefficients co = problem.Coefficients(problem.lmis()[b].F);
    for (std::size_t s = 0; s < co.scalars.size(); ++s) {
      g(co.scalars[s]) += MatrixXd(co.terms[s]).cwiseProduct(sol.lmi_duals[b]).sum();
    }
  }
  EXPECT_LT(g.cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, c.cwiseAbs().maxCoeff()));
}

TEST(CsdpSolverTest, InconsistentEqualitiesArePrimalInfeasible) {
  LmiProblem problem;
  const VariableId tv = problem.AddScalar("t");
  const MatrixXd one = MatrixXd::Ones(1, 1);
  problem.AddLmi("t_ge_0", problem.Var(tv));
  problem.AddEquality("t_is_1", problem.Var(tv) - LmiExpression::Constant(one));
  problem.AddEquality("t_is_2", problem.Var(tv) - LmiExpression::Constant(2.0 * one));
  const LmiSolution sol = SolveWithCsdp(problem);
  EXPECT_EQ(sol.status, SolverStatus::kPrimalInfeasible) << sol.raw_status;
  EXPECT_THAT(sol.raw_status, ::testing::HasSubstr("inconsistent"));
}

// min t - s s.t. t >= 0, with s in no constraint: unbounded below.
TEST(CsdpSolverTest, CostOnUnconstrainedScalarIsDualInfeasible) {
  LmiProblem problem;
  const VariableId tv = problem.AddScalar("t");
  const VariableId sv = problem.AddScalar("s");
  problem.AddLmi("t_ge_0", problem.Var(tv));
  VectorXd c(2);
  c(problem.variable(tv).offset) = 1.0;
  c(problem.variable(sv).offset) = -1.0;
  problem.SetObjective(c);
  const LmiSolution sol = SolveWithCsdp(problem);
  EXPECT_EQ(sol.status, SolverStatus::kDualInfeasible) << sol.raw_status;
}

// min -t s.t. t >= 0 (t in an LMI): CSDP itself finds (P) infeasible
// (code 1), i.e. our objective unbounded below.
TEST(CsdpSolverTest, UnboundedObjectiveIsDualInfeasible) {
  LmiProblem problem;
  const VariableId tv = problem.AddScalar("t");
  problem.AddLmi("t_ge_0", problem.Var(tv));
  problem.SetObjective(-VectorXd::Ones(1));
  const LmiSolution sol = SolveWithCsdp(problem);
  EXPECT_EQ(sol.status, SolverStatus::kDualInfeasible) << sol.raw_status;
  EXPECT_THAT(sol.raw_status, ::testing::HasSubstr("csdp 1"));
}

/// Random Hurwitz vertices A_i = P0^{-1} (S_i - Q_i), S_i skew, Q_i > 0,
/// which share the Lyapunov matrix P0 (P0 A_i + A_i' P0 = -2 Q_i < 0).
std::vector<MatrixXd> RandomStablePolytope(int n, int N, std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto random = [&](int r, int c) {
    MatrixXd M(r, c);
    for (int i = 0; i < r; ++i) {
      for (int j = 0; j < c; ++j) M(i, j) = normal(rng);
    }
    return M;
  };
  const MatrixXd I = MatrixXd::Identity(n, n);
  const MatrixXd R = random(n, n);
  const MatrixXd P0 = R * R.transpose() + I;
  std::vector<MatrixXd> vertices;
  for (int i = 0; i < N; ++i) {
    const MatrixXd G = random(n, n);
    const MatrixXd S = G - G.transpose();
    const MatrixXd H = random(n, n);
    const MatrixXd Q = H * H.transpose() + 0.1 * I;
    vertices.push_back(P0.llt().solve(S - Q));
  }
  return vertices;
}

/// max t s.t. -(A_i'P + PA_i) >= t I, P >= t I, I - P >= 0 (as min -t).
struct MarginProblem {
  LmiProblem problem;
  VariableId P;
  VariableId t;
};

std::unique_ptr<MarginProblem> MakeMarginProblem(const std::vector<MatrixXd>& vertices) {
  auto mp = std::make_unique<MarginProblem>();
  const int n = static_cast<int>(vertices.front().rows());
  const MatrixXd I = MatrixXd::Identity(n, n);
  mp->P = mp->problem.AddSymmetric("P", n);
  mp->t = mp->problem.AddScalar("t");
  const LmiExpression P = mp->problem.Var(mp->P);
  const LmiExpression tI = mp->problem.Scaled(mp->t, I);
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const MatrixXd At = vertices[i].transpose();
    mp->problem.AddLmi("vertex_" + std::to_string(i), -(At * P + P * vertices[i]) - tI);
  }
  mp->problem.AddLmi("P_ge_tI", P - tI);
  mp->problem.AddLmi("P_le_I", LmiExpression::Constant(I) - P);
  VectorXd c = VectorXd::Zero(mp->problem.num_scalars());
  c(mp->problem.variable(mp->t).offset) = -1.0;
  mp->problem.SetObjective(c);
  return mp;
}

/// Runs the Debian `csdp` binary on `problem`'s SDPA export and returns c'y
/// of its solution file (y = the problem's scalars in the export). Sets
/// `seconds` to the wall time of the run.
double CsdpBinaryOptimum(const LmiProblem& problem, const std::string& stem, double* seconds) {
  const std::string dir = ::testing::TempDir();
  const std::string dat = dir + "/" + stem + "_" + std::to_string(getpid()) + ".dat-s";
  const std::string out = dat + ".sol";
  SaveSdpaSparse(problem, dat);
  const std::string command = "/usr/bin/csdp '" + dat + "' '" + out + "' > /dev/null 2>&1";
  const auto start = std::chrono::steady_clock::now();
  const int rc = std::system(command.c_str());
  *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(rc, 0) << command;
  std::ifstream in(out);
  std::string line;
  std::getline(in, line);
  std::istringstream first(line);
  VectorXd y(problem.num_scalars());
  for (int k = 0; k < y.size(); ++k) {
    if (!(first >> y(k))) ADD_FAILURE() << "short y line in " << out << ": " << line;
  }
  std::remove(dat.c_str());
  std::remove(out.c_str());
  return problem.objective().dot(y) + problem.objective_constant();
}

// (e) The margin problem on random polytopes: the library's CSDP optimum
// equals the `csdp` program's on the SDPA export to 1e-6 relative.
TEST(CsdpSolverTest, MarginProblemAgreesWithCsdpBinaryOnSdpaExport) {
  ASSERT_EQ(access("/usr/bin/csdp", X_OK), 0) << "the csdp program (coinor-csdp) is required";
  std::mt19937 rng(20261214);
  for (const auto& [n, N] : std::vector<std::pair<int, int>>{{2, 2}, {3, 4}, {5, 10}}) {
    auto mp = MakeMarginProblem(RandomStablePolytope(n, N, rng));
    const LmiSolution sol = SolveWithCsdp(mp->problem);
    ASSERT_EQ(sol.status, SolverStatus::kSolved) << sol.raw_status;
    double binary_seconds = 0.0;
    const double binary = CsdpBinaryOptimum(mp->problem, "margin", &binary_seconds);
    const double t = sol.x(mp->problem.variable(mp->t).offset);
    EXPECT_GT(t, 0.0);  // the vertices share P0, so the margin is positive
    EXPECT_NEAR(sol.primal_objective, binary, 1e-6 * std::max(1.0, std::abs(binary)))
        << "n = " << n << ", N = " << N;
    EXPECT_NEAR(sol.primal_objective, sol.dual_objective, 1e-6 * std::max(1.0, std::abs(binary)));
    std::cout << "[csdp] margin n=" << n << " N=" << N << ": library " << sol.primal_objective
              << " (" << sol.seconds << " s), csdp binary " << binary << " (" << binary_seconds
              << " s incl. process start), |diff| = " << std::abs(sol.primal_objective - binary)
              << "\n";
  }
}

// (f) Random stable polytopes: min tr P s.t. -(A_i'P + PA_i) >= 0.1 I,
// P >= I. CSDP's x must pass an independent eigenvalue check of every LMI:
// lambda_min(F(x) - m I) >= -1e-7 * max(1, |F(x)|) (CSDP's relative dual
// infeasibility at termination is below 1e-8).
TEST(CsdpSolverTest, RandomStablePolytopesPassEigenvalueCheck) {
  std::mt19937 rng(7);
  int solved = 0;
  for (int n = 2; n <= 6; ++n) {
    for (int N : {2, 5, 10}) {
      const std::vector<MatrixXd> vertices = RandomStablePolytope(n, N, rng);
      LmiProblem problem;
      const VariableId pv = problem.AddSymmetric("P", n);
      const LmiExpression P = problem.Var(pv);
      const MatrixXd I = MatrixXd::Identity(n, n);
      for (std::size_t i = 0; i < vertices.size(); ++i) {
        const MatrixXd At = vertices[i].transpose();
        problem.AddLmi("vertex_" + std::to_string(i), -(At * P + P * vertices[i]), 0.1);
      }
      problem.AddLmi("P_ge_I", P, 1.0);
      problem.SetObjective(problem.TraceFunctional(pv, I));
      const LmiSolution sol = SolveWithCsdp(problem);
      ASSERT_EQ(sol.status, SolverStatus::kSolved) << "n = " << n << ", N = " << N;
      double scale = 1.0;
      for (const LmiConstraint& lmi : problem.lmis()) {
        scale = std::max(scale, problem.Evaluate(lmi.F, sol.x).cwiseAbs().maxCoeff());
      }
      EXPECT_GE(MinLmiEigenvalue(problem, sol.x), -1e-7 * scale) << "n = " << n << ", N = " << N;
      ++solved;
    }
  }
  EXPECT_EQ(solved, 15);
}

// A param.csdp in the working directory (here: maxiter 1, printlevel 3) must
// not change our solve, and nothing is printed unless options.verbose.
TEST(CsdpSolverTest, IgnoresParamFileInWorkingDirectoryAndIsQuiet) {
  char cwd[4096];
  ASSERT_NE(getcwd(cwd, sizeof(cwd)), nullptr);
  std::string dir = ::testing::TempDir() + "/csdp_param_XXXXXX";
  ASSERT_NE(mkdtemp(dir.data()), nullptr);
  {
    std::ofstream param(dir + "/param.csdp");
    param << "axtol=1.0e-8\natytol=1.0e-8\nobjtol=1.0e-8\npinftol=1.0e8\ndinftol=1.0e8\n"
             "maxiter=1\nminstepfrac=0.90\nmaxstepfrac=0.97\nminstepp=1.0e-8\n"
             "minstepd=1.0e-8\nusexzgap=1\ntweakgap=0\naffine=0\nprintlevel=3\n"
             "perturbobj=1\nfastmode=0\n";
  }
  ASSERT_EQ(chdir(dir.c_str()), 0);
  MatrixXd A(2, 2);
  A << 0, 1, -2, -3;
  auto lp = MakeLyapunovTraceProblem(A);
  ::testing::internal::CaptureStdout();
  const LmiSolution sol = SolveWithCsdp(lp->problem);
  const std::string printed = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(chdir(cwd), 0);
  std::remove((dir + "/param.csdp").c_str());
  rmdir(dir.c_str());
  EXPECT_EQ(sol.status, SolverStatus::kSolved) << sol.raw_status;
  EXPECT_GT(sol.iterations, 1);
  EXPECT_EQ(printed, "");
}

TEST(CsdpSolverTest, IterationLimitIsReported) {
  std::mt19937 rng(3);
  auto mp = MakeMarginProblem(RandomStablePolytope(4, 5, rng));
  LmiSolveOptions options;
  options.max_iterations = 2;
  const LmiSolution sol = SolveWithCsdp(mp->problem, options);
  EXPECT_EQ(sol.status, SolverStatus::kIterationLimit) << sol.raw_status;
}

// A time limit shorter than one iteration stops CSDP at its first
// user_exit() call (our replacement): the status is kTimeLimit.
TEST(CsdpSolverTest, TimeLimitIsReported) {
  std::mt19937 rng(5);
  auto mp = MakeMarginProblem(RandomStablePolytope(4, 5, rng));
  LmiSolveOptions options;
  options.time_limit_seconds = 1e-12;
  const LmiSolution sol = SolveWithCsdp(mp->problem, options);
  EXPECT_EQ(sol.status, SolverStatus::kTimeLimit) << sol.raw_status;
  EXPECT_EQ(sol.iterations, 1);
}

TEST(CsdpSolverTest, InvalidOptionsThrow) {
  MatrixXd A(2, 2);
  A << 0, 1, -2, -3;
  auto lp = MakeLyapunovTraceProblem(A);
  using testing_support::InputErrorOf;
  LmiSolveOptions bad_iterations;
  bad_iterations.max_iterations = 0;
  EXPECT_THAT(InputErrorOf([&] { SolveWithCsdp(lp->problem, bad_iterations); }),
              ::testing::HasSubstr("max_iterations"));
  LmiSolveOptions bad_tolerance;
  bad_tolerance.tolerance = std::nan("");
  EXPECT_THAT(InputErrorOf([&] { SolveWithCsdp(lp->problem, bad_tolerance); }),
              ::testing::HasSubstr("tolerance"));
  LmiSolveOptions bad_time;
  bad_time.time_limit_seconds = -1.0;
  EXPECT_THAT(InputErrorOf([&] { SolveWithCsdp(lp->problem, bad_time); }),
              ::testing::HasSubstr("time_limit_seconds"));
}

// Solves from several threads at once give the results of one thread
// (calls into CSDP are serialised).
TEST(CsdpSolverTest, ConcurrentSolvesAgreeWithSequential) {
  std::mt19937 rng(11);
  std::vector<std::unique_ptr<MarginProblem>> problems;
  for (int i = 0; i < 4; ++i)
    problems.push_back(MakeMarginProblem(RandomStablePolytope(3, 6, rng)));
  std::vector<double> sequential;
  for (const auto& mp : problems) sequential.push_back(SolveWithCsdp(mp->problem).primal_objective);
  std::vector<double> concurrent(problems.size());
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    threads.emplace_back(
        [&, i] { concurrent[i] = SolveWithCsdp(problems[i]->problem).primal_objective; });
  }
  for (std::thread& th : threads) th.join();
  for (std::size_t i = 0; i < problems.size(); ++i) {
    // The same deterministic algorithm on the same data: bit-identical.
    EXPECT_EQ(concurrent[i], sequential[i]) << i;
  }
}

}  // namespace
}  // namespace lpv
