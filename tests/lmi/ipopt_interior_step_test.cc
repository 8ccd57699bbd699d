// Tests of the step from a barrier optimum into the interior
// (solvers/ipopt/interior_step.h): the slack measure on blocks with known
// eigenvalues, the step length from the objective budget, the refusal of a
// step that lowers the least slack, and, through the Ipopt backend, that an
// optimum at which a constraint binds passes the independent check
// (lpv/lmi/verdict.h) with the objective within a tenth of the tolerance.
//
// Tolerances: the scalar problems' slacks are differences of numbers of
// order 1, so they are compared at 1e-15 absolute (a few ulps); the
// objective of the backend's solve is compared with 1 at 3e-8 (the duality
// gap's 1e-8 (1 + |f|) = 2e-8 plus the step's tenth of it).
#include "solvers/ipopt/interior_step.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>
#include <utility>

#include "lpv/lmi/ipopt_solver.h"
#include "lpv/lmi/lmi_problem.h"
#include "lpv/lmi/reduced_problem.h"
#include "lpv/lmi/verdict.h"
#include "solvers/ipopt/ipopt_options.h"
#include "tests/support/synthesis_test_problem.h"

namespace lpv::ipopt_internal {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd One(double v) { return MatrixXd::Constant(1, 1, v); }

// min a s.t. a - 1 >= 0 and hi - a >= 0 (two 1x1 blocks).
LmiProblem Interval(double hi) {
  LmiProblem problem;
  const VariableId a = problem.AddScalar("a");
  problem.AddLmi("a >= 1", problem.Scaled(a, One(1)) - LmiExpression::Constant(One(1)));
  problem.AddLmi("a <= hi", LmiExpression::Constant(One(hi)) - problem.Scaled(a, One(1)));
  problem.SetObjective(VectorXd::Ones(1));
  return problem;
}

TEST(InteriorStepTest, SlackIsTheLeastEigenvalueOverSizeAndNorm) {
  LmiProblem problem;
  const VariableId a = problem.AddScalar("a");
  MatrixXd D = MatrixXd::Zero(2, 2);
  D.diagonal() << 1, 4;
  // diag(1, 4) a - diag(0.5, 0): eigenvalues a - 0.5 and 4a.
  MatrixXd C = MatrixXd::Zero(2, 2);
  C(0, 0) = 0.5;
  problem.AddLmi("D", problem.Scaled(a, D) - LmiExpression::Constant(C));
  const ReducedProblem rp = ReduceProblem(problem);
  // a = 1: eigenvalues 0.5 and 4, |G| = 4: 0.5 / (2 * 4).
  EXPECT_NEAR(LeastScaledSlack(rp, VectorXd::Ones(1)), 0.5 / 8.0, 1e-15);
  // a = 0.1: eigenvalues -0.4 and 0.4, |G| = 0.4 < 1: -0.4 / 2.
  EXPECT_NEAR(LeastScaledSlack(rp, VectorXd::Constant(1, 0.1)), -0.2, 1e-15);
}

TEST(InteriorStepTest, StepLengthComesFromTheBudget) {
  const ReducedProblem rp = ReduceProblem(Interval(3.0));
  const VectorXd z = VectorXd::Constant(1, 1.0);  // on the boundary a = 1
  const VectorXd inside = VectorXd::Constant(1, 2.0);
  const InteriorStep step = StepInside(rp, z, inside, 1e-3);
  EXPECT_TRUE(step.taken);
  EXPECT_NEAR(step.theta, 1e-3, 1e-15);  // the objective a rises by 1 from z to inside
  EXPECT_NEAR(step.z(0), 1.001, 1e-15);
  EXPECT_NEAR(step.slack_before, 0.0, 1e-15);
  EXPECT_NEAR(step.slack_after, 1e-3, 1e-15);
  // A budget above the rise: the whole way.
  EXPECT_NEAR(StepInside(rp, z, inside, 5.0).theta, 1.0, 0.0);
}

TEST(InteriorStepTest, StepThatLowersTheLeastSlackIsRefused) {
  // At a = 1.25 the upper block (hi = 1.25) binds; `inside` = 1.3 violates it.
  const ReducedProblem rp = ReduceProblem(Interval(1.25));
  const InteriorStep step =
      StepInside(rp, VectorXd::Constant(1, 1.25), VectorXd::Constant(1, 1.3), 1e-2);
  EXPECT_FALSE(step.taken);
  EXPECT_LT(step.slack_after, step.slack_before);
  EXPECT_EQ(step.z(0), 1.25);
}

// The benchmark's synthesis LMI (max t; the effort LMIs [[100 I, W],
// [W', Y]] >= 0 and the bounds on Y carry no t): every optimum with t* > 0
// must pass the independent check at t = t*/2, which gives room only to
// the LMIs with t. Eight instances, seeds 7919 s for s = 5..8 (of twenty,
// s = 1..10, these hold both failures). Without the step two of them
// failed it (n = 4, N = 100, s = 6 and n = 8, N = 10, s = 7; measured:
// docs/ipopt_backend.md, "Figures the code comments point to"). Whether a point
// without the step fails depends on the last digits of the path (BLAS,
// compiler), so that count is printed, not asserted; the assertion is that
// every point with the step passes. The two solves are the same up to the
// step, which raises the objective by at most 0.1 * 1e-8 * (1 + |f|).
TEST(InteriorStepTest, SynthesisOptimaPassTheIndependentCheck) {
  int unverified_without = 0, stable = 0;
  for (const auto& [n, points] : {std::pair<int, int>{4, 100}, std::pair<int, int>{8, 10}}) {
    for (std::uint32_t s = 5; s <= 8; ++s) {  // 6 and 7: the failures below
      const std::uint32_t seed = 7919u * s;
      const auto lmi = testing::MakeSynthesisBenchProblem(n, points, seed);
      const int t = lmi->problem.variable(lmi->t).offset;
      IpoptExperimentOptions plain;
      plain.interior_step = false;
      const LmiSolution with = MakeIpoptSolver()->Solve(lmi->problem, {});
      const LmiSolution without = MakeIpoptSolverWith({}, plain)->Solve(lmi->problem, {});
      ASSERT_EQ(with.status, SolverStatus::kSolved) << with.raw_status;
      ASSERT_EQ(without.status, SolverStatus::kSolved) << without.raw_status;
      const double budget = 0.1 * 1e-8 * (1.0 + std::abs(without.primal_objective));
      EXPECT_GE(with.primal_objective, without.primal_objective - 1e-6 * budget);
      EXPECT_LE(with.primal_objective, without.primal_objective + (1.0 + 1e-6) * budget);
      if (!(with.x(t) > 1e-6)) continue;  // not certified: nothing to verify
      ++stable;
      VectorXd x = with.x;
      x(t) *= 0.5;
      EXPECT_TRUE(CheckFeasible(lmi->problem, x).passed)
          << "n = " << n << ", N = " << points << ", seed " << seed << ": " << with.raw_status;
      VectorXd y = without.x;
      y(t) *= 0.5;
      if (!CheckFeasible(lmi->problem, y).passed) ++unverified_without;
    }
  }
  EXPECT_GE(stable, 4);
  std::cout << "[ipopt] synthesis optima with t* > 0: " << stable << "; failing the check without the step: "
            << unverified_without << ", with it: 0 expected\n";
}

// Through the backend: the step is logged, the objective stays within the
// solve tolerance plus the step's tenth of it, and the point passes the
// check.
TEST(InteriorStepTest, BackendStepKeepsTheObjectiveWithinTheTolerance) {
  LmiProblem problem;
  const VariableId a = problem.AddScalar("a");
  problem.AddLmi("binding", problem.Scaled(a, One(1e6)) - LmiExpression::Constant(One(1e6)));
  problem.AddLmi("loose", LmiExpression::Constant(One(10.0)) - problem.Scaled(a, One(1)));
  problem.SetObjective(VectorXd::Ones(1));
  const LmiSolution s = MakeIpoptSolver()->Solve(problem, {});
  ASSERT_EQ(s.status, SolverStatus::kSolved) << s.raw_status;
  EXPECT_NE(s.raw_status.find("interior step ("), std::string::npos) << s.raw_status;
  EXPECT_NEAR(s.primal_objective, 1.0, 3e-8);
  const FeasibilityCheck check = CheckFeasible(problem, s.x);
  EXPECT_TRUE(check.passed) << s.raw_status;
}

}  // namespace
}  // namespace lpv::ipopt_internal
