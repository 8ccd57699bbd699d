// Tests of constraint generation as a layer over any LmiSolver
// (lpv/lmi/constraint_generation.h): on the CSDP backend (rounds of
// subproblems) and the Ipopt backend (rounds in its barrier path), with and
// without the layer, the same verdict and optimum on problems with many
// sampled LMIs; the active set of the last round is smaller than the problem
// and is what the log reports; a problem infeasible only through an LMI
// outside the first active set ends with a certificate of the whole problem
// (checked by lpv/lmi/verdict.h on the full problem).
//
// Tolerances. Every solve stops at a relative duality gap of 1e-8 (the solve
// tolerance); CSDP's own primal and dual values differ by up to ~1e-7 on
// these problems (docs/benchmarks.md). Optima are compared at 1e-6 relative,
// the benchmark's agreement, far below the O(1e-2) change a missed LMI
// makes here. A point returned with the layer must satisfy every LMI, active
// or not, to -1e-6 (the violation test allows the solve tolerance 1e-8 times
// max(1, |G_0|_max), at most 100 here: the bounds P <= 100 I).
#include "lpv/lmi/constraint_generation.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "lpv/core/error.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/lmi/lmi_problem.h"
#include "lpv/lmi/verdict.h"
#include "tests/support/lmi_test_problems.h"

namespace lpv {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::MinLmiEigenvalue;

/// The four solvers: each backend with and without the layer.
struct Solvers {
  std::string name;
  std::unique_ptr<LmiSolver> with;
  std::unique_ptr<LmiSolver> without;
};

std::vector<Solvers> AllSolvers() {
  std::vector<Solvers> s;
  IpoptBackendOptions all;
  all.constraint_generation.threshold = -1;
  s.push_back({"ipopt", MakeIpoptSolver(), MakeIpoptSolver(all)});
  s.push_back({"csdp", MakeConstraintGenerationSolver(MakeCsdpSolver()), MakeCsdpSolver()});
  return s;
}

/// The benchmark's verdict on max t (bench/lmi/lmi_compare_tool.cc):
/// "stable" when t* > 1e-6 and the point with t = t*/2 passes the
/// independent check on the full problem, "not-certified" when t* < -1e-6.
std::string MarginVerdict(const LmiProblem& problem, const LmiSolution& sol, int t_offset) {
  if (sol.status != SolverStatus::kSolved) return "unknown";
  const double t = -sol.primal_objective;
  if (t > 1e-6) {
    VectorXd x = sol.x;
    x(t_offset) = 0.5 * t;
    return CheckFeasible(problem, x).passed ? "stable" : "stable(unverified)";
  }
  return t < -1e-6 ? "not-certified" : "boundary";
}

/// "round k: A active, 0 violated" of the last round in a log: A.
int LastRoundActive(const std::string& log) {
  const std::size_t at = log.rfind("round ");
  if (at == std::string::npos) return -1;
  const std::size_t colon = log.find(": ", at);
  const std::size_t active = log.find(" active, 0 violated", colon);
  if (colon == std::string::npos || active == std::string::npos) return -1;
  return std::stoi(log.substr(colon + 2, active - colon - 2));
}

struct Case {
  std::string name;
  const LmiProblem* problem;
  int t_offset;
};

// common n = 4, N = 200 (203 LMIs, 200 sampled) and rate n = 4, N = 100
// (401 LMIs, all sampled), the benchmark's instances of these sizes.
TEST(ConstraintGenerationTest, SameOptimumAndVerdictWithAndWithoutOnBothBackends) {
  const auto common = testing::MakeMarginProblem(testing::RandomPolytope(4, 200, 0.5, 0.3, 11),
                                                 100.0, LmiRole::kSampled);
  const auto two = testing::RandomPolytope(4, 2, 0.5, 0.3, 4100);
  const auto rate = testing::MakeRateBoundedProblem(0.5 * (two[0] + two[1]),
                                                    0.5 * (two[1] - two[0]), 100, 1.0, 100.0,
                                                    LmiRole::kSampled);
  const std::vector<Case> cases = {
      {"common 4 200", &common->problem, common->problem.variable(common->t).offset},
      {"rate 4 100", &rate->problem, rate->problem.variable(rate->t).offset}};
  for (const Case& c : cases) {
    ASSERT_TRUE(UsesConstraintGeneration(*c.problem, {})) << c.name;
    const LmiSolution reference = MakeCsdpSolver()->Solve(*c.problem, {});
    ASSERT_EQ(reference.status, SolverStatus::kSolved) << reference.raw_status;
    const std::string verdict = MarginVerdict(*c.problem, reference, c.t_offset);
    const double scale = 1.0 + std::abs(reference.primal_objective);
    for (const Solvers& s : AllSolvers()) {
      const LmiSolution with = s.with->Solve(*c.problem, {});
      const LmiSolution without = s.without->Solve(*c.problem, {});
      SCOPED_TRACE(c.name + ", " + s.name);
      ASSERT_EQ(with.status, SolverStatus::kSolved) << with.raw_status;
      ASSERT_EQ(without.status, SolverStatus::kSolved) << without.raw_status;
      EXPECT_NEAR(with.primal_objective, reference.primal_objective, 1e-6 * scale);
      EXPECT_NEAR(without.primal_objective, reference.primal_objective, 1e-6 * scale);
      EXPECT_EQ(MarginVerdict(*c.problem, with, c.t_offset), verdict) << with.raw_status;
      EXPECT_EQ(MarginVerdict(*c.problem, without, c.t_offset), verdict);
      // Every LMI, active or not, holds at the point found with the layer.
      EXPECT_GT(MinLmiEigenvalue(*c.problem, with.x), -1e-6);
      EXPECT_EQ(with.solver, without.solver);
      EXPECT_TRUE(without.active_lmis.empty());
      // The duals are the whole problem's (zero on the inactive LMIs).
      EXPECT_EQ(with.lmi_duals.size(), c.problem->lmis().size());
      std::cout << "[cg] " << c.name << ", " << s.name << ": " << with.seconds << " s with ("
                << with.active_lmis.size() << " of " << c.problem->lmis().size()
                << " LMIs active), " << without.seconds << " s without\n";
    }
  }
}

// The active set of the last round is a proper subset, increasing, with
// every required LMI in it, and the log's last round reports its size with
// nothing violated.
TEST(ConstraintGenerationTest, LastRoundReportsTheReducedActiveSet) {
  const auto mp = testing::MakeMarginProblem(testing::RandomPolytope(4, 200, 0.5, 0.3, 11),
                                             100.0, LmiRole::kSampled);
  const LmiProblem& problem = mp->problem;
  for (const Solvers& s : AllSolvers()) {
    const LmiSolution sol = s.with->Solve(problem, {});
    SCOPED_TRACE(s.name);
    ASSERT_EQ(sol.status, SolverStatus::kSolved) << sol.raw_status;
    ASSERT_FALSE(sol.active_lmis.empty());
    EXPECT_LT(sol.active_lmis.size(), problem.lmis().size() / 2) << sol.raw_status;
    EXPECT_TRUE(std::is_sorted(sol.active_lmis.begin(), sol.active_lmis.end()));
    for (int b = 0; b < static_cast<int>(problem.lmis().size()); ++b) {
      if (problem.lmis()[static_cast<std::size_t>(b)].role == LmiRole::kRequired) {
        EXPECT_TRUE(std::binary_search(sol.active_lmis.begin(), sol.active_lmis.end(), b)) << b;
      }
    }
    EXPECT_EQ(LastRoundActive(sol.raw_status), static_cast<int>(sol.active_lmis.size()))
        << sol.raw_status;
    // More than one round: the first active set (3 required + 16 sampled)
    // is not the last.
    EXPECT_GT(sol.active_lmis.size(), 19u) << sol.raw_status;
  }
}

// x >= 1 at 99 sampled points and x <= 0 at one more, index 40, which is
// not among the 16 evenly spaced LMIs of the first active set (0, 6, 12,
// ..., 37, 43, ...): the first round is feasible, its point violates LMI 40,
// the second round is infeasible, and its certificate (zero on the inactive
// LMIs) must pass the independent check on the whole problem.
TEST(ConstraintGenerationTest, InfeasibleOnlyThroughAnLmiOutsideTheFirstActiveSet) {
  LmiProblem problem;
  const VariableId x = problem.AddScalar("x");
  const MatrixXd one = MatrixXd::Ones(1, 1);
  for (int i = 0; i < 100; ++i) {
    const LmiExpression F = i == 40 ? LmiExpression(problem.Scaled(x, -one))
                                    : problem.Scaled(x, one) - LmiExpression::Constant(one);
    problem.AddLmi("s" + std::to_string(i), F, 0.0, LmiRole::kSampled);
  }
  ASSERT_TRUE(UsesConstraintGeneration(problem, {}));
  for (const Solvers& s : AllSolvers()) {
    SCOPED_TRACE(s.name);
    const LmiSolution sol = s.with->Solve(problem, {});
    EXPECT_EQ(sol.status, SolverStatus::kPrimalInfeasible) << sol.raw_status;
    EXPECT_NE(sol.raw_status.find("round 1: 16 active, 1 violated"), std::string::npos)
        << sol.raw_status;
    EXPECT_TRUE(std::binary_search(sol.active_lmis.begin(), sol.active_lmis.end(), 40))
        << sol.raw_status;
    ASSERT_EQ(sol.lmi_duals.size(), problem.lmis().size());
    EXPECT_GT(sol.lmi_duals[40](0, 0), 0.0);
    const VerdictReport report = Verify(problem, sol);
    EXPECT_EQ(report.verdict, Verdict::kInfeasible) << report.summary;
    // Without the layer the same verdict.
    EXPECT_EQ(Verify(problem, s.without->Solve(problem, {})).verdict, Verdict::kInfeasible);
  }
}

// min x s.t. x <= 1 at 99 sampled points and x >= -1 at index 40, outside
// the first active set: the first subproblem is unbounded below. The Ipopt
// backend bounds it by its variable box and goes on with rounds; the
// generic rounds (CSDP) solve again on every LMI. Both end at x = -1
// (1e-6 relative, the solve tolerance 1e-8 and CSDP's gap far below it).
TEST(ConstraintGenerationTest, UnboundedFirstActiveSetStillGivesTheOptimum) {
  LmiProblem problem;
  const VariableId x = problem.AddScalar("x");
  const MatrixXd one = MatrixXd::Ones(1, 1);
  for (int i = 0; i < 100; ++i) {
    const LmiExpression F = i == 40 ? problem.Scaled(x, one) + LmiExpression::Constant(one)
                                    : LmiExpression::Constant(one) - problem.Scaled(x, one);
    problem.AddLmi("s" + std::to_string(i), F, 0.0, LmiRole::kSampled);
  }
  problem.SetObjective(VectorXd::Ones(1));
  for (const Solvers& s : AllSolvers()) {
    SCOPED_TRACE(s.name);
    const LmiSolution sol = s.with->Solve(problem, {});
    ASSERT_EQ(sol.status, SolverStatus::kSolved) << sol.raw_status;
    EXPECT_NEAR(sol.primal_objective, -1.0, 2e-6) << sol.raw_status;
    EXPECT_GT(MinLmiEigenvalue(problem, sol.x), -1e-7) << sol.raw_status;
  }
}

// Options are checked before anything else, also on problems the layer
// leaves to the inner solver.
TEST(ConstraintGenerationTest, InvalidOptionsAreInputErrors) {
  LmiProblem problem;
  const VariableId a = problem.AddScalar("a");
  problem.AddLmi("a", problem.Scaled(a, MatrixXd::Ones(1, 1)));
  ConstraintGenerationOptions bad;
  bad.batch = 0;
  EXPECT_THROW(MakeConstraintGenerationSolver(MakeCsdpSolver(), bad)->Solve(problem, {}),
               InputError);
  bad = {};
  bad.max_cosine = 0.0;
  EXPECT_THROW(MakeConstraintGenerationSolver(MakeCsdpSolver(), bad)->Solve(problem, {}),
               InputError);
  EXPECT_EQ(MakeConstraintGenerationSolver(MakeCsdpSolver())->name(), "csdp");
}

// WithLmis keeps the variables, objective and id and only the LMIs listed.
TEST(ConstraintGenerationTest, SubproblemKeepsVariablesAndObjective) {
  const auto mp = testing::MakeMarginProblem(testing::RandomPolytope(2, 10, 0.5, 0.3, 1), 10.0,
                                             LmiRole::kSampled);
  const LmiProblem sub = mp->problem.WithLmis({4, 1});
  ASSERT_EQ(sub.lmis().size(), 2u);
  EXPECT_EQ(sub.lmis()[0].name, mp->problem.lmis()[4].name);
  EXPECT_EQ(sub.lmis()[1].name, mp->problem.lmis()[1].name);
  EXPECT_EQ(sub.num_scalars(), mp->problem.num_scalars());
  EXPECT_EQ(sub.id(), mp->problem.id());
  EXPECT_EQ(sub.objective(), mp->problem.objective());
  EXPECT_THROW(mp->problem.WithLmis({-1}), InputError);
  EXPECT_THROW(mp->problem.WithLmis({13}), InputError);
}

}  // namespace
}  // namespace lpv
