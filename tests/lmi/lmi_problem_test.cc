// Tests of lpv/lmi/lmi_problem: the scalar layout of the decision variables,
// the sparse affine coefficients against the structured evaluation, the
// checks of AddLmi / AddEquality / SetObjective, and the equality rows.
#include "lpv/lmi/lmi_problem.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <random>

#include "tests/support/input_error_of.h"

namespace lpv {
namespace {

using ::lpv::testing_support::InputErrorOf;
using ::testing::HasSubstr;

Eigen::MatrixXd Random(std::mt19937& rng, int rows, int cols) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Eigen::MatrixXd M(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) M(i, j) = u(rng);
  }
  return M;
}

// F0 + sum_k x_k F_k from the sparse coefficients, and a bound on the size of
// the numbers summed (|F0| + sum_k |x_k| |F_k|, entrywise max), the scale of
// the rounding errors of either evaluation.
Eigen::MatrixXd FromCoefficients(const AffineCoefficients& c, const Eigen::VectorXd& x,
                                 double* scale) {
  Eigen::MatrixXd value = c.constant;
  *scale = c.constant.size() == 0 ? 0.0 : c.constant.cwiseAbs().maxCoeff();
  for (std::size_t n = 0; n < c.scalars.size(); ++n) {
    const Eigen::MatrixXd Fk(c.terms[n]);
    value += x[c.scalars[n]] * Fk;
    *scale += std::fabs(x[c.scalars[n]]) * Fk.cwiseAbs().maxCoeff();
  }
  return value;
}

TEST(LmiProblemTest, ScalarLayoutOfVariables) {
  LmiProblem problem;
  const VariableId p = problem.AddSymmetric("P", 3);
  const VariableId k = problem.AddFull("K", 2, 3);
  const VariableId t = problem.AddScalar("t");
  EXPECT_EQ(problem.num_scalars(), 6 + 6 + 1);
  EXPECT_EQ(problem.variable(p).offset, 0);
  EXPECT_EQ(problem.variable(k).offset, 6);
  EXPECT_EQ(problem.variable(t).offset, 12);
  Eigen::VectorXd x(13);
  for (int i = 0; i < 13; ++i) x[i] = i;
  // Upper triangle row by row: P(0,0..2) = 0 1 2, P(1,1..2) = 3 4, P(2,2) = 5.
  Eigen::MatrixXd P(3, 3);
  P << 0, 1, 2, 1, 3, 4, 2, 4, 5;
  EXPECT_EQ(problem.VariableValue(p, x), P);
  Eigen::MatrixXd K(2, 3);
  K << 6, 7, 8, 9, 10, 11;  // row-major
  EXPECT_EQ(problem.VariableValue(k, x), K);
  EXPECT_EQ(problem.VariableValue(t, x), Eigen::MatrixXd::Constant(1, 1, 12));
  EXPECT_EQ(problem.ScalarName(4), "P(1,2)");
  EXPECT_EQ(problem.ScalarName(10), "K(1,1)");
  EXPECT_EQ(problem.ScalarName(12), "t");
  // SetVariableValue is the inverse of VariableValue.
  Eigen::VectorXd y = Eigen::VectorXd::Zero(13);
  problem.SetVariableValue(p, P, &y);
  problem.SetVariableValue(k, K, &y);
  problem.SetVariableValue(t, Eigen::MatrixXd::Constant(1, 1, 12), &y);
  EXPECT_EQ(y, x);
  EXPECT_THROW(problem.SetVariableValue(k, P, &y), InputError);
  Eigen::VectorXd short_x(3);
  EXPECT_THROW(problem.SetVariableValue(p, P, &short_x), InputError);
}

TEST(LmiProblemTest, CoefficientsOfSymmetricFullAndTransposedVariables) {
  LmiProblem problem;
  const VariableId p = problem.AddSymmetric("P", 2);
  const VariableId k = problem.AddFull("K", 2, 2);
  // P(0,1) (scalar 1) multiplies E01 + E10.
  AffineCoefficients c = problem.Coefficients(problem.Var(p));
  ASSERT_EQ(c.scalars, (std::vector<int>{0, 1, 2}));
  Eigen::MatrixXd sym(2, 2);
  sym << 0, 1, 1, 0;
  EXPECT_EQ(Eigen::MatrixXd(c.terms[1]), sym);
  // K(0,1) (scalar 4) multiplies E01 in K and E10 in K'.
  c = problem.Coefficients(problem.Var(k));
  ASSERT_EQ(c.scalars, (std::vector<int>{3, 4, 5, 6}));
  Eigen::MatrixXd e01 = Eigen::MatrixXd::Zero(2, 2);
  e01(0, 1) = 1;
  EXPECT_EQ(Eigen::MatrixXd(c.terms[1]), e01);
  c = problem.Coefficients(problem.Var(k).Transposed());
  EXPECT_EQ(Eigen::MatrixXd(c.terms[1]), Eigen::MatrixXd(e01.transpose()));
  // Exact cancellation drops the scalar: P - P has no coefficients.
  EXPECT_TRUE(problem.Coefficients(problem.Var(p) - problem.Var(p)).scalars.empty());
}

// Evaluate (structured: L X R with the variable's matrix) against the sparse
// coefficients F0 + sum x_k F_k on random problems with every kind of term.
// Both sum the same products in a different order, so they differ only by
// rounding: a few dozen operations per entry on numbers bounded by `scale`
// give |difference| <~ 100 * 2.2e-16 * scale; 1e-12 * scale leaves a margin
// of ~50x and still catches any wrong coefficient (which is O(scale)).
TEST(LmiProblemTest, StructuredEvaluationMatchesCoefficientsOnRandomProblems) {
  for (unsigned seed = 1; seed <= 25; ++seed) {
    std::mt19937 rng(seed);
    LmiProblem problem;
    const VariableId p = problem.AddSymmetric("P", 3);
    const VariableId k = problem.AddFull("K", 2, 3);
    const VariableId t = problem.AddScalar("t");
    const LmiExpression P = problem.Var(p);
    const LmiExpression K = problem.Var(k);
    const LmiExpression e1 = Random(rng, 4, 3) * P * Random(rng, 3, 4);
    const LmiExpression e2 = (Random(rng, 4, 2) * K * Random(rng, 3, 4)).Transposed();
    const LmiExpression e3 = problem.Scaled(t, Random(rng, 4, 4));
    const LmiExpression e4 =
        LmiExpression::Block({{P * Random(rng, 3, 3), {}}, {{}, problem.Var(t)}});
    const LmiExpression e5 = LmiExpression::Constant(Random(rng, 4, 4));
    const LmiExpression e6 = Random(rng, 4, 4) * (e1 + e4).Transposed() * Random(rng, 4, 4);
    const LmiExpression e7 =
        LmiExpression::Block({{K.Transposed() * Random(rng, 2, 1), Random(rng, 3, 2) * K},
                              {problem.Var(t), LmiExpression(1, 3)}});
    const LmiExpression F = e1 + e2 - e3 + 2.5 * e4 + e5 + e6 - e7 + (e1 * 0.5).Symmetrized();
    Eigen::VectorXd x = Random(rng, problem.num_scalars(), 1);
    double scale = 0.0;
    const Eigen::MatrixXd expected = FromCoefficients(problem.Coefficients(F), x, &scale);
    const Eigen::MatrixXd actual = problem.Evaluate(F, x);
    ASSERT_GT(scale, 1.0);
    EXPECT_LE((actual - expected).cwiseAbs().maxCoeff(), 1e-12 * scale) << "seed " << seed;
    // The expression operations against dense arithmetic on the values, to
    // rounding: transposition evaluates (L X R)' as (R' X') L', another
    // association of the same products (bound: scale as above); products
    // and blocks with B, D of entries <= 2 (4 * 4 * 2 * 2 * scale bounds the
    // numbers summed); blocks copy values exactly.
    EXPECT_LE((problem.Evaluate(F.Transposed(), x) - actual.transpose()).cwiseAbs().maxCoeff(),
              1e-12 * scale)
        << "seed " << seed;
    const Eigen::MatrixXd B = Random(rng, 2, 4);
    const Eigen::MatrixXd D = Random(rng, 4, 3);
    EXPECT_LE((problem.Evaluate(B * F * D, x) - B * actual * D).cwiseAbs().maxCoeff(),
              1e-12 * 64.0 * scale)
        << "seed " << seed;
    const Eigen::MatrixXd block = problem.Evaluate(LmiExpression::Block({{F, {}}, {{}, -F}}), x);
    EXPECT_EQ(block.topLeftCorner(4, 4), actual);
    EXPECT_EQ(block.bottomRightCorner(4, 4), -actual);
    EXPECT_EQ(block.topRightCorner(4, 4), Eigen::MatrixXd::Zero(4, 4));
  }
}

TEST(LmiProblemTest, TraceFunctionalIsTraceOfWX) {
  std::mt19937 rng(7);
  LmiProblem problem;
  const VariableId p = problem.AddSymmetric("P", 3);
  const VariableId k = problem.AddFull("K", 2, 3);
  const Eigen::VectorXd x = Random(rng, problem.num_scalars(), 1);
  const Eigen::MatrixXd W = Random(rng, 3, 3);
  const Eigen::MatrixXd V = Random(rng, 3, 2);
  // A few products of O(1) numbers: 1e-13 is ~100x their rounding error.
  EXPECT_NEAR(problem.TraceFunctional(p, W).dot(x), (W * problem.VariableValue(p, x)).trace(),
              1e-13);
  EXPECT_NEAR(problem.TraceFunctional(k, V).dot(x), (V * problem.VariableValue(k, x)).trace(),
              1e-13);
  EXPECT_THAT(InputErrorOf([&] { (void)problem.TraceFunctional(k, W); }), HasSubstr("cols x rows"));
}

TEST(LmiProblemTest, ObjectiveIsExtendedWithZerosForLaterVariables) {
  LmiProblem problem;
  const VariableId t = problem.AddScalar("t");
  problem.SetObjective(Eigen::VectorXd::Constant(1, -1.0), 2.0);
  problem.AddSymmetric("P", 2);
  ASSERT_EQ(problem.objective().size(), 4);
  EXPECT_EQ(problem.objective(), (Eigen::VectorXd(4) << -1, 0, 0, 0).finished());
  EXPECT_EQ(problem.objective_constant(), 2.0);
  EXPECT_EQ(problem.variable(t).offset, 0);
  EXPECT_THAT(InputErrorOf([&] { problem.SetObjective(Eigen::VectorXd::Zero(3)); }),
              HasSubstr("3 entries, 4 scalars"));
  Eigen::VectorXd bad = Eigen::VectorXd::Zero(4);
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(InputErrorOf([&] { problem.SetObjective(bad); }), HasSubstr("P(0,1)"));
}

TEST(LmiProblemTest, NonSymmetricLmiIsRejected) {
  LmiProblem problem;
  const VariableId p = problem.AddSymmetric("P", 2);
  Eigen::MatrixXd A(2, 2);
  A << 0, 1, -2, -3;
  const std::string message =
      InputErrorOf([&] { problem.AddLmi("lyap", A.transpose() * problem.Var(p)); });
  EXPECT_THAT(message, HasSubstr("LMI 'lyap'"));
  EXPECT_THAT(message, HasSubstr("coefficient matrix of P(0,0) is not symmetric"));
  EXPECT_EQ(InputErrorOf([&] {
              problem.AddLmi("lyap", -(A.transpose() * problem.Var(p) + problem.Var(p) * A));
            }),
            "<no error>");
  EXPECT_EQ(problem.lmis().size(), 1u);
}

TEST(LmiProblemTest, SymmetryIsCheckedToOneETwelveRelative) {
  LmiProblem problem;
  const VariableId t = problem.AddScalar("t");
  Eigen::MatrixXd M(2, 2);
  M << 4, 1, 1, 2;
  Eigen::MatrixXd slightly = M;
  slightly(0, 1) += 1e-13;  // 2.5e-14 relative to max |entry| 4: accepted
  EXPECT_EQ(InputErrorOf([&] { problem.AddLmi("ok", problem.Scaled(t, slightly)); }), "<no error>");
  Eigen::MatrixXd clearly = M;
  clearly(0, 1) += 1e-10;  // 2.5e-11 relative: rejected
  EXPECT_THAT(InputErrorOf([&] { problem.AddLmi("coef", problem.Scaled(t, clearly)); }),
              HasSubstr("coefficient matrix of t is not symmetric"));
  EXPECT_THAT(InputErrorOf([&] { problem.AddLmi("const", LmiExpression::Constant(clearly)); }),
              HasSubstr("constant term is not symmetric"));
}

TEST(LmiProblemTest, NonSquareLmiIsRejected) {
  LmiProblem problem;
  const VariableId k = problem.AddFull("K", 2, 3);
  const std::string message = InputErrorOf([&] { problem.AddLmi("k", problem.Var(k)); });
  EXPECT_THAT(message, HasSubstr("LMI 'k'"));
  EXPECT_THAT(message, HasSubstr("not square (got 2x3)"));
}

TEST(LmiProblemTest, NanInConstantOrCoefficientIsRejected) {
  LmiProblem problem;
  const VariableId p = problem.AddSymmetric("P", 2);
  Eigen::MatrixXd bad = Eigen::MatrixXd::Identity(2, 2);
  bad(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(
      InputErrorOf([&] { problem.AddLmi("c", problem.Var(p) + LmiExpression::Constant(bad)); }),
      HasSubstr("NaN or inf in the constant term"));
  EXPECT_THAT(InputErrorOf([&] { problem.AddLmi("k", bad * problem.Var(p) * bad); }),
              HasSubstr("NaN or inf in a coefficient of variable 'P'"));
  bad(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THAT(InputErrorOf([&] { problem.AddEquality("e", problem.Var(p) * bad); }),
              HasSubstr("equality 'e': NaN or inf in a coefficient of variable 'P'"));
  EXPECT_TRUE(problem.lmis().empty());
  EXPECT_TRUE(problem.equalities().empty());
}

TEST(LmiProblemTest, ExpressionOfAnotherProblemIsRejected) {
  LmiProblem first;
  LmiProblem second;
  const VariableId q = second.AddSymmetric("Q", 2);
  first.AddSymmetric("P", 2);
  EXPECT_THAT(InputErrorOf([&] { first.AddLmi("q", second.Var(q)); }),
              HasSubstr("belongs to another LMI problem"));
  EXPECT_THAT(InputErrorOf([&] { (void)first.Coefficients(second.Var(q)); }),
              HasSubstr("belongs to another LMI problem"));
}

TEST(LmiProblemTest, NegativeOrNanMarginIsRejected) {
  LmiProblem problem;
  const LmiExpression P = problem.Var(problem.AddSymmetric("P", 2));
  EXPECT_THAT(InputErrorOf([&] { problem.AddLmi("p", P, -1e-3); }),
              HasSubstr("LMI 'p': margin: must be finite and >= 0 (got -0.001)"));
  EXPECT_THAT(InputErrorOf([&] { problem.AddLmi("p", P, std::nan("")); }), HasSubstr("(got NaN)"));
  EXPECT_EQ(InputErrorOf([&] { problem.AddLmi("p", P, 1e-6); }), "<no error>");
  EXPECT_EQ(problem.lmis().at(0).margin, 1e-6);
}

TEST(LmiProblemTest, BadVariablesAreRejected) {
  LmiProblem problem;
  problem.AddSymmetric("P", 2);
  EXPECT_THAT(InputErrorOf([&] { problem.AddFull("P", 1, 2); }),
              HasSubstr("duplicate name (got P)"));
  EXPECT_THAT(InputErrorOf([&] { problem.AddScalar(""); }), HasSubstr("must not be empty"));
  EXPECT_THAT(InputErrorOf([&] { problem.AddSymmetric("Q", 0); }),
              HasSubstr("size must be positive (got 0x0)"));
  EXPECT_THAT(InputErrorOf([&] { (void)problem.Var(VariableId{5}); }),
              HasSubstr("no such variable"));
  EXPECT_THAT(
      InputErrorOf([&] { (void)problem.Scaled(VariableId{0}, Eigen::MatrixXd::Ones(2, 2)); }),
      HasSubstr("is not a scalar"));
}

TEST(LmiProblemTest, EqualityRowsUseTheUpperTriangleOfSymmetricEqualities) {
  LmiProblem problem;
  const VariableId p = problem.AddSymmetric("P", 2);
  const VariableId k = problem.AddFull("K", 1, 2);
  // tr(P) - 2 = 0: one row, P(0,0) + P(1,1) - 2.
  const LmiExpression trace = Eigen::MatrixXd::Identity(2, 2).row(0) * problem.Var(p) *
                                  Eigen::MatrixXd::Identity(2, 2).col(0) +
                              Eigen::MatrixXd::Identity(2, 2).row(1) * problem.Var(p) *
                                  Eigen::MatrixXd::Identity(2, 2).col(1) -
                              LmiExpression::Constant(Eigen::MatrixXd::Constant(1, 1, 2.0));
  problem.AddEquality("trace", trace);
  // P = I: symmetric, three rows; K = [1, 2]: two rows.
  problem.AddEquality("P",
                      problem.Var(p) - LmiExpression::Constant(Eigen::MatrixXd::Identity(2, 2)));
  problem.AddEquality(
      "K", problem.Var(k) - LmiExpression::Constant((Eigen::MatrixXd(1, 2) << 1, 2).finished()));
  EXPECT_TRUE(problem.equalities()[1].symmetric);
  EXPECT_FALSE(problem.equalities()[2].symmetric);
  const LinearEqualities rows = problem.EqualityRows();
  Eigen::MatrixXd A(6, 5);
  A << 1, 0, 1, 0, 0,  //
      1, 0, 0, 0, 0,   //
      0, 1, 0, 0, 0,   //
      0, 0, 1, 0, 0,   //
      0, 0, 0, 1, 0,   //
      0, 0, 0, 0, 1;
  EXPECT_EQ(Eigen::MatrixXd(rows.A), A);
  EXPECT_EQ(rows.b, (Eigen::VectorXd(6) << -2, -1, 0, -1, -1, -2).finished());
  EXPECT_EQ(rows.constraint, (std::vector<int>{0, 1, 1, 1, 2, 2}));
  EXPECT_EQ(rows.entry_row, (std::vector<int>{0, 0, 0, 1, 0, 0}));
  EXPECT_EQ(rows.entry_col, (std::vector<int>{0, 0, 1, 1, 0, 1}));
}

}  // namespace
}  // namespace lpv
