// Tests of the Ipopt backend (solvers/ipopt) on problems with known answers,
// against the CSDP backend (the second opinion), and of its statuses.
//
// Every verdict below comes from lpv/lmi/verdict.h (the independent
// eigenvalue and certificate checks), never from the solver's status.
//
// Tolerances. The barrier path stops when the duality gap of its
// Newton-corrected duals is below the solve tolerance (1e-8 relative). Optima
// are compared with
// CSDP (itself 1e-8) to 1e-6 relative: the benchmark's agreement goal, two
// orders above either solver's tolerance, and far below the O(1) error of a
// wrong formulation.
#include "lpv/lmi/ipopt_solver.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "lpv/core/error.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/lmi_problem.h"
#include "lpv/lmi/lmi_solver.h"
#include "lpv/lmi/verdict.h"
#include "tests/support/input_error_of.h"
#include "solvers/ipopt/ipopt_options.h"
#include "tests/support/lmi_test_problems.h"

namespace lpv {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using ipopt_internal::IpoptExperimentOptions;
using ipopt_internal::IpoptFormulation;
using ipopt_internal::IpoptFormulationName;
using ipopt_internal::MakeIpoptSolverWith;
using testing::LyapunovSolution;
using testing::MakeMarginProblem;
using testing::MinLmiEigenvalue;
using testing::RandomPolytope;

LmiSolution SolveIpopt(const LmiProblem& problem, IpoptFormulation f,
                       LmiSolveOptions options = {}) {
  IpoptExperimentOptions e;
  e.formulation = f;
  return MakeIpoptSolverWith({}, e)->Solve(problem, options);
}

class IpoptFormulationTest : public ::testing::TestWithParam<IpoptFormulation> {};

INSTANTIATE_TEST_SUITE_P(Formulations, IpoptFormulationTest,
                         ::testing::Values(IpoptFormulation::kBarrier, IpoptFormulation::kPivots),
                         [](const ::testing::TestParamInfo<IpoptFormulation>& param_info) {
                           return std::string(IpoptFormulationName(param_info.param));
                         });

TEST(IpoptSolverTest, NamesAndDefaults) {
  EXPECT_EQ(MakeIpoptSolver()->name(), "ipopt-barrier");
  IpoptExperimentOptions e;
  e.formulation = IpoptFormulation::kPivots;
  EXPECT_EQ(MakeIpoptSolverWith({}, e)->name(), "ipopt-pivots");
  EXPECT_TRUE(MakeIpoptSolver()->available());
}

// min tr P s.t. A'P + PA <= -I, P >= 0. Every feasible P equals
// int e^{A't} Q e^{At} dt with Q >= I, so P >= P_L (the solution of
// A'P + PA = -I) and tr P >= tr P_L, with equality only at P_L: the optimum
// is P_L, and ||P - P_L||_2 <= tr(P - P_L).
TEST_P(IpoptFormulationTest, SingleStableMatrixGivesLyapunovSolution) {
  MatrixXd A(2, 2);
  A << 0, 1, -2, -3;
  LmiProblem problem;
  const VariableId pv = problem.AddSymmetric("P", 2);
  const LmiExpression P = problem.Var(pv);
  const MatrixXd I = MatrixXd::Identity(2, 2);
  problem.AddLmi("lyapunov", -(A.transpose() * P + P * A) - LmiExpression::Constant(I));
  problem.AddLmi("P_psd", P);
  problem.SetObjective(problem.TraceFunctional(pv, I));
  const LmiSolution sol = SolveIpopt(problem, GetParam());
  ASSERT_EQ(sol.status, SolverStatus::kSolved) << sol.raw_status;
  const MatrixXd PL = LyapunovSolution(A, I);
  ASSERT_LT((A.transpose() * PL + PL * A + I).norm(), 1e-12);
  const MatrixXd Ps = problem.VariableValue(pv, sol.x);
  EXPECT_LT((Ps - PL).cwiseAbs().maxCoeff(), 1e-6) << "P =\n" << Ps << "\nP_L =\n" << PL;
  EXPECT_NEAR(sol.primal_objective, PL.trace(), 1e-6 * PL.trace());
  EXPECT_NEAR(sol.dual_objective, PL.trace(), 1e-6 * PL.trace());
  EXPECT_GT(sol.iterations, 0);
  std::cout << "[" << sol.solver << "] Lyapunov 2x2: max |P - P_L| = "
            << (Ps - PL).cwiseAbs().maxCoeff() << ", " << sol.iterations << " iterations in "
            << sol.subproblems << " Ipopt calls, " << sol.seconds << " s\n";
}

// A'P + PA <= -I with P >= I implies A Hurwitz; A has the eigenvalue +1.
TEST_P(IpoptFormulationTest, UnstableMatrixIsInfeasibleWithVerifiedCertificate) {
  MatrixXd A(2, 2);
  A << 1, 1, 0, -2;
  LmiProblem problem;
  const VariableId pv = problem.AddSymmetric("P", 2);
  const LmiExpression P = problem.Var(pv);
  const MatrixXd I = MatrixXd::Identity(2, 2);
  problem.AddLmi("lyapunov", -(A.transpose() * P + P * A) - LmiExpression::Constant(I));
  problem.AddLmi("P_ge_I", P - LmiExpression::Constant(I));
  const LmiSolution sol = SolveIpopt(problem, GetParam());
  EXPECT_EQ(sol.status, SolverStatus::kPrimalInfeasible) << sol.raw_status;
  const VerdictReport v = Verify(problem, sol);
  EXPECT_EQ(v.verdict, Verdict::kInfeasible) << v.summary;
  EXPECT_TRUE(v.certificate.passed) << v.certificate.reason;
  std::cout << "[" << sol.solver << "] unstable A: " << v.summary << "\n";
}

// A1 = [[-1, 10], [0, -1]] and A2 = A1' are Hurwitz, but (A1 + A2)/2 has the
// eigenvalue +4: averaging A_i'P + PA_i < 0 would make it Hurwitz, so no
// common quadratic Lyapunov function exists.
TEST_P(IpoptFormulationTest, HurwitzPairWithoutCommonLyapunovFunctionIsInfeasible) {
  MatrixXd A1(2, 2);
  A1 << -1, 10, 0, -1;
  const MatrixXd A2 = A1.transpose();
  ASSERT_NEAR((0.5 * (A1 + A2)).eigenvalues().real().maxCoeff(), 4.0, 1e-12);
  LmiProblem problem;
  const VariableId pv = problem.AddSymmetric("P", 2);
  const LmiExpression P = problem.Var(pv);
  const MatrixXd I = MatrixXd::Identity(2, 2);
  for (const MatrixXd& A : {A1, A2}) {
    problem.AddLmi("vertex", -(A.transpose() * P + P * A) - LmiExpression::Constant(I));
  }
  problem.AddLmi("P_ge_I", P - LmiExpression::Constant(I));
  const LmiSolution sol = SolveIpopt(problem, GetParam());
  const VerdictReport v = Verify(problem, sol);
  // Never a wrong verdict; the default formulation must also find the
  // certificate. (The pivot formulation ends this phase 1 with
  // Invalid_Number_Detected at t* = -1.0 and unusable multipliers: unknown.)
  EXPECT_NE(v.verdict, Verdict::kFeasible) << v.summary;
  if (GetParam() == IpoptFormulation::kBarrier) {
    EXPECT_EQ(v.verdict, Verdict::kInfeasible) << v.summary << " / " << sol.raw_status;
  }
  // Frozen stability alone would have said "stable": the certificate is the
  // only thing that can say otherwise.
  EXPECT_LT(A1.eigenvalues().real().maxCoeff(), 0.0);
}

// A stable pair with a common P: the verdict is feasible with a positive slack.
TEST_P(IpoptFormulationTest, StablePolytopeIsFeasible) {
  const std::vector<MatrixXd> As = RandomPolytope(3, 4, 1.0, 0.1, 7);
  LmiProblem problem;
  const VariableId pv = problem.AddSymmetric("P", 3);
  const LmiExpression P = problem.Var(pv);
  const MatrixXd I = MatrixXd::Identity(3, 3);
  for (const MatrixXd& A : As) problem.AddLmi("vertex", -(A.transpose() * P + P * A), 1.0);
  problem.AddLmi("P_ge_I", P, 1.0);
  const LmiSolution sol = SolveIpopt(problem, GetParam());
  EXPECT_EQ(sol.status, SolverStatus::kSolved) << sol.raw_status;
  const VerdictReport v = Verify(problem, sol);
  EXPECT_EQ(v.verdict, Verdict::kFeasible) << v.summary;
  EXPECT_GT(v.feasibility.worst_slack, 0.0);
}

// Exactly on the boundary: A = [[0, 2], [-2, 0]] is marginally stable,
// A'P + PA = 0 at P = I, and no P >= I gives A'P + PA < 0 (the trace of
// A'P + PA is 0 for every symmetric P... since tr(A'P + PA) = 2 tr(PA) = 0
// for skew A). So {P >= I, -(A'P + PA) >= 0} is non-empty without interior:
// neither "feasible" (no strictly interior point) nor "infeasible" (a point
// exists) is true of the strict problem. The verdict must be unknown.
TEST_P(IpoptFormulationTest, BoundaryProblemNeverGetsAWrongVerdict) {
  MatrixXd A(2, 2);
  A << 0, 2, -2, 0;
  LmiProblem problem;
  const VariableId pv = problem.AddSymmetric("P", 2);
  const LmiExpression P = problem.Var(pv);
  const MatrixXd I = MatrixXd::Identity(2, 2);
  problem.AddLmi("lyapunov", -(A.transpose() * P + P * A));
  problem.AddLmi("P_ge_I", P - LmiExpression::Constant(I));
  const LmiSolution sol = SolveIpopt(problem, GetParam());
  const VerdictReport v = Verify(problem, sol);
  EXPECT_EQ(v.verdict, Verdict::kUnknown) << v.summary << " / " << sol.raw_status;
  // The same for CSDP.
  const LmiSolution cs = MakeCsdpSolver()->Solve(problem, {});
  EXPECT_EQ(Verify(problem, cs).verdict, Verdict::kUnknown);
}

// Random common-Lyapunov margin problems: optima agree with CSDP to 1e-6
// relative (absolute where |t*| < 1), and so do the signs of t* (the
// verdicts of the stability question).
TEST(IpoptSolverTest, RandomMarginProblemsAgreeWithCsdp) {
  int compared = 0;
  for (int n : {2, 3, 5}) {
    for (int N : {2, 6, 20}) {
      for (double shift : {0.5, 0.05}) {
        const auto mp = MakeMarginProblem(
            RandomPolytope(n, N, shift, 0.3, static_cast<std::uint32_t>(100 * n + N)), 100.0,
            LmiRole::kSampled);
        const LmiSolution ip = MakeIpoptSolver()->Solve(mp->problem, {});
        const LmiSolution cs = MakeCsdpSolver()->Solve(mp->problem, {});
        ASSERT_EQ(cs.status, SolverStatus::kSolved) << cs.raw_status;
        ASSERT_EQ(ip.status, SolverStatus::kSolved) << ip.raw_status;
        const double scale = std::max(1.0, std::abs(cs.primal_objective));
        EXPECT_NEAR(ip.primal_objective, cs.primal_objective, 1e-6 * scale)
            << "n " << n << " N " << N << " shift " << shift << ": " << ip.raw_status;
        // The point returned is feasible to the solve tolerance.
        EXPECT_GT(MinLmiEigenvalue(mp->problem, ip.x), -1e-7);
        // The Newton-corrected duals are positive semidefinite and their
        // dual value closes the gap to the solve tolerance (1e-8 relative,
        // checked at 1e-6 as the optima above).
        ASSERT_EQ(ip.lmi_duals.size(), mp->problem.lmis().size());
        for (const MatrixXd& Z : ip.lmi_duals) {
          EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(Z).eigenvalues()(0),
                    -1e-12 * std::max(1.0, Z.norm()));
        }
        EXPECT_NEAR(ip.dual_objective, ip.primal_objective, 1e-6 * scale);
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 18);
}

// n = 16, two vertices (5 LMIs of size 16, 137 scalars): below mu ~ 1e-8 the
// barrier's Hessian (condition cond(G)^2) defeated Ipopt's Newton steps and
// the solve ran into the iteration limit; with the Newton-decrement centring
// test it converges. CSDP reaches the same optimum only to ~3e-7 here
// (its own primal and dual values differ by that; its primal point is
// infeasible by 1.6e-7), so the comparison is at 1e-6 relative.
TEST(IpoptSolverTest, SixteenStatesTwoVerticesConverges) {
  const auto mp =
      MakeMarginProblem(RandomPolytope(16, 2, 0.5, 0.3, 16002), 100.0, LmiRole::kSampled);
  const LmiSolution ip = MakeIpoptSolver()->Solve(mp->problem, {});
  const LmiSolution cs = MakeCsdpSolver()->Solve(mp->problem, {});
  ASSERT_EQ(ip.status, SolverStatus::kSolved) << ip.raw_status;
  ASSERT_EQ(cs.status, SolverStatus::kSolved) << cs.raw_status;
  const double scale = 1.0 + std::abs(cs.primal_objective);
  EXPECT_NEAR(ip.primal_objective, cs.primal_objective, 1e-6 * scale);
  EXPECT_NEAR(ip.dual_objective, ip.primal_objective, 1e-6 * scale);
  EXPECT_GT(MinLmiEigenvalue(mp->problem, ip.x), 0.0);
  EXPECT_LT(ip.iterations, 300);
}

// Constraint generation gives the one-shot optimum with fewer LMIs active.
TEST(IpoptSolverTest, ConstraintGenerationMatchesOneShot) {
  const auto mp =
      MakeMarginProblem(RandomPolytope(4, 200, 0.5, 0.3, 11), 100.0, LmiRole::kSampled);
  IpoptBackendOptions all;
  all.constraint_generation.threshold = -1;
  const LmiSolution one = MakeIpoptSolver(all)->Solve(mp->problem, {});
  const LmiSolution cg = MakeIpoptSolver()->Solve(mp->problem, {});
  ASSERT_EQ(one.status, SolverStatus::kSolved) << one.raw_status;
  ASSERT_EQ(cg.status, SolverStatus::kSolved) << cg.raw_status;
  EXPECT_TRUE(one.active_lmis.empty());
  ASSERT_FALSE(cg.active_lmis.empty());
  EXPECT_LT(cg.active_lmis.size(), mp->problem.lmis().size());
  EXPECT_NEAR(cg.primal_objective, one.primal_objective,
              1e-6 * std::max(1.0, std::abs(one.primal_objective)));
  // Every LMI, active or not, holds at the constraint-generation point.
  EXPECT_GT(MinLmiEigenvalue(mp->problem, cg.x), -1e-7);
  std::cout << "[ipopt] N = 200: one-shot " << one.seconds << " s, constraint generation "
            << cg.seconds << " s with " << cg.active_lmis.size() << " of "
            << mp->problem.lmis().size() << " LMIs active\n";
}

// Later constraint-generation rounds start phase 2 on the previous round's
// path: the same optimum (CSDP's, to 1e-6 relative: the solve tolerance is
// 1e-8, CSDP's own primal-dual gap ~1e-7) in fewer Ipopt iterations than
// phase 1 and phase 2 from scratch (measured 228 against 272 at n = 12; here
// the case needs at least two rounds). The instance, seed 6, and why not
// seed 8100: docs/ipopt_backend.md, "Figures the code comments point to".
TEST(IpoptSolverTest, LaterRoundsStartOnThePreviousPath) {
  const auto mp =
      MakeMarginProblem(RandomPolytope(8, 100, 0.5, 0.3, 6), 100.0, LmiRole::kSampled);
  IpoptExperimentOptions scratch;
  scratch.reuse_path = false;
  const LmiSolution cold = MakeIpoptSolverWith({}, scratch)->Solve(mp->problem, {});
  const LmiSolution reuse = MakeIpoptSolver()->Solve(mp->problem, {});
  const LmiSolution cs = MakeCsdpSolver()->Solve(mp->problem, {});
  ASSERT_EQ(cold.status, SolverStatus::kSolved) << cold.raw_status;
  ASSERT_EQ(reuse.status, SolverStatus::kSolved) << reuse.raw_status;
  ASSERT_EQ(cs.status, SolverStatus::kSolved) << cs.raw_status;
  EXPECT_NE(reuse.raw_status.find("round 2"), std::string::npos) << reuse.raw_status;
  EXPECT_NE(reuse.raw_status.find("phase 2 from the last path's point"), std::string::npos)
      << reuse.raw_status;
  EXPECT_EQ(cold.raw_status.find("phase 2 from the last path"), std::string::npos);
  const double scale = 1.0 + std::abs(cs.primal_objective);
  EXPECT_NEAR(reuse.primal_objective, cs.primal_objective, 1e-6 * scale);
  EXPECT_NEAR(cold.primal_objective, cs.primal_objective, 1e-6 * scale);
  EXPECT_GT(MinLmiEigenvalue(mp->problem, reuse.x), -1e-7);
  EXPECT_LT(reuse.iterations, cold.iterations);
  std::cout << "[ipopt] n = 8, N = 100: " << cold.iterations << " Ipopt iterations from scratch, "
            << reuse.iterations << " on the previous path\n";
}

// The early check (IpoptExperimentOptions::early_gap) finds the first round's
// violators on its path, before the path reaches the solve tolerance: the
// same optimum as CSDP and as the check at optima only (1e-6 relative, the
// benchmark's agreement; both Ipopt runs end at duality gap 1e-8), every
// sampled LMI satisfied at the end (the last round is checked at its
// optimum), in fewer Ipopt iterations. With the check off the log has no
// early round, so the test tells the two apart. Instance as above (seed 6:
// 117 against 170 Ipopt iterations with the check at optima only; seed
// 8100 took 166 against 144 once phase 1 left out the epigraph blocks).
TEST(IpoptSolverTest, EarlyCheckFindsViolatorsBeforeTheOptimum) {
  const auto mp =
      MakeMarginProblem(RandomPolytope(8, 100, 0.5, 0.3, 6), 100.0, LmiRole::kSampled);
  IpoptExperimentOptions off;
  off.early_gap = 0.0;
  const LmiSolution late = MakeIpoptSolverWith({}, off)->Solve(mp->problem, {});
  const LmiSolution early = MakeIpoptSolver()->Solve(mp->problem, {});
  const LmiSolution cs = MakeCsdpSolver()->Solve(mp->problem, {});
  ASSERT_EQ(late.status, SolverStatus::kSolved) << late.raw_status;
  ASSERT_EQ(early.status, SolverStatus::kSolved) << early.raw_status;
  ASSERT_EQ(cs.status, SolverStatus::kSolved) << cs.raw_status;
  EXPECT_NE(early.raw_status.find("(early check)"), std::string::npos) << early.raw_status;
  EXPECT_EQ(late.raw_status.find("(early check)"), std::string::npos) << late.raw_status;
  const double scale = 1.0 + std::abs(cs.primal_objective);
  EXPECT_NEAR(early.primal_objective, cs.primal_objective, 1e-6 * scale);
  EXPECT_NEAR(late.primal_objective, cs.primal_objective, 1e-6 * scale);
  EXPECT_GT(MinLmiEigenvalue(mp->problem, early.x), -1e-7);
  // The last round was checked at its optimum and found nothing.
  const std::string last = early.raw_status.substr(early.raw_status.rfind("round "));
  EXPECT_EQ(last.find("(early check)"), std::string::npos) << last;
  EXPECT_NE(last.find(" active, 0 violated"), std::string::npos) << last;
  EXPECT_LT(early.iterations, late.iterations);
  std::cout << "[ipopt] n = 8, N = 100: " << late.iterations
            << " Ipopt iterations with the check at optima only, " << early.iterations
            << " with the early check\n";
}

// A warm start (x and the active set of a previous solve) reaches the same
// optimum.
TEST(IpoptSolverTest, WarmStartReachesTheSameOptimum) {
  const auto mp =
      MakeMarginProblem(RandomPolytope(3, 100, 0.3, 0.3, 5), 100.0, LmiRole::kSampled);
  const LmiSolution cold = MakeIpoptSolver()->Solve(mp->problem, {});
  ASSERT_EQ(cold.status, SolverStatus::kSolved) << cold.raw_status;
  LmiSolveOptions o;
  o.warm_start = &cold;
  const LmiSolution warm = MakeIpoptSolver()->Solve(mp->problem, o);
  ASSERT_EQ(warm.status, SolverStatus::kSolved) << warm.raw_status;
  EXPECT_NEAR(warm.primal_objective, cold.primal_objective,
              1e-6 * std::max(1.0, std::abs(cold.primal_objective)));
  // The active set carried over: no further constraint-generation round
  // added LMIs beyond it.
  EXPECT_EQ(warm.active_lmis.size(), cold.active_lmis.size());
}

// Equalities are eliminated; tr P = n as an equality must give CSDP's optimum.
TEST(IpoptSolverTest, EqualityConstrainedProblemAgreesWithCsdp) {
  const std::vector<MatrixXd> As = RandomPolytope(3, 5, 0.4, 0.3, 3);
  LmiProblem problem;
  const VariableId pv = problem.AddSymmetric("P", 3);
  const VariableId tv = problem.AddScalar("t");
  const LmiExpression P = problem.Var(pv);
  const MatrixXd I = MatrixXd::Identity(3, 3);
  for (const MatrixXd& A : As) {
    problem.AddLmi("vertex", -(A.transpose() * P + P * A) - problem.Scaled(tv, I));
  }
  problem.AddLmi("P >= tI", P - problem.Scaled(tv, I));
  // tr P = 3 written as the 1x1 equality (P00 + P11 + P22 - 3) = 0.
  const MatrixXd e = MatrixXd::Ones(1, 3);
  LmiExpression trace = LmiExpression::Constant(-3.0 * MatrixXd::Ones(1, 1));
  for (int i = 0; i < 3; ++i) {
    MatrixXd ei = MatrixXd::Zero(1, 3);
    ei(0, i) = 1.0;
    trace += ei * P * ei.transpose();
  }
  problem.AddEquality("trace", trace);
  VectorXd c = VectorXd::Zero(problem.num_scalars());
  c(problem.variable(tv).offset) = -1.0;
  problem.SetObjective(c);
  const LmiSolution ip = MakeIpoptSolver()->Solve(problem, {});
  const LmiSolution cs = MakeCsdpSolver()->Solve(problem, {});
  ASSERT_EQ(ip.status, SolverStatus::kSolved) << ip.raw_status;
  ASSERT_EQ(cs.status, SolverStatus::kSolved) << cs.raw_status;
  EXPECT_NEAR(ip.primal_objective, cs.primal_objective, 1e-6);
  EXPECT_NEAR(problem.VariableValue(pv, ip.x).trace(), 3.0, 1e-9);
}

TEST(IpoptSolverTest, IterationLimitIsReported) {
  const auto mp = MakeMarginProblem(RandomPolytope(4, 10, 0.5, 0.3, 1), 100.0, LmiRole::kRequired);
  LmiSolveOptions o;
  o.max_iterations = 3;
  const LmiSolution sol = MakeIpoptSolver()->Solve(mp->problem, o);
  EXPECT_EQ(sol.status, SolverStatus::kIterationLimit) << sol.raw_status;
  EXPECT_LE(sol.iterations, 3 + 1);
}

TEST(IpoptSolverTest, TimeLimitIsReported) {
  const auto mp =
      MakeMarginProblem(RandomPolytope(6, 60, 0.5, 0.3, 2), 100.0, LmiRole::kRequired);
  LmiSolveOptions o;
  o.time_limit_seconds = 1e-4;
  const LmiSolution sol = MakeIpoptSolver()->Solve(mp->problem, o);
  EXPECT_EQ(sol.status, SolverStatus::kTimeLimit) << sol.raw_status;
}

// Data so large that the factorisations overflow: a status, not a crash or
// an exception.
TEST(IpoptSolverTest, OverflowInEvaluationIsANumericalFailure) {
  LmiProblem problem;
  const VariableId pv = problem.AddSymmetric("P", 2);
  MatrixXd A(2, 2);
  A << 1e200, 1e200, 0, -1e200;
  const LmiExpression P = problem.Var(pv);
  problem.AddLmi("huge", -(A.transpose() * P + P * A));
  problem.AddLmi("P", P - LmiExpression::Constant(MatrixXd::Identity(2, 2)));
  const LmiSolution sol = MakeIpoptSolver()->Solve(problem, {});
  EXPECT_EQ(sol.status, SolverStatus::kNumericalFailure) << sol.raw_status;
  EXPECT_NE(Verify(problem, sol).verdict, Verdict::kFeasible);
}

TEST(IpoptSolverTest, UnboundedObjectiveIsDualInfeasible) {
  // min -p s.t. p >= 1: unbounded below.
  LmiProblem problem;
  const VariableId pv = problem.AddScalar("p");
  problem.AddLmi("p >= 1", problem.Var(pv) - LmiExpression::Constant(MatrixXd::Ones(1, 1)));
  problem.SetObjective(-VectorXd::Ones(1));
  const LmiSolution sol = MakeIpoptSolver()->Solve(problem, {});
  EXPECT_EQ(sol.status, SolverStatus::kDualInfeasible) << sol.raw_status;
}

TEST(IpoptSolverTest, ScalarProblemsWithRepeatedAndConstantBlocks) {
  // The box Polya conditions of box_polya_test's scalar closed form at
  // orders D - 2 = 4 and 5: 1e-4 <= p <= 1 (each bound D - 1 times) and
  // -2 b_m p >= t for b_m = -0.3 + m/D - m(m - 1)/(D(D - 1)), m = 0..D,
  // t <= 5.6. The margin form's optimum is t* = -2 max_m b_m: 0 at D = 6
  // (b_3 = 0), 1/35 at p = 1 at D = 7. The feasibility form (p >= 1,
  // -2 b_m p >= 1) at D = 6 holds the block 0 p >= 1 without variables: it
  // once crashed phase 1, which built a stage with no free variable and
  // took the least entry of its empty box-slack vector. It is infeasible.
  for (const int D : {6, 7}) {
    for (const bool margin : {true, false}) {
      LmiProblem problem;
      const VariableId p = problem.AddSymmetric("P", 1);
      VariableId t;
      if (margin) t = problem.AddScalar("t");
      const MatrixXd one = MatrixXd::Ones(1, 1);
      for (int k = 0; k < D - 1; ++k) {
        problem.AddLmi("P >= I/kappa", problem.Var(p) - LmiExpression::Constant((margin ? 1e-4 : 1.0) * one));
        if (margin) problem.AddLmi("P <= I", LmiExpression::Constant(one) - problem.Var(p));
      }
      for (int m = 0; m <= D; ++m) {
        const double b = -0.3 + static_cast<double>(m) / D - static_cast<double>(m * (m - 1)) / (D * (D - 1));
        LmiExpression e = -2.0 * b * problem.Var(p);
        if (margin) e -= problem.Scaled(t, one);
        problem.AddLmi("derivative", e, margin ? 0.0 : 1.0);
      }
      if (margin) {
        problem.AddLmi("t <= cap", LmiExpression::Constant(5.6 * one) - problem.Scaled(t, one));
        VectorXd c = VectorXd::Zero(problem.num_scalars());
        c(problem.variable(t).offset) = -1.0;
        problem.SetObjective(c);
      }
      const LmiSolution sol = MakeIpoptSolver()->Solve(problem, {});
      const std::string where = "D = " + std::to_string(D) + (margin ? ", margin form" : ", feasibility form");
      if (margin) {
        ASSERT_EQ(sol.status, SolverStatus::kSolved) << where << ": " << sol.raw_status;
        EXPECT_NEAR(sol.x(problem.variable(t).offset), D == 7 ? 1.0 / 35.0 : 0.0, 1e-7) << where;
      } else if (D == 6) {
        EXPECT_EQ(Verify(problem, sol).verdict, Verdict::kInfeasible) << where << ": " << sol.raw_status;
      } else {
        EXPECT_EQ(Verify(problem, sol).verdict, Verdict::kFeasible) << where << ": " << sol.raw_status;
      }
    }
  }
}

TEST(IpoptSolverTest, InvalidOptionsAndProblemsAreRejected) {
  const auto mp = MakeMarginProblem(RandomPolytope(2, 2, 0.5, 0.3, 1), 10.0, LmiRole::kRequired);
  LmiSolveOptions bad;
  bad.max_iterations = 0;
  EXPECT_THROW(MakeIpoptSolver()->Solve(mp->problem, bad), InputError);
  bad = {};
  bad.tolerance = std::nan("");
  EXPECT_THROW(MakeIpoptSolver()->Solve(mp->problem, bad), InputError);
  bad = {};
  bad.time_limit_seconds = -1.0;
  EXPECT_THROW(MakeIpoptSolver()->Solve(mp->problem, bad), InputError);
  IpoptBackendOptions bo;
  bo.variable_bound = 0.0;
  EXPECT_THROW(MakeIpoptSolver(bo)->Solve(mp->problem, {}), InputError);
  for (double gap : {-1e-3, std::nan(""), std::numeric_limits<double>::infinity()}) {
    IpoptExperimentOptions eg;
    eg.early_gap = gap;
    EXPECT_THROW(MakeIpoptSolverWith({}, eg)->Solve(mp->problem, {}), InputError) << gap;
  }
  LmiSolution wrong;
  wrong.x = VectorXd::Zero(1);
  LmiSolveOptions ws;
  ws.warm_start = &wrong;
  EXPECT_THROW(MakeIpoptSolver()->Solve(mp->problem, ws), InputError);
  LmiProblem empty;
  EXPECT_EQ(MakeIpoptSolver()->Solve(empty, {}).status, SolverStatus::kInvalidProblem);
}

// Ipopt 3.11's MUMPS is not thread-safe: the backend serialises solves.
// Solving from four threads at once must give the sequential answers.
TEST(IpoptSolverTest, ConcurrentSolvesAgreeWithSequential) {
  std::vector<std::unique_ptr<testing::MarginProblem>> problems;
  for (int i = 0; i < 4; ++i) {
    problems.push_back(MakeMarginProblem(RandomPolytope(3, 8, 0.4, 0.3, 50 + i), 100.0,
                                         LmiRole::kRequired));
  }
  std::vector<double> sequential;
  for (const auto& mp : problems) {
    sequential.push_back(MakeIpoptSolver()->Solve(mp->problem, {}).primal_objective);
  }
  std::vector<double> concurrent(problems.size(), std::nan(""));
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    threads.emplace_back([&, i] {
      for (int rep = 0; rep < 2; ++rep) {
        concurrent[i] = MakeIpoptSolver()->Solve(problems[i]->problem, {}).primal_objective;
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (std::size_t i = 0; i < problems.size(); ++i) {
    // Same data, same deterministic algorithm: identical to the last bit.
    EXPECT_EQ(concurrent[i], sequential[i]) << i;
  }
}

}  // namespace
}  // namespace lpv
