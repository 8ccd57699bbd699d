// Tests of phase 1's epigraph split (solvers/ipopt/epigraph_split.h): which
// scalars can make their blocks positive definite on their own, the shift
// that puts those blocks inside by a margin, and, through the Ipopt backend,
// that leaving them out of phase 1 changes no optimum and no verdict.
//
// Tolerances: the shift is one generalized eigenvalue problem of a 3x3 or
// 4x4 pencil, so the shifted blocks' least eigenvalue is compared with tau at
// 1e-10 relative. Optima are compared with CSDP and with the solve without
// the split at 1e-6 relative, the benchmark's agreement (both Ipopt runs stop
// at duality gap 1e-8 relative).
#include "solvers/ipopt/epigraph_split.h"

#include <gtest/gtest.h>

#include <iostream>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/lmi/lmi_problem.h"
#include "lpv/lmi/reduced_problem.h"
#include "lpv/lmi/verdict.h"
#include "solvers/ipopt/ipopt_options.h"
#include "tests/support/lmi_test_problems.h"

namespace lpv::ipopt_internal {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

std::vector<int> AllScalars(const ReducedProblem& rp) {
  std::vector<int> v(static_cast<std::size_t>(rp.num_reduced));
  for (int j = 0; j < rp.num_reduced; ++j) v[static_cast<std::size_t>(j)] = j;
  return v;
}

std::vector<int> AllBlocks(const ReducedProblem& rp) {
  std::vector<int> b(rp.blocks.size());
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = static_cast<int>(i);
  return b;
}

double LeastEigenvalue(const MatrixXd& G) {
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(G, Eigen::EigenvaluesOnly).eigenvalues()(0);
}

// The margin problem max t s.t. -(A_i'P + PA_i) >= t I, I <= P <= 100 I,
// t <= 1: t is the only epigraph scalar (coefficient -I in the vertex
// blocks, -1 in t <= 1), P's entries are not (their coefficients are
// indefinite or singular), so the vertex blocks and t <= 1 are dropped and
// phase 1 keeps the two bounds on P with P's scalars.
TEST(EpigraphSplitTest, MarginProblemDropsTheBlocksOfT) {
  const auto mp = testing::MakeMarginProblem(testing::RandomPolytope(3, 4, 0.5, 0.3, 11), 100.0,
                                             LmiRole::kSampled);
  const ReducedProblem rp = ReduceProblem(mp->problem);
  const EpigraphSplit split = SplitEpigraph(rp, AllScalars(rp), AllBlocks(rp));
  const int t = mp->problem.variable(mp->t).offset;
  VectorXd expected = VectorXd::Zero(rp.num_reduced);
  expected(t) = -1.0;  // no equalities: reduced scalars are the problem's
  EXPECT_EQ(split.direction, expected);
  // Every block with t is dropped, every other one kept.
  ASSERT_EQ(split.dropped_blocks.size() + split.kept_blocks.size(), rp.blocks.size());
  for (int b : split.dropped_blocks) {
    const auto& vars = rp.blocks[static_cast<std::size_t>(b)].vars;
    EXPECT_NE(std::find(vars.begin(), vars.end(), t), vars.end()) << mp->problem.lmis()[b].name;
  }
  for (int b : split.kept_blocks) {
    const auto& vars = rp.blocks[static_cast<std::size_t>(b)].vars;
    EXPECT_EQ(std::find(vars.begin(), vars.end(), t), vars.end()) << mp->problem.lmis()[b].name;
  }
  EXPECT_EQ(split.dropped_blocks.size(), 5u);  // four vertices and t <= 1
  const int p_scalars = mp->problem.variable(mp->P).num_scalars;
  EXPECT_EQ(static_cast<int>(split.kept_vars.size()), p_scalars);
  EXPECT_EQ(std::find(split.kept_vars.begin(), split.kept_vars.end(), t), split.kept_vars.end());
}

// Scalars that must not be taken: a coefficient that is semidefinite but
// singular (gamma in diag(0, gamma) - M), one definite with opposite signs in
// two blocks, and one outside the given set of scalars.
TEST(EpigraphSplitTest, OnlyDefiniteCoefficientsOfOneSignQualify) {
  LmiProblem problem;
  const VariableId g = problem.AddScalar("gamma");
  const VariableId s = problem.AddScalar("s");
  const VariableId u = problem.AddScalar("u");
  const VariableId x = problem.AddSymmetric("X", 2);
  MatrixXd E(2, 2);
  E << 0, 0, 0, 1;
  const MatrixXd I = MatrixXd::Identity(2, 2);
  problem.AddLmi("singular", problem.Scaled(g, E) - problem.Var(x));
  problem.AddLmi("s up", problem.Scaled(s, I) - problem.Var(x));
  problem.AddLmi("s down", LmiExpression::Constant(3.0 * I) - problem.Scaled(s, I));
  problem.AddLmi("u", problem.Scaled(u, I) + problem.Var(x));
  // Positive diagonal but indefinite (eigenvalues 3 and -1): passes the
  // diagonal pre-test, fails the eigenvalue test.
  const VariableId w = problem.AddScalar("w");
  MatrixXd J(2, 2);
  J << 1, 2, 2, 1;
  problem.AddLmi("w", problem.Scaled(w, J) - problem.Var(x));
  const ReducedProblem rp = ReduceProblem(problem);
  // u is definite (+I in its only block), but left out of the scalars here.
  std::vector<int> vars = AllScalars(rp);
  const int u_index = problem.variable(u).offset;
  vars.erase(std::find(vars.begin(), vars.end(), u_index));
  const EpigraphSplit split = SplitEpigraph(rp, vars, AllBlocks(rp));
  EXPECT_TRUE(split.direction.isZero()) << split.direction.transpose();
  EXPECT_TRUE(split.dropped_blocks.empty());
  EXPECT_EQ(split.kept_blocks.size(), 5u);
  // With u among the scalars, its block is dropped, and X's scalars stay
  // (they appear in the kept blocks).
  const EpigraphSplit with_u = SplitEpigraph(rp, AllScalars(rp), AllBlocks(rp));
  EXPECT_EQ(with_u.direction(u_index), 1.0);
  EXPECT_EQ(with_u.direction.cwiseAbs().sum(), 1.0);
  ASSERT_EQ(with_u.dropped_blocks, std::vector<int>{3});
  EXPECT_EQ(with_u.kept_vars.size(), 6u);  // gamma, s, w, X's three
}

// EpigraphShift puts the tightest dropped block at least eigenvalue tau
// exactly, from a point where the blocks are infeasible and from one where
// they are far inside (the shift is then negative), with a non-identity
// coefficient (2 t I in one block, t in another).
TEST(EpigraphSplitTest, ShiftPutsTheTightestDroppedBlockAtTau) {
  LmiProblem problem;
  const VariableId t = problem.AddScalar("t");
  const VariableId x = problem.AddSymmetric("X", 3);
  MatrixXd N(3, 3);
  N << 2, 1, 0, 1, -1, 0.5, 0, 0.5, 1;
  const MatrixXd I = MatrixXd::Identity(3, 3);
  MatrixXd D = I;
  D(0, 0) = 2.0;
  D(2, 2) = 0.5;
  problem.AddLmi("N - X - t D", LmiExpression::Constant(N) - problem.Var(x) -
                                    problem.Scaled(t, D));
  problem.AddLmi("X - 2 t I", problem.Var(x) - problem.Scaled(t, 2.0 * I));
  problem.AddLmi("X bound", LmiExpression::Constant(4.0 * I) - problem.Var(x));
  const ReducedProblem rp = ReduceProblem(problem);
  const EpigraphSplit split = SplitEpigraph(rp, AllScalars(rp), AllBlocks(rp));
  const int ti = problem.variable(t).offset;
  ASSERT_EQ(split.direction(ti), -1.0);
  ASSERT_EQ(split.dropped_blocks.size(), 2u);
  for (double t0 : {5.0, -40.0}) {
    VectorXd z = VectorXd::Zero(rp.num_reduced);
    problem.SetVariableValue(x, I, &z);
    z(ti) = t0;
    for (double tau : {0.1, 3.0}) {
      const double s = EpigraphShift(rp, split, z, tau);
      ASSERT_TRUE(std::isfinite(s));
      const VectorXd zs = z + s * split.direction;
      double least = std::numeric_limits<double>::infinity();
      for (int b : split.dropped_blocks) {
        least = std::min(least, LeastEigenvalue(rp.BlockValue(b, zs)));
      }
      EXPECT_NEAR(least, tau, 1e-10 * std::max(1.0, std::abs(t0))) << "t0 " << t0;
      EXPECT_EQ(s > 0.0, t0 > 0.0) << "t0 " << t0 << ", s " << s;
    }
  }
  VectorXd bad = VectorXd::Zero(rp.num_reduced);
  bad(0) = std::nan("");
  EXPECT_TRUE(std::isnan(EpigraphShift(rp, split, bad, 0.1)));
}

// Through the backend: with and without the split, the same optima (CSDP's)
// and verdicts on margin problems that are certified and not certified, and
// a verified infeasibility certificate when the kept blocks are infeasible
// (I <= P <= 0.5 I with t free): the certificate has zero multipliers on the
// dropped blocks and must pass the independent check.
TEST(EpigraphSplitTest, SolverAgreesWithAndWithoutTheSplit) {
  IpoptExperimentOptions off;
  off.phase1_epigraph_split = false;
  int with_iterations = 0, without_iterations = 0;
  for (unsigned seed : {1u, 2u, 3u}) {
    for (double shift : {0.5, -0.5}) {
      const auto mp = testing::MakeMarginProblem(testing::RandomPolytope(4, 6, shift, 0.3, seed),
                                                 100.0, LmiRole::kSampled);
      const LmiSolution with = MakeIpoptSolver()->Solve(mp->problem, {});
      const LmiSolution without = MakeIpoptSolverWith({}, off)->Solve(mp->problem, {});
      const LmiSolution cs = MakeCsdpSolver()->Solve(mp->problem, {});
      ASSERT_EQ(with.status, SolverStatus::kSolved) << with.raw_status;
      ASSERT_EQ(without.status, SolverStatus::kSolved) << without.raw_status;
      ASSERT_EQ(cs.status, SolverStatus::kSolved) << cs.raw_status;
      EXPECT_NE(with.raw_status.find("epigraph blocks"), std::string::npos) << with.raw_status;
      // The split itself carried the solve (no fall-back to every block).
      EXPECT_EQ(with.raw_status.find("phase 1 again with every block"), std::string::npos)
          << with.raw_status;
      EXPECT_EQ(without.raw_status.find("epigraph blocks"), std::string::npos);
      with_iterations += with.iterations;
      without_iterations += without.iterations;
      const double scale = 1.0 + std::abs(cs.primal_objective);
      EXPECT_NEAR(with.primal_objective, cs.primal_objective, 1e-6 * scale) << "seed " << seed;
      EXPECT_NEAR(without.primal_objective, cs.primal_objective, 1e-6 * scale) << "seed " << seed;
      // Feasible to the path's final gap (1e-8 relative) times the scale.
      EXPECT_GT(testing::MinLmiEigenvalue(mp->problem, with.x), -1e-7);
    }
  }
  // The split must not cost iterations over these six (measured:
  // docs/ipopt_backend.md, "Figures the code comments point to").
  EXPECT_LT(with_iterations, without_iterations);
  std::cout << "[epigraph split] six margin problems: " << without_iterations
            << " Ipopt iterations without the split, " << with_iterations << " with\n";
  LmiProblem problem;
  const VariableId pv = problem.AddSymmetric("P", 2);
  const VariableId tv = problem.AddScalar("t");
  const LmiExpression P = problem.Var(pv);
  const MatrixXd I = MatrixXd::Identity(2, 2);
  MatrixXd A(2, 2);
  A << -1, 2, 0, -1;
  problem.AddLmi("lyapunov", -(A.transpose() * P + P * A) - problem.Scaled(tv, I));
  problem.AddLmi("P >= I", P - LmiExpression::Constant(I));
  problem.AddLmi("P <= I/2", LmiExpression::Constant(0.5 * I) - P);
  VectorXd c = VectorXd::Zero(problem.num_scalars());
  c(problem.variable(tv).offset) = -1.0;
  problem.SetObjective(c);
  const LmiSolution sol = MakeIpoptSolver()->Solve(problem, {});
  EXPECT_EQ(sol.status, SolverStatus::kPrimalInfeasible) << sol.raw_status;
  EXPECT_NE(sol.raw_status.find("epigraph blocks"), std::string::npos) << sol.raw_status;
  const VerdictReport v = Verify(problem, sol);
  EXPECT_EQ(v.verdict, Verdict::kInfeasible) << v.summary;
  EXPECT_TRUE(v.certificate.passed) << v.certificate.reason;
}

// Every block dropped (max t s.t. S - t I >= 0, S indefinite so that the
// start t = 0 is outside): no phase 1 at all, and the optimum is the least
// eigenvalue of S.
TEST(EpigraphSplitTest, ProblemOfOnlyEpigraphBlocks) {
  MatrixXd S(3, 3);
  S << 1, 2, 0, 2, 1, 1, 0, 1, -1;
  ASSERT_LT(LeastEigenvalue(S), -0.5);
  LmiProblem problem;
  const VariableId tv = problem.AddScalar("t");
  problem.AddLmi("S - tI",
                 LmiExpression::Constant(S) - problem.Scaled(tv, MatrixXd::Identity(3, 3)));
  VectorXd c = VectorXd::Zero(problem.num_scalars());
  c(problem.variable(tv).offset) = -1.0;
  problem.SetObjective(c);
  const LmiSolution sol = MakeIpoptSolver()->Solve(problem, {});
  ASSERT_EQ(sol.status, SolverStatus::kSolved) << sol.raw_status;
  EXPECT_NE(sol.raw_status.find("phase 1 without 1 epigraph blocks"), std::string::npos)
      << sol.raw_status;
  // Tolerance 1e-7: the solve's duality gap is 1e-8 relative to 1 + |t*|.
  EXPECT_NEAR(-sol.primal_objective, LeastEigenvalue(S), 1e-7);
}

// A strictly feasible warm start of a feasibility problem comes back as it
// was, with the split on as with it off (phase 1 is not run).
TEST(EpigraphSplitTest, StrictlyFeasibleStartIsReturnedUnchanged) {
  const auto mp = testing::MakeMarginProblem(testing::RandomPolytope(3, 4, 0.5, 0.3, 5), 100.0,
                                             LmiRole::kSampled);
  LmiProblem& problem = mp->problem;
  problem.SetObjective(VectorXd::Zero(problem.num_scalars()));
  LmiSolution start;
  start.x = VectorXd::Zero(problem.num_scalars());
  problem.SetVariableValue(mp->P, 10.0 * MatrixXd::Identity(3, 3), &start.x);
  start.x(problem.variable(mp->t).offset) = -1e3;
  ASSERT_GT(testing::MinLmiEigenvalue(problem, start.x), 1.0);
  LmiSolveOptions o;
  o.warm_start = &start;
  IpoptExperimentOptions off;
  off.phase1_epigraph_split = false;
  const LmiSolution with = MakeIpoptSolver()->Solve(problem, o);
  const LmiSolution without = MakeIpoptSolverWith({}, off)->Solve(problem, o);
  ASSERT_EQ(with.status, SolverStatus::kSolved) << with.raw_status;
  ASSERT_EQ(without.status, SolverStatus::kSolved) << without.raw_status;
  EXPECT_EQ(with.x, without.x);
  EXPECT_EQ(with.x, start.x);
  EXPECT_NE(with.raw_status.find("start strictly feasible"), std::string::npos) << with.raw_status;
}

// With an equality (P_01 = 0.3) the reduced scalars are combinations of the
// problem's; whether or not t survives as an epigraph scalar there, the
// optimum is CSDP's (1e-6 relative, as above).
TEST(EpigraphSplitTest, EqualityConstrainedProblemAgreesWithCsdp) {
  const auto mp = testing::MakeMarginProblem(testing::RandomPolytope(3, 5, 0.5, 0.3, 9), 100.0,
                                             LmiRole::kSampled);
  LmiProblem& problem = mp->problem;
  const MatrixXd e0 = MatrixXd::Identity(3, 3).row(0), e1 = MatrixXd::Identity(3, 3).col(1);
  problem.AddEquality("P01 = 0.3", e0 * problem.Var(mp->P) * e1 -
                                       LmiExpression::Constant(MatrixXd::Constant(1, 1, 0.3)));
  const LmiSolution with = MakeIpoptSolver()->Solve(problem, {});
  const LmiSolution cs = MakeCsdpSolver()->Solve(problem, {});
  ASSERT_EQ(with.status, SolverStatus::kSolved) << with.raw_status;
  ASSERT_EQ(cs.status, SolverStatus::kSolved) << cs.raw_status;
  EXPECT_NEAR(with.primal_objective, cs.primal_objective,
              1e-6 * (1.0 + std::abs(cs.primal_objective)));
  EXPECT_NEAR(problem.VariableValue(mp->P, with.x)(0, 1), 0.3, 1e-8);
}

}  // namespace
}  // namespace lpv::ipopt_internal
