// Tests of lpv/analysis/expression_function.h: values and derivatives of
// sum_k g_k(rho) M_k, cell bounds that contain the sampled norms and tend to
// the centre's norm as the cell shrinks, and undefined cells.
#include "lpv/analysis/expression_function.h"

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lpv/core/error.h"

namespace lpv {
namespace {

const std::vector<std::string> kNames{"q"};

ExpressionTerm Term(const std::string& text, Eigen::MatrixXd M) {
  const Expression g = Expression::Parse(text, kNames, "test", "g");
  return {g, {g.Derivative(0)}, std::move(M)};
}

double Norm(const Eigen::MatrixXd& m) { return Eigen::JacobiSVD<Eigen::MatrixXd>(m).singularValues()(0); }

MatrixFunctionPtr Example() {
  Eigen::MatrixXd M1(2, 2), M2(2, 2);
  M1 << 1, 0.5, 0.5, 2;
  M2 << -1, 0, 0, 3;
  return MakeExpressionFunction({Term("1/q", M1), Term("sqrt(q)", M2)}, 1);
}

TEST(ExpressionFunctionTest, EvaluatesValuesAndDerivatives) {
  const MatrixFunctionPtr f = Example();
  Eigen::VectorXd q(1);
  q << 4.0;
  Eigen::MatrixXd expected(2, 2);
  expected << 0.25 * 1 - 2 * 1, 0.25 * 0.5, 0.25 * 0.5, 0.25 * 2 + 2 * 3;
  EXPECT_LT((f->Evaluate(q) - expected).norm(), 1e-14);
  Eigen::MatrixXd d(2, 2);  // d/dq: -1/q^2 M1 + 1/(2 sqrt q) M2
  d << -1.0 / 16 - 0.25, -0.5 / 16, -0.5 / 16, -2.0 / 16 + 0.75;
  EXPECT_LT((f->Derivative(q, 0) - d).norm(), 1e-14);
}

TEST(ExpressionFunctionTest, BoundsContainSamplesAndTightenOnSmallCells) {
  const MatrixFunctionPtr f = Example();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (double width : {2.0, 0.5, 0.01}) {
    Eigen::VectorXd lo(1), hi(1);
    lo << 0.5;
    hi << 0.5 + width;
    const CellBound b = f->Bound(lo, hi);
    double value = 0.0, slope = 0.0;
    for (int k = 0; k <= 200; ++k) {
      Eigen::VectorXd q(1);
      q << lo(0) + width * k / 200.0;
      value = std::max(value, Norm(f->Evaluate(q)));
      slope = std::max(slope, Norm(f->Derivative(q, 0)));
    }
    EXPECT_GE(b.value, value) << width;
    EXPECT_GE(b.slope[0], slope) << width;
    // Curvature: d2/dq2 = 2/q^3 M1 - 1/(4 q^1.5) M2, sampled as the value.
    double curvature = 0.0;
    for (int k = 0; k <= 200; ++k) {
      const double q = lo(0) + width * k / 200.0;
      Eigen::MatrixXd second(2, 2);
      second << 2.0 / (q * q * q) * 1 + 0.25 / std::pow(q, 1.5) * 1, 2.0 / (q * q * q) * 0.5,
          2.0 / (q * q * q) * 0.5, 2.0 / (q * q * q) * 2 - 0.25 / std::pow(q, 1.5) * 3;
      curvature = std::max(curvature, Norm(second));
    }
    ASSERT_EQ(b.curvature.size(), 1U);
    EXPECT_GE(b.curvature[0], curvature * (1 - 1e-12)) << width;
    if (width == 0.01) {
      // Over a cell of width w the bound exceeds the sampled sup by about
      // w times the slope bound; 0.01 * 5 leaves 5 % here.
      EXPECT_LT(b.value, 1.05 * value);
      EXPECT_LT(b.slope[0], 1.05 * slope);
    }
  }
  Eigen::VectorXd lo(1), hi(1);
  lo << -1.0;
  hi << 1.0;  // 1/q is undefined at 0
  EXPECT_EQ(f->Bound(lo, hi).value, kUndefinedBound);
  EXPECT_THROW(f->Bound(hi, lo), std::invalid_argument);
}

TEST(ExpressionFunctionTest, RejectsBadTerms) {
  EXPECT_THROW(MakeExpressionFunction({}, 1), InputError);
  EXPECT_THROW(MakeExpressionFunction({Term("q", Eigen::MatrixXd::Identity(2, 2)), Term("q", Eigen::MatrixXd::Identity(3, 3))}, 1),
               InputError);
  EXPECT_THROW(MakeExpressionFunction({Term("q", Eigen::MatrixXd::Identity(2, 2))}, 2), InputError);
  Eigen::MatrixXd bad = Eigen::MatrixXd::Identity(2, 2);
  bad(0, 0) = NAN;
  EXPECT_THROW(MakeExpressionFunction({Term("q", bad)}, 1), InputError);
}

}  // namespace
}  // namespace lpv
