// Tests of lpv/synthesis/interpolation_lmi: the grid's hat weights (exact
// on multilinear functions, gradients against central differences), the
// cells and samples, and the interpolation LMI: its nodal Y verified by
// eigenvalues independently of the solver, an unstable node loop proven
// infeasible, bad input rejected.
#include "lpv/synthesis/interpolation_lmi.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <memory>

#include "lpv/core/error.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/lmi/verdict.h"
#include "lpv/model/lpv_model.h"

namespace lpv {
namespace {

RectilinearGrid Grid2() { return RectilinearGrid({{"a", "", {0.0, 1.0, 3.0}}, {"b", "", {-1.0, 1.0}}}); }

TEST(NodalWeightsTest, ReproduceMultilinearFunctionsAndTheirGradients) {
  const RectilinearGrid grid = Grid2();
  // f(a, b) = 2 + a - 3 b + 0.5 a b is multilinear, so its node values
  // interpolate it exactly in every cell.
  auto f = [](double a, double b) { return 2.0 + a - 3.0 * b + 0.5 * a * b; };
  std::vector<double> values;
  for (std::size_t c = 0; c < grid.size(); ++c) values.push_back(f(grid.Point(c)(0), grid.Point(c)(1)));
  const std::vector<std::vector<std::size_t>> cells = GridCells(grid);
  ASSERT_EQ(cells.size(), 2u);
  for (const auto& cell : cells) {
    for (const Eigen::VectorXd& rho : CellSamples(grid, cell, 4)) {
      const CellWeights w = NodalWeights(grid, cell, rho);
      ASSERT_EQ(w.nodes.size(), 4u);
      EXPECT_NEAR(w.w.sum(), 1.0, 1e-15);
      EXPECT_GE(w.w.minCoeff(), -1e-15);
      double value = 0.0, da = 0.0, db = 0.0;
      for (std::size_t c = 0; c < 4; ++c) {
        value += w.w(static_cast<Eigen::Index>(c)) * values[w.nodes[c]];
        da += w.gradient[c](0) * values[w.nodes[c]];
        db += w.gradient[c](1) * values[w.nodes[c]];
      }
      // Rounding of a handful of products of numbers of order 1.
      EXPECT_NEAR(value, f(rho(0), rho(1)), 1e-13);
      EXPECT_NEAR(da, 1.0 + 0.5 * rho(1), 1e-13);
      EXPECT_NEAR(db, -3.0 + 0.5 * rho(0), 1e-13);
    }
  }
  // Samples: 5 x 5 per cell, both ends included.
  EXPECT_EQ(CellSamples(grid, cells[1], 4).size(), 25u);
  EXPECT_DOUBLE_EQ(CellSamples(grid, cells[1], 4).back()(0), 3.0);
}

TEST(NodalWeightsTest, SamplesReachOutToTheBox) {
  const RectilinearGrid grid({{"a", "", {0.0, 1.0, 2.0}}, {"b", "", {5.0}}});
  Eigen::VectorXd lo(2), hi(2);
  lo << -1.0, 4.0;
  hi << 2.5, 6.0;
  // First cell: [-1, 0) with 2 intervals, then [0, 1]; b spans [4, 6].
  const std::vector<Eigen::VectorXd> first = CellSamples(grid, {0, 0}, 2, lo, hi);
  EXPECT_EQ(first.size(), (2u + 3u) * 3u);
  EXPECT_DOUBLE_EQ(first.front()(0), -1.0);
  EXPECT_DOUBLE_EQ(first.front()(1), 4.0);
  EXPECT_DOUBLE_EQ(first.back()(1), 6.0);
  // Last cell: [1, 2] then (2, 2.5].
  const std::vector<Eigen::VectorXd> last = CellSamples(grid, {1, 0}, 2, lo, hi);
  EXPECT_EQ(last.size(), (3u + 2u) * 3u);
  EXPECT_DOUBLE_EQ(last.back()(0), 2.5);
  EXPECT_THROW(CellSamples(grid, {2, 0}, 2), std::invalid_argument);
  EXPECT_THROW(CellSamples(grid, {0, 0}, 2, lo, Eigen::VectorXd::Zero(1)), std::invalid_argument);
}

TEST(NodalWeightsTest, OnePointAxisAndBadIndices) {
  const RectilinearGrid grid({{"a", "", {0.0, 2.0}}, {"b", "", {5.0}}});
  EXPECT_EQ(GridCells(grid).size(), 1u);
  Eigen::VectorXd rho(2);
  rho << 0.5, 5.0;
  const CellWeights w = NodalWeights(grid, {0, 0}, rho);
  ASSERT_EQ(w.nodes.size(), 2u);
  EXPECT_DOUBLE_EQ(w.w(0), 0.75);
  EXPECT_DOUBLE_EQ(w.gradient[1](0), 0.5);
  EXPECT_DOUBLE_EQ(w.gradient[1](1), 0.0);
  EXPECT_THROW(NodalWeights(grid, {1, 0}, rho), std::invalid_argument);
  EXPECT_THROW(NodalWeights(grid, {0, 1}, rho), std::invalid_argument);
  EXPECT_THROW(NodalWeights(grid, {0}, rho), std::invalid_argument);
}

// A = 0, Bu = I over rho in [0, 1]: the node loops -K_c are M = [[-1, 3],
// [0, -1]] and M' (Hurwitz), whose average [[-1, 1.5], [1.5, -1]] has the
// eigenvalue 0.5: plain interpolation of K is unstable at rho = 0.5.
struct Pair {
  MatrixFunctionPtr A, Bu;
  RectilinearGrid grid{{{"rho", "", {0.0, 1.0}}}};
  std::vector<Eigen::MatrixXd> K;
  Pair() {
    A = MakeFunction(ParameterMatrix::Constant(Eigen::MatrixXd::Zero(2, 2)), 1);
    Bu = MakeFunction(ParameterMatrix::Constant(Eigen::MatrixXd::Identity(2, 2)), 1);
    Eigen::MatrixXd M(2, 2);
    M << -1, 3, 0, -1;
    K = {-M, -M.transpose()};
  }
};

std::vector<std::shared_ptr<LmiSolver>> Backends() {
  return {std::shared_ptr<LmiSolver>(MakeIpoptSolver()), std::shared_ptr<LmiSolver>(MakeCsdpSolver())};
}

double LargestEigenvalue(const Eigen::MatrixXd& S) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S).eigenvalues().maxCoeff();
}

TEST(InterpolationLmiTest, FrozenNodalYMakesEveryConvexCombinationStable) {
  const Pair p;
  for (const auto& solver : Backends()) {
    // The homogeneous form (Y_c >= I, N >= I): its solutions are strictly
    // inside, so the verification needs no margin of its own.
    LyapunovLmiOptions o;
    o.form = LyapunovLmiOptions::Form::kFeasibility;
    const InterpolationLmi lmi = BuildInterpolationLmi(*p.A, *p.Bu, p.grid, p.K, {true}, {Eigen::VectorXd::Zero(1)}, 8, o);
    ASSERT_EQ(lmi.Y.size(), 2u);
    const LmiSolution s = solver->Solve(lmi.problem, {});
    ASSERT_EQ(Verify(lmi.problem, s).verdict, Verdict::kFeasible) << solver->name();
    const Eigen::MatrixXd Y0 = lmi.problem.VariableValue(lmi.Y[0], s.x), Y1 = lmi.problem.VariableValue(lmi.Y[1], s.x);
    // Independently: at 101 points, Y(rho) > 0 and K(rho) = W Y^-1 gives a
    // Hurwitz -K(rho) (A = 0, Bu = I) whose Lyapunov inequality holds with
    // P = Y^-1; the plain average of the gains is unstable.
    for (int i = 0; i <= 100; ++i) {
      const double r = i / 100.0;
      const Eigen::MatrixXd Y = (1 - r) * Y0 + r * Y1, W = (1 - r) * p.K[0] * Y0 + r * p.K[1] * Y1;
      ASSERT_GT(-LargestEigenvalue(-Y), 0.0);
      const Eigen::MatrixXd K = W * Y.inverse();
      EXPECT_LT(Eigen::EigenSolver<Eigen::MatrixXd>(-K).eigenvalues().real().maxCoeff(), 0.0) << r;
      const Eigen::MatrixXd P = Y.inverse();
      EXPECT_LT(LargestEigenvalue(-K.transpose() * P - P * K), 0.0) << r;
    }
  }
  const Eigen::MatrixXd average = -0.5 * (p.K[0] + p.K[1]);
  EXPECT_NEAR(Eigen::EigenSolver<Eigen::MatrixXd>(average).eigenvalues().real().maxCoeff(), 0.5, 1e-12);
}

TEST(InterpolationLmiTest, UnstableNodeLoopIsProvenInfeasible) {
  Pair p;
  p.K[1] = -p.K[1];  // node loop M' -> -M': eigenvalues +1
  for (const auto& solver : Backends()) {
    LyapunovLmiOptions o;
    o.form = LyapunovLmiOptions::Form::kFeasibility;
    const InterpolationLmi lmi = BuildInterpolationLmi(*p.A, *p.Bu, p.grid, p.K, {true}, {Eigen::VectorXd::Zero(1)}, 2, o);
    const VerdictReport v = Verify(lmi.problem, solver->Solve(lmi.problem, {}));
    EXPECT_EQ(v.verdict, Verdict::kInfeasible) << solver->name() << ": " << v.summary;
  }
}

TEST(InterpolationLmiTest, PlantOutsideTheGridIsPartOfTheLmi) {
  // A = a I over a in [0, 2], table nodes only at 0 and 1 with K = 1.01 I:
  // the frozen loops (a - 1.01) I are stable on the grid but not for
  // a > 1.01, where the runtime clamps K. Over the grid the LMI is feasible; over the box it
  // is proven infeasible.
  const MatrixFunctionPtr A =
      MakeFunction(ParameterMatrix::Polynomial(1, {{{1}, Eigen::MatrixXd::Identity(2, 2)}}), 1);
  const MatrixFunctionPtr Bu = MakeFunction(ParameterMatrix::Constant(Eigen::MatrixXd::Identity(2, 2)), 1);
  const RectilinearGrid grid({{"a", "", {0.0, 1.0}}});
  const std::vector<Eigen::MatrixXd> K(2, 1.01 * Eigen::MatrixXd::Identity(2, 2));
  const std::vector<Eigen::VectorXd> zero{Eigen::VectorXd::Zero(1)};
  LyapunovLmiOptions o;
  o.form = LyapunovLmiOptions::Form::kFeasibility;
  const auto solver = MakeIpoptSolver();
  const InterpolationLmi inside = BuildInterpolationLmi(*A, *Bu, grid, K, {true}, zero, 4, o);
  EXPECT_EQ(Verify(inside.problem, solver->Solve(inside.problem, {})).verdict, Verdict::kFeasible);
  const InterpolationLmi box = BuildInterpolationLmi(*A, *Bu, grid, K, {true}, zero, 4, o, Eigen::VectorXd::Zero(1),
                                                     Eigen::VectorXd::Constant(1, 2.0));
  EXPECT_EQ(Verify(box.problem, solver->Solve(box.problem, {})).verdict, Verdict::kInfeasible);
  EXPECT_THROW(BuildInterpolationLmi(*A, *Bu, grid, K, {true}, zero, 4, o, Eigen::VectorXd::Constant(1, 0.5),
                                     Eigen::VectorXd::Constant(1, 2.0)),
               InputError);
}

TEST(InterpolationLmiTest, ConstantAxisSharesYAndRejectsBadInput) {
  const Pair p;
  const InterpolationLmi shared = BuildInterpolationLmi(*p.A, *p.Bu, p.grid, p.K, {false}, {Eigen::VectorXd::Zero(1)}, 2);
  EXPECT_EQ(shared.Y.size(), 1u);
  EXPECT_EQ(shared.node_variable, (std::vector<std::size_t>{0, 0}));
  const std::vector<Eigen::VectorXd> zero{Eigen::VectorXd::Zero(1)};
  EXPECT_THROW(BuildInterpolationLmi(*p.A, *p.Bu, p.grid, {p.K[0]}, {true}, zero, 2), InputError);
  EXPECT_THROW(BuildInterpolationLmi(*p.A, *p.Bu, p.grid, {p.K[0], Eigen::MatrixXd::Zero(1, 2)}, {true}, zero, 2), InputError);
  std::vector<Eigen::MatrixXd> nan = p.K;
  nan[0](0, 0) = std::nan("");
  EXPECT_THROW(BuildInterpolationLmi(*p.A, *p.Bu, p.grid, nan, {true}, zero, 2), InputError);
  EXPECT_THROW(BuildInterpolationLmi(*p.A, *p.Bu, p.grid, p.K, {true, true}, zero, 2), InputError);
  EXPECT_THROW(BuildInterpolationLmi(*p.A, *p.Bu, p.grid, p.K, {false}, {Eigen::VectorXd::Ones(1)}, 2), InputError);
  EXPECT_THROW(BuildInterpolationLmi(*p.A, *p.Bu, p.grid, p.K, {true}, {}, 2), InputError);
  EXPECT_THROW(BuildInterpolationLmi(*p.A, *p.Bu, p.grid, p.K, {true}, zero, 0), InputError);
}

}  // namespace
}  // namespace lpv
