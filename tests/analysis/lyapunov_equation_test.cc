// Tests of lpv/analysis/lyapunov_equation.h against closed forms and the
// residual of the equation on random stable matrices (real and complex
// eigenvalues, so that both 1 x 1 and 2 x 2 Schur blocks occur).
#include "lpv/analysis/lyapunov_equation.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

namespace lpv {
namespace {

TEST(LyapunovEquationTest, ScalarAndDiagonalClosedForms) {
  // a x + x a + q = 0: x = q / (-2a).
  const std::optional<Eigen::MatrixXd> x = SolveLyapunov(Eigen::MatrixXd::Constant(1, 1, -0.25),
                                                         Eigen::MatrixXd::Constant(1, 1, 3.0));
  ASSERT_TRUE(x);
  EXPECT_DOUBLE_EQ((*x)(0, 0), 6.0);
  // Diagonal A: x_ij = q_ij / (-(a_i + a_j)).
  const Eigen::MatrixXd A = Eigen::Vector3d(-1.0, -2.0, -4.0).asDiagonal();
  const Eigen::MatrixXd Q = (Eigen::MatrixXd(3, 3) << 2, 1, 0, 1, 4, 3, 0, 3, 8).finished();
  const std::optional<Eigen::MatrixXd> X = SolveLyapunov(A, Q);
  ASSERT_TRUE(X);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR((*X)(i, j), Q(i, j) / -(A(i, i) + A(j, j)), 1e-15);
  }
}

TEST(LyapunovEquationTest, OscillatorClosedForm) {
  // A = [[0, 1], [-k, -c]], Q = I: X = [[(k^2 + k + c^2)/(2kc), 1/(2k)],
  // [1/(2k), (k + 1)/(2kc)]] (solve the 3 linear equations by hand).
  const double k = 2.0, c = 0.5;
  const Eigen::MatrixXd A = (Eigen::MatrixXd(2, 2) << 0, 1, -k, -c).finished();
  const std::optional<Eigen::MatrixXd> X = SolveLyapunov(A, Eigen::MatrixXd::Identity(2, 2));
  ASSERT_TRUE(X);
  EXPECT_NEAR((*X)(0, 0), (k * k + k + c * c) / (2 * k * c), 1e-14);
  EXPECT_NEAR((*X)(0, 1), 1.0 / (2 * k), 1e-14);
  EXPECT_NEAR((*X)(1, 1), (k + 1) / (2 * k * c), 1e-14);
}

TEST(LyapunovEquationTest, RandomStableMatricesHaveSmallResiduals) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int n : {2, 3, 5, 8, 13, 40}) {
    for (int trial = 0; trial < 4; ++trial) {
      Eigen::MatrixXd A(n, n);
      for (Eigen::Index k = 0; k < A.size(); ++k) A(k) = g(rng);
      // Shift to make it Hurwitz with a margin of 0.1.
      const double abscissa = Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues().real().maxCoeff();
      A -= (abscissa + 0.1) * Eigen::MatrixXd::Identity(n, n);
      const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
      const std::optional<Eigen::MatrixXd> X = SolveLyapunov(A, Q);
      ASSERT_TRUE(X) << n;
      const double residual = (A.transpose() * *X + *X * A + Q).norm();
      // Backward stable: residual of the order of eps ||A|| ||X||.
      EXPECT_LT(residual, 1e-12 * A.norm() * X->norm()) << n;
      EXPECT_EQ(*X, X->transpose());
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(*X).eigenvalues()(0), 0.0) << n;
    }
  }
}

TEST(LyapunovEquationTest, SingularEquationsAndBadInput) {
  // Eigenvalues +-i: lambda_1 + lambda_2 = 0, no unique solution.
  const Eigen::MatrixXd rotation = (Eigen::MatrixXd(2, 2) << 0, 1, -1, 0).finished();
  EXPECT_FALSE(SolveLyapunov(rotation, Eigen::MatrixXd::Identity(2, 2)));
  EXPECT_FALSE(SolveLyapunov(Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Identity(2, 2)));
  // An unstable A (no lambda_i + lambda_j = 0) still has a solution, which
  // is not positive definite.
  const std::optional<Eigen::MatrixXd> X =
      SolveLyapunov((Eigen::MatrixXd(2, 2) << 1, 0, 0, -2).finished(), Eigen::MatrixXd::Identity(2, 2));
  ASSERT_TRUE(X);
  EXPECT_LT((*X)(0, 0), 0.0);
  EXPECT_THROW(SolveLyapunov(Eigen::MatrixXd::Zero(2, 3), Eigen::MatrixXd::Identity(2, 2)), std::invalid_argument);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Identity(2, 2);
  nan(0, 1) = std::nan("");
  EXPECT_THROW(SolveLyapunov(nan, Eigen::MatrixXd::Identity(2, 2)), std::invalid_argument);
}

}  // namespace
}  // namespace lpv
