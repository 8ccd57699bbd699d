// Tests of lpv/lmi/lmi_expression: the arithmetic of structured affine matrix
// expressions, its size and problem checks, transposition and blocks.
#include "lpv/lmi/lmi_expression.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>

#include "lpv/lmi/lmi_problem.h"
#include "tests/support/input_error_of.h"

namespace lpv {
namespace {

using ::lpv::testing_support::InputErrorOf;
using ::testing::HasSubstr;

Eigen::MatrixXd Mat(int rows, int cols, std::initializer_list<double> values) {
  Eigen::MatrixXd M(rows, cols);
  auto it = values.begin();
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) M(i, j) = *it++;
  }
  return M;
}

TEST(LmiExpressionTest, LyapunovExpressionEqualsHandComputedMatrix) {
  LmiProblem problem;
  const VariableId p = problem.AddSymmetric("P", 2);
  const Eigen::MatrixXd A = Mat(2, 2, {0, 1, -2, -3});
  const LmiExpression lyap = A.transpose() * problem.Var(p) + problem.Var(p) * A;
  ASSERT_EQ(lyap.rows(), 2);
  ASSERT_EQ(lyap.cols(), 2);
  EXPECT_EQ(lyap.problem_id(), problem.id());
  EXPECT_EQ(lyap.matrix_terms().size(), 2u);  // kept structured, not expanded
  // P = [[2, 0.5], [0.5, 1]]: A'P = [[-1, -2], [0.5, -2.5]], PA = (A'P)',
  // A'P + PA = [[-2, -1.5], [-1.5, -5]]. Every number is a short dyadic
  // fraction, so the products are exact in binary: compared exactly.
  Eigen::VectorXd x(3);
  x << 2.0, 0.5, 1.0;
  const Eigen::MatrixXd expected = Mat(2, 2, {-2, -1.5, -1.5, -5});
  EXPECT_EQ(problem.Evaluate(lyap, x), expected);
  const AffineCoefficients c = problem.Coefficients(lyap);
  Eigen::MatrixXd from_coefficients = c.constant;
  for (std::size_t n = 0; n < c.scalars.size(); ++n) {
    from_coefficients += x[c.scalars[n]] * Eigen::MatrixXd(c.terms[n]);
  }
  EXPECT_EQ(from_coefficients, expected);
}

TEST(LmiExpressionTest, ConstantAndZeroHaveNoProblem) {
  const LmiExpression zero(2, 3);
  EXPECT_EQ(zero.rows(), 2);
  EXPECT_EQ(zero.cols(), 3);
  EXPECT_EQ(zero.constant(), Eigen::MatrixXd::Zero(2, 3));
  EXPECT_EQ(zero.problem_id(), 0u);
  const LmiExpression c = LmiExpression::Constant(Mat(1, 2, {1, 2}));
  EXPECT_EQ(c.problem_id(), 0u);
  EXPECT_EQ((2.0 * c - c).constant(), Mat(1, 2, {1, 2}));
  EXPECT_EQ((-c).constant(), Mat(1, 2, {-1, -2}));
}

TEST(LmiExpressionTest, TransposeSwapsFactorsOffsetsAndFlag) {
  LmiProblem problem;
  const VariableId k = problem.AddFull("K", 2, 3);
  const Eigen::MatrixXd L = Mat(1, 2, {1, 2});
  const Eigen::MatrixXd R = Mat(3, 1, {1, 0, -1});
  const LmiExpression e =
      LmiExpression::Block({{LmiExpression(1, 4), {}}, {{}, L * problem.Var(k) * R}});
  const LmiExpression t = e.Transposed();
  ASSERT_EQ(t.rows(), 5);
  ASSERT_EQ(t.cols(), 2);
  ASSERT_EQ(t.matrix_terms().size(), 1u);
  const MatrixTerm& term = t.matrix_terms()[0];
  EXPECT_TRUE(term.transposed);
  EXPECT_EQ(term.left, R.transpose());
  EXPECT_EQ(term.right, L.transpose());
  EXPECT_EQ(term.row, 4);  // the original term sat at (1, 4)
  EXPECT_EQ(term.col, 1);
}

TEST(LmiExpressionTest, BlockPlacesTermsAndFillsEmptyBlocksWithZeros) {
  LmiProblem problem;
  const VariableId p = problem.AddSymmetric("P", 2);
  const VariableId t = problem.AddScalar("t");
  const LmiExpression e = LmiExpression::Block(
      {{problem.Var(p), {}}, {{}, problem.Var(t) + LmiExpression::Constant(Mat(1, 1, {7}))}});
  ASSERT_EQ(e.rows(), 3);
  ASSERT_EQ(e.cols(), 3);
  Eigen::VectorXd x(4);
  x << 1, 2, 3, 4;  // P = [[1, 2], [2, 3]], t = 4
  EXPECT_EQ(problem.Evaluate(e, x), Mat(3, 3, {1, 2, 0, 2, 3, 0, 0, 0, 11}));
}

TEST(LmiExpressionTest, SizeMismatchInSumIsRejected) {
  const LmiExpression a(2, 2);
  const LmiExpression b(3, 3);
  const std::string message = InputErrorOf([&] { (void)(a + b); });
  EXPECT_THAT(message, HasSubstr("operator+"));
  EXPECT_THAT(message, HasSubstr("2x2 + 3x3"));
  EXPECT_THAT(InputErrorOf([&] { (void)(a - b); }), HasSubstr("2x2 - 3x3"));
}

TEST(LmiExpressionTest, ProductWithWrongInnerSizeIsRejected) {
  const LmiExpression e(2, 2);
  const std::string left = InputErrorOf([&] { (void)(Eigen::MatrixXd::Ones(3, 3) * e); });
  EXPECT_THAT(left, HasSubstr("matrix * expression"));
  EXPECT_THAT(left, HasSubstr("3x3 * 2x2"));
  const std::string right = InputErrorOf([&] { (void)(e * Eigen::MatrixXd::Ones(3, 1)); });
  EXPECT_THAT(right, HasSubstr("expression * matrix"));
  EXPECT_THAT(right, HasSubstr("2x2 * 3x1"));
}

TEST(LmiExpressionTest, InconsistentBlocksAreRejected) {
  const LmiExpression a(2, 2);
  const LmiExpression b(3, 2);
  const LmiExpression c(2, 1);
  EXPECT_THAT(InputErrorOf([&] {
                (void)LmiExpression::Block({{a, b}});
              }),
              HasSubstr("height differs"));
  EXPECT_THAT(InputErrorOf([&] {
                (void)LmiExpression::Block({{a}, {c}});
              }),
              HasSubstr("width differs"));
  EXPECT_THAT(InputErrorOf([&] {
                (void)LmiExpression::Block({{a, a}, {a}});
              }),
              HasSubstr("same number of blocks"));
  EXPECT_EQ(InputErrorOf([&] { (void)LmiExpression::Block({{a, c}, {b, {}}}); }), "<no error>");
}

TEST(LmiExpressionTest, MixingTwoProblemsIsRejected) {
  LmiProblem first;
  LmiProblem second;
  const LmiExpression x = first.Var(first.AddSymmetric("X", 2));
  const LmiExpression y = second.Var(second.AddSymmetric("Y", 2));
  EXPECT_NE(first.id(), second.id());
  EXPECT_THAT(InputErrorOf([&] { (void)(x + y); }), HasSubstr("two different LMI problems"));
  EXPECT_THAT(InputErrorOf([&] {
                (void)LmiExpression::Block({{x, y}});
              }),
              HasSubstr("two different LMI problems"));
  // A constant combines with either.
  EXPECT_EQ((x + LmiExpression::Constant(Eigen::MatrixXd::Identity(2, 2))).problem_id(),
            first.id());
}

TEST(LmiExpressionTest, SymmetrizedRequiresSquare) {
  EXPECT_THAT(InputErrorOf([] { (void)LmiExpression(2, 3).Symmetrized(); }),
              HasSubstr("not square"));
}

}  // namespace
}  // namespace lpv
