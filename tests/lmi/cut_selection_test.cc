// Tests of constraint generation's choice of the LMIs to add
// (lpv/lmi/cut_selection.h): the cut normal against a finite
// difference of the least eigenvalue, the selection rule on cuts with known
// angles, and, through the Ipopt backend, that skipping parallel cuts ends
// with fewer active LMIs and the same optimum.
//
// Tolerances: the normal is compared with a central difference of step 1e-6
// (truncation ~1e-12 here, rounding ~1e-16 / 1e-6 = 1e-10 relative), so at
// 1e-6. The optimum 2 of the scalar problem is compared at 1e-6 relative, the
// benchmark's agreement (the barrier stops at duality gap 1e-8).
#include "lpv/lmi/cut_selection.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "lpv/core/error.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/lmi/lmi_problem.h"
#include "lpv/lmi/reduced_problem.h"
#include "tests/support/lmi_test_problems.h"

namespace lpv {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd One(double v) { return MatrixXd::Constant(1, 1, v); }

double LeastEigenvalue(const MatrixXd& G) {
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(G, Eigen::EigenvaluesOnly).eigenvalues()(0);
}

TEST(CutSelectionTest, NormalIsTheNormalisedGradientOfTheLeastEigenvalue) {
  // Fixed, generic symmetric coefficients (no library random numbers, so
  // the same matrices with every standard library).
  const auto coefficient = [](int k) {
    MatrixXd M(3, 3);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) M(i, j) = std::sin(1.3 * k + 0.7 * i + 1.9 * j);
    }
    return MatrixXd(M + M.transpose());
  };
  LmiProblem problem;
  LmiExpression F = LmiExpression::Constant(coefficient(0));
  for (int k = 1; k <= 4; ++k) {
    F += problem.Scaled(problem.AddScalar("s" + std::to_string(k)), coefficient(k));
  }
  problem.AddLmi("F", F);
  const ReducedProblem rp = ReduceProblem(problem);
  ASSERT_EQ(rp.num_reduced, 4);
  VectorXd z(4);
  z << 0.3, -0.7, 0.2, 1.1;
  const Eigen::VectorXd lambda =
      Eigen::SelfAdjointEigenSolver<MatrixXd>(rp.BlockValue(0, z), Eigen::EigenvaluesOnly)
          .eigenvalues();
  ASSERT_GT(lambda(1) - lambda(0), 1e-2);  // a simple least eigenvalue: differentiable
  const double h = 1e-6;
  VectorXd fd(4);
  for (int j = 0; j < 4; ++j) {
    VectorXd zp = z, zm = z;
    zp(j) += h;
    zm(j) -= h;
    fd(j) = (LeastEigenvalue(rp.BlockValue(0, zp)) - LeastEigenvalue(rp.BlockValue(0, zm))) / (2 * h);
  }
  const VectorXd g = CutNormal(rp, 0, z);
  EXPECT_NEAR(g.norm(), 1.0, 1e-12);
  EXPECT_LT((g - fd / fd.norm()).norm(), 1e-6) << g.transpose() << "\n" << (fd / fd.norm()).transpose();
}

// Cuts of scalar LMIs: their normals are the coefficient vectors.
//   0: a - 1 >= 0          normal (1, 0)
//   1: a + 0.1 b - 1 >= 0  cosine 0.995 with 0
//   2: b - 1 >= 0          orthogonal to 0
//   3: 0.5 - a >= 0        opposite to 0: bounds a from the other side
TEST(CutSelectionTest, SkipsNearlyParallelCutsOnly) {
  LmiProblem problem;
  const VariableId a = problem.AddScalar("a");
  const VariableId b = problem.AddScalar("b");
  problem.AddLmi("0", problem.Scaled(a, One(1)) - LmiExpression::Constant(One(1)));
  problem.AddLmi("1", problem.Scaled(a, One(1)) + problem.Scaled(b, One(0.1)) -
                          LmiExpression::Constant(One(1)));
  problem.AddLmi("2", problem.Scaled(b, One(1)) - LmiExpression::Constant(One(1)));
  problem.AddLmi("3", LmiExpression::Constant(One(0.5)) - problem.Scaled(a, One(1)));
  const ReducedProblem rp = ReduceProblem(problem);
  const VectorXd z = VectorXd::Constant(2, 0.7);
  const std::vector<std::pair<double, int>> violated = {{-1.0, 0}, {-0.93, 1}, {-0.3, 2}, {-0.2, 3}};
  EXPECT_EQ(SelectDiverseCuts(rp, violated, z, 10, 0.8), (std::vector<int>{0, 2, 3}));
  EXPECT_EQ(SelectDiverseCuts(rp, violated, z, 10, 0.999), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(SelectDiverseCuts(rp, violated, z, 2, 0.8), (std::vector<int>{0, 2}));
  EXPECT_EQ(SelectDiverseCuts(rp, violated, z, 3, 1.0), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(SelectDiverseCuts(rp, {{-0.93, 1}, {-1.0, 0}}, z, 10, 0.8), (std::vector<int>{1}));
  EXPECT_TRUE(SelectDiverseCuts(rp, {}, z, 10, 0.8).empty());
  EXPECT_TRUE(CutNormal(rp, 1, z).isApprox(Eigen::Vector2d(1.0, 0.1).normalized(), 1e-15));
}

// min a + b over 80 sampled scalar LMIs a >= c_i (i < 40) and b >= c_i,
// the tight ones (c = 1) at positions 27 and 73, outside the first active
// set (4 evenly spaced: 0, 20, 40, 60). The violated a-cuts all have the
// normal (1, 0) and the b-cuts (0, 1): with parallel cuts skipped a round
// adds the most violated of each, which are the tight ones, so the solve
// ends with 4 + 2 active LMIs; adding the 4 most violated ends with more.
TEST(CutSelectionTest, SolverEndsWithFewerActiveLmisAndTheSameOptimum) {
  LmiProblem problem;
  const VariableId a = problem.AddScalar("a");
  const VariableId b = problem.AddScalar("b");
  for (int i = 0; i < 80; ++i) {
    const bool on_a = i < 40;
    const double c = 1.0 - ((i + (on_a ? 13 : 7)) % 40) / 100.0;
    problem.AddLmi("c" + std::to_string(i),
                   problem.Scaled(on_a ? a : b, One(1)) - LmiExpression::Constant(One(c)), 0.0,
                   LmiRole::kSampled);
  }
  VectorXd cost(2);
  cost << 1.0, 1.0;
  problem.SetObjective(cost);
  IpoptBackendOptions diverse;
  diverse.constraint_generation.threshold = 0;
  diverse.constraint_generation.batch = 4;
  IpoptBackendOptions most_violated = diverse;
  most_violated.constraint_generation.max_cosine = 1.0;
  const LmiSolution d = MakeIpoptSolver(diverse)->Solve(problem, {});
  const LmiSolution m = MakeIpoptSolver(most_violated)->Solve(problem, {});
  ASSERT_EQ(d.status, SolverStatus::kSolved) << d.raw_status;
  ASSERT_EQ(m.status, SolverStatus::kSolved) << m.raw_status;
  EXPECT_NEAR(d.primal_objective, 2.0, 2e-6);
  EXPECT_NEAR(m.primal_objective, 2.0, 2e-6);
  EXPECT_GT(testing::MinLmiEigenvalue(problem, d.x), -1e-7);
  EXPECT_EQ(d.active_lmis, (std::vector<int>{0, 20, 27, 40, 60, 73})) << d.raw_status;
  EXPECT_GT(m.active_lmis.size(), d.active_lmis.size()) << m.raw_status;
}

TEST(CutSelectionTest, MaxCosineOutsideTheUnitIntervalIsAnInputError) {
  LmiProblem problem;
  const VariableId a = problem.AddScalar("a");
  problem.AddLmi("a", problem.Scaled(a, One(1)));
  for (double c : {0.0, -0.5, 1.5, std::nan("")}) {
    IpoptBackendOptions o;
    o.constraint_generation.max_cosine = c;
    EXPECT_THROW(MakeIpoptSolver(o)->Solve(problem, {}), InputError) << c;
  }
}

}  // namespace
}  // namespace lpv
