// Tests of lpv/lmi/definiteness.h: the lower bound is a lower bound (against
// long double eigenvalues), Jacobi scaling decides badly scaled matrices that
// the plain test cannot, and an error bound larger than the margin fails.
#include "lpv/lmi/definiteness.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <random>

namespace lpv {
namespace {

using LongMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using LongVector = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

// An upper bound of lambda_min(S) that stays accurate for rows in wildly
// different units: the smallest Rayleigh quotient v'Sv / v'v over the unit
// vectors (the diagonal) and v = D y, y the bottom eigenvector of the
// Jacobi-scaled D S D, all in long double. (A long double eigensolver on S
// itself is not a reference: its normwise error, eps ||S||, swamps the small
// eigenvalues of such matrices.)
long double RayleighUpperBound(const Eigen::MatrixXd& s) {
  const LongMatrix l = s.cast<long double>();
  const Eigen::Index n = l.rows();
  LongVector d(n);
  for (Eigen::Index i = 0; i < n; ++i) d(i) = 1.0L / std::sqrt(l(i, i));
  const LongMatrix h = d.asDiagonal() * l * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<LongMatrix> eig(h);
  const LongVector v = d.asDiagonal() * eig.eigenvectors().col(0);
  long double bound = (v.transpose() * l * v)(0) / v.squaredNorm();
  for (Eigen::Index i = 0; i < n; ++i) bound = std::min(bound, l(i, i));
  return bound;
}

// Cholesky of the Jacobi-scaled matrix in long double: the sign of S's
// definiteness, independently of the code under test.
bool LongDoubleCholesky(const Eigen::MatrixXd& s) {
  const LongMatrix l = s.cast<long double>();
  LongVector d(l.rows());
  for (Eigen::Index i = 0; i < l.rows(); ++i) {
    if (!(l(i, i) > 0.0L)) return false;
    d(i) = 1.0L / std::sqrt(l(i, i));
  }
  return Eigen::LLT<LongMatrix>(d.asDiagonal() * l * d.asDiagonal()).info() == Eigen::Success;
}

TEST(DefinitenessTest, LowerBoundIsBelowTheTrueSmallestEigenvalue) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int n : {1, 2, 4, 9}) {
    for (int trial = 0; trial < 50; ++trial) {
      Eigen::MatrixXd B(n, n);
      for (Eigen::Index k = 0; k < B.size(); ++k) B(k) = g(rng);
      Eigen::VectorXd d(n);
      for (int i = 0; i < n; ++i) d(i) = std::pow(10.0, 6.0 * g(rng));  // rows in wildly different units
      const Eigen::MatrixXd S = d.asDiagonal() * (B * B.transpose() + 1e-3 * Eigen::MatrixXd::Identity(n, n)) *
                                d.asDiagonal();
      const DefinitenessBound b = PositiveDefiniteBound(S);
      EXPECT_LE(static_cast<long double>(b.lower), RayleighUpperBound(S)) << n;
      if (b.positive) {
        EXPECT_TRUE(LongDoubleCholesky(S)) << n;
      }
      // S is positive definite by construction and its scaled form is well
      // conditioned (cond <= 1e3 (1 + ||B||^2)): the test must see it.
      EXPECT_TRUE(b.positive) << n;
    }
  }
}

TEST(DefinitenessTest, JacobiScalingDecidesASlowAndAFastMode) {
  // diag(1e-20, 1): the plain test cannot separate 1e-20 from rounding of a
  // unit-norm matrix, the scaled one can (and it is positive definite).
  const Eigen::MatrixXd S = Eigen::Vector2d(1e-20, 1.0).asDiagonal();
  const DefinitenessBound b = PositiveDefiniteBound(S);
  EXPECT_TRUE(b.positive);
  EXPECT_GT(b.lower, 0.0);
  EXPECT_LE(b.lower, 1e-20);
  // Coupled: [[1e-20, 1e-11], [1e-11, 1]] has lambda_min ~ 1e-20 - 1e-22 > 0.
  Eigen::MatrixXd C = S;
  C(0, 1) = C(1, 0) = 1e-11;
  EXPECT_TRUE(PositiveDefiniteBound(C).positive);
  // [[1e-20, 2e-10], [2e-10, 1]] is indefinite (det < 0).
  C(0, 1) = C(1, 0) = 2e-10;
  EXPECT_FALSE(PositiveDefiniteBound(C).positive);
}

TEST(DefinitenessTest, ErrorLargerThanTheMarginFails) {
  const Eigen::MatrixXd S = Eigen::Vector2d(1e-6, 1.0).asDiagonal();
  EXPECT_TRUE(PositiveDefiniteBound(S, Eigen::MatrixXd::Constant(2, 2, 1e-9)).positive);
  // An error of 2e-6 on every entry could make S_exact singular.
  EXPECT_FALSE(PositiveDefiniteBound(S, Eigen::MatrixXd::Constant(2, 2, 2e-6)).positive);
  EXPECT_FALSE(PositiveDefiniteBound(-Eigen::MatrixXd::Identity(3, 3)).positive);
  EXPECT_FALSE(PositiveDefiniteBound(Eigen::MatrixXd::Zero(2, 2)).positive);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Identity(2, 2);
  nan(1, 1) = std::nan("");
  EXPECT_FALSE(PositiveDefiniteBound(nan).positive);
}

TEST(DefinitenessTest, HelpersAreExact) {
  EXPECT_EQ(RoundingGamma(0), 0.0);
  EXPECT_GT(RoundingGamma(10), 10 * 2.2e-16);
  for (double v : {1e-300, 3e-7, 1.0, 2.0, 7.5e200}) {
    const double s = InverseSqrtPowerOfTwo(v);
    int e = 0;
    EXPECT_EQ(std::frexp(s, &e), 0.5) << v;  // a power of two
    EXPECT_GE(s * s * v, 0.25) << v;
    EXPECT_LT(s * s * v, 2.0) << v;
  }
}

}  // namespace
}  // namespace lpv
