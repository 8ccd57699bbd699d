// Tests of lpv/analysis/matrix_function.h: values and derivatives against
// closed forms and central differences, and the cell bounds against the
// largest norms found by dense sampling (a bound below a sampled value is a
// bug; the tests also check that the bounds are tight on small cells, so
// that refinement can close).
#include "lpv/analysis/matrix_function.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <random>
#include <stdexcept>

#include "lpv/core/error.h"
#include "lpv/model/grid.h"

namespace lpv {
namespace {

double Norm2(const Eigen::MatrixXd& m) { return Eigen::JacobiSVD<Eigen::MatrixXd>(m).singularValues()(0); }

// A 2 x 2 polynomial in two parameters with a cross term and a cube,
// written in the scaled coordinates theta_j = (rho_j - o_j) / s_j.
MatrixFunctionPtr SamplePolynomial() {
  PolynomialTerms terms;
  terms.push_back({{0, 0}, (Eigen::MatrixXd(2, 2) << 0, 1, -2, -1).finished()});
  terms.push_back({{1, 0}, (Eigen::MatrixXd(2, 2) << 0, 0, -0.5, 0.3).finished()});
  terms.push_back({{1, 1}, (Eigen::MatrixXd(2, 2) << 0.2, 0, 0, -0.4).finished()});
  terms.push_back({{0, 3}, (Eigen::MatrixXd(2, 2) << 0, 0.1, 0, 0).finished()});
  return MakePolynomialFunction(terms, Eigen::Vector2d(0.5, -1.0), Eigen::Vector2d(0.5, 2.0));
}

// Largest norm of F and of each derivative over `samples` random points of
// the cell (corners included).
CellBound SampledSup(const MatrixFunction& f, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                     int samples, std::mt19937* rng) {
  const auto d = static_cast<Eigen::Index>(f.dims());
  CellBound sup;
  sup.slope.assign(f.dims(), 0.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int s = 0; s < samples; ++s) {
    Eigen::VectorXd rho(d);
    for (Eigen::Index j = 0; j < d; ++j) {
      const double w = s < (1 << d) ? ((s >> j) & 1) : u(*rng);
      rho(j) = lo(j) + w * (hi(j) - lo(j));
    }
    sup.value = std::max(sup.value, Norm2(f.Evaluate(rho)));
    for (std::size_t i = 0; i < f.dims(); ++i) {
      // The derivative inside the cell (a gridded function's one-sided
      // derivative on a face belongs to the neighbouring piece): nudge
      // points on the faces normal to axis i inside.
      Eigen::VectorXd inside = rho;
      const auto ii = static_cast<Eigen::Index>(i);
      const double nudge = 1e-9 * (hi(ii) - lo(ii));
      inside(ii) = std::clamp(rho(ii), lo(ii) + nudge, hi(ii) - nudge);
      sup.slope[i] = std::max(sup.slope[i], Norm2(f.Derivative(inside, i)));
    }
  }
  return sup;
}

// Largest norm of each second derivative d2F/drho_i drho_j over `samples`
// random points strictly inside the cell, by central differences of
// Derivative (step h = 1e-5 of the width: truncation O(h^2) times third
// derivatives of size O(1), rounding O(1e-16 / h); the comparisons allow
// 1e-6 relative).
std::vector<double> SampledCurvature(const MatrixFunction& f, const Eigen::VectorXd& lo,
                                     const Eigen::VectorXd& hi, int samples, std::mt19937* rng) {
  const std::size_t d = f.dims();
  std::vector<double> sup(d * d, 0.0);
  std::uniform_real_distribution<double> u(0.01, 0.99);
  for (int s = 0; s < samples; ++s) {
    Eigen::VectorXd rho(static_cast<Eigen::Index>(d));
    for (std::size_t j = 0; j < d; ++j) {
      const auto jj = static_cast<Eigen::Index>(j);
      rho(jj) = lo(jj) + u(*rng) * (hi(jj) - lo(jj));
    }
    for (std::size_t i = 0; i < d; ++i) {
      for (std::size_t j = 0; j < d; ++j) {
        const auto jj = static_cast<Eigen::Index>(j);
        const double h = 1e-5 * (hi(jj) - lo(jj));
        Eigen::VectorXd up = rho, down = rho;
        up(jj) += h;
        down(jj) -= h;
        const Eigen::MatrixXd second = (f.Derivative(up, i) - f.Derivative(down, i)) / (2.0 * h);
        sup[i * d + j] = std::max(sup[i * d + j], Norm2(second));
      }
    }
  }
  return sup;
}

TEST(MatrixFunctionTest, PolynomialValueMatchesClosedForm) {
  const MatrixFunctionPtr f = SamplePolynomial();
  const Eigen::Vector2d rho(0.8, 1.0);  // theta = (0.6, 1.0)
  Eigen::MatrixXd expected(2, 2);
  expected << 0 + 0.2 * 0.6 * 1.0, 1 + 0.1 * 1.0, -2 - 0.5 * 0.6, -1 + 0.3 * 0.6 - 0.4 * 0.6;
  EXPECT_LT((f->Evaluate(rho) - expected).norm(), 1e-14);
}

TEST(MatrixFunctionTest, PolynomialDerivativeMatchesCentralDifferences) {
  const MatrixFunctionPtr f = SamplePolynomial();
  const Eigen::Vector2d rho(0.3, 0.7);
  const double h = 1e-6;
  for (std::size_t i = 0; i < 2; ++i) {
    Eigen::Vector2d up = rho, down = rho;
    up(static_cast<Eigen::Index>(i)) += h;
    down(static_cast<Eigen::Index>(i)) -= h;
    const Eigen::MatrixXd fd = (f->Evaluate(up) - f->Evaluate(down)) / (2 * h);
    // Central differences of a cubic: truncation ~h^2, rounding ~1e-16/h.
    EXPECT_LT((f->Derivative(rho, i) - fd).norm(), 1e-8) << "axis " << i;
  }
}

TEST(MatrixFunctionTest, PolynomialBoundsCoverSampledSupremum) {
  const MatrixFunctionPtr f = SamplePolynomial();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::Vector2d a(u(rng), u(rng)), b(u(rng), u(rng));
    const Eigen::Vector2d lo = a.cwiseMin(b), hi = a.cwiseMax(b);
    const CellBound bound = f->Bound(lo, hi);
    const CellBound sup = SampledSup(*f, lo, hi, 400, &rng);
    EXPECT_GE(bound.value, sup.value * (1 - 1e-12)) << "trial " << trial;
    for (std::size_t i = 0; i < 2; ++i) EXPECT_GE(bound.slope[i], sup.slope[i] * (1 - 1e-12));
  }
}

TEST(MatrixFunctionTest, PolynomialBoundsAreTightOnSmallCells) {
  const MatrixFunctionPtr f = SamplePolynomial();
  const Eigen::Vector2d c(0.4, -0.2);
  const Eigen::Vector2d r(1e-7, 1e-7);
  const CellBound bound = f->Bound(c - r, c + r);
  // The bound is ||F(c)|| plus terms proportional to the half-width.
  EXPECT_NEAR(bound.value, Norm2(f->Evaluate(c)), 1e-5);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_NEAR(bound.slope[i], Norm2(f->Derivative(c, i)), 1e-5);
}

ParameterMatrix SampleGridded() {
  RectilinearGrid grid({GridAxis{"a", "", {0.0, 1.0, 3.0}}, GridAxis{"b", "", {-1.0, 1.0}}});
  std::vector<Eigen::MatrixXd> values;
  for (int k = 0; k < 6; ++k) {
    values.push_back((Eigen::MatrixXd(2, 2) << k, 1 - k * k, 0.5 * k, -1 - k % 3).finished());
  }
  return ParameterMatrix::Gridded(grid, values);
}

TEST(MatrixFunctionTest, GriddedBoundsCoverSampledSupremumInsideGridCells) {
  const MatrixFunctionPtr f = MakeFunction(SampleGridded(), 2);
  std::mt19937 rng(3);
  // Sub-cells of the two grid cells of axis a, and beyond the grid (clamped).
  const std::vector<std::pair<double, double>> a_ranges{{0.0, 1.0}, {0.2, 0.7}, {1.0, 3.0},
                                                        {1.5, 2.0}, {3.0, 4.0}, {-1.0, 0.0}};
  for (const auto& [a0, a1] : a_ranges) {
    const Eigen::Vector2d lo(a0, -1.0), hi(a1, 0.5);
    const CellBound bound = f->Bound(lo, hi);
    const CellBound sup = SampledSup(*f, lo, hi, 300, &rng);
    EXPECT_GE(bound.value, sup.value * (1 - 1e-12)) << a0 << ".." << a1;
    // Exact: the norm of a multilinear function is largest at a corner,
    // which the sample includes.
    EXPECT_NEAR(bound.value, sup.value, 1e-12 * bound.value) << a0 << ".." << a1;
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_GE(bound.slope[i], sup.slope[i] * (1 - 1e-9)) << a0 << ".." << a1 << " axis " << i;
      EXPECT_NEAR(bound.slope[i], sup.slope[i], 1e-6 * std::max(1.0, bound.slope[i]));
    }
  }
}

TEST(MatrixFunctionTest, GriddedCellMayNotStraddleAGridPoint) {
  const MatrixFunctionPtr f = MakeFunction(SampleGridded(), 2);
  EXPECT_THROW(f->Bound(Eigen::Vector2d(0.5, -1.0), Eigen::Vector2d(1.5, 1.0)), std::invalid_argument);
  EXPECT_NO_THROW(f->Bound(Eigen::Vector2d(1.0, -1.0), Eigen::Vector2d(1.0, 1.0)));
  EXPECT_EQ(f->Breakpoints()[0], (std::vector<double>{0.0, 1.0, 3.0}));
}

TEST(MatrixFunctionTest, CompositionsBoundProductsAndSums) {
  const MatrixFunctionPtr p = SamplePolynomial();
  const MatrixFunctionPtr g = MakeFunction(SampleGridded(), 2);
  const MatrixFunctionPtr h = Sum(Product(Transposed(p), g), Scaled(-2.0, g));
  std::mt19937 rng(11);
  const Eigen::Vector2d lo(1.2, -0.8), hi(2.5, 0.9);
  const CellBound bound = h->Bound(lo, hi);
  const CellBound sup = SampledSup(*h, lo, hi, 400, &rng);
  EXPECT_GE(bound.value, sup.value);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_GE(bound.slope[i], sup.slope[i]);
  const Eigen::Vector2d rho(1.7, 0.1);
  const Eigen::MatrixXd expected = p->Evaluate(rho).transpose() * g->Evaluate(rho) - 2.0 * g->Evaluate(rho);
  EXPECT_LT((h->Evaluate(rho) - expected).norm(), 1e-13);
  EXPECT_EQ(h->Breakpoints()[0], (std::vector<double>{0.0, 1.0, 3.0}));
}

TEST(MatrixFunctionTest, CurvatureBoundsCoverSampledSecondDerivatives) {
  const MatrixFunctionPtr p = SamplePolynomial();
  const MatrixFunctionPtr g = MakeFunction(SampleGridded(), 2);
  const MatrixFunctionPtr blocks = Block({{p, g}, {Transposed(g), Scaled(3.0, p)}});
  const MatrixFunctionPtr h = Sum(Product(Transposed(p), Product(g, p)), Scaled(-2.0, g));
  std::mt19937 rng(5);
  // Inside the grid cell a in [1, 3], b in [-1, 1] (a cell may not straddle
  // a grid point).
  const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> cells{
      {Eigen::Vector2d(1.2, -0.8), Eigen::Vector2d(2.5, 0.9)},
      {Eigen::Vector2d(1.0, -1.0), Eigen::Vector2d(3.0, 1.0)},
      {Eigen::Vector2d(2.0, 0.1), Eigen::Vector2d(2.01, 0.12)}};
  for (const MatrixFunctionPtr& f : {p, g, blocks, h}) {
    for (const auto& [lo, hi] : cells) {
      const CellBound bound = f->Bound(lo, hi);
      ASSERT_EQ(bound.curvature.size(), 4U);
      const std::vector<double> sup = SampledCurvature(*f, lo, hi, 200, &rng);
      for (std::size_t k = 0; k < 4; ++k) {
        EXPECT_GE(bound.curvature[k], sup[k] * (1 - 1e-6) - 1e-9) << "entry " << k;
      }
      EXPECT_EQ(bound.curvature[1], bound.curvature[2]);  // symmetric
    }
  }
  // Multilinear pieces: no curvature along an axis, and the mixed bound is
  // exact (the mixed derivative is multilinear in the other axes, constant
  // here with two axes).
  const CellBound gb = g->Bound(cells[0].first, cells[0].second);
  EXPECT_EQ(gb.curvature[0], 0.0);
  EXPECT_EQ(gb.curvature[3], 0.0);
  const std::vector<double> gs = SampledCurvature(*g, cells[0].first, cells[0].second, 20, &rng);
  EXPECT_NEAR(gb.curvature[1], gs[1], 1e-6 * gb.curvature[1]);
  // The polynomial's bound tends to the second derivative's norm at the
  // centre on small cells.
  const Eigen::Vector2d c(0.4, -0.2), r(1e-7, 1e-7);
  const CellBound pb = p->Bound(c - r, c + r);
  const std::vector<double> ps = SampledCurvature(*p, c - r, c + r, 5, &rng);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_NEAR(pb.curvature[k], ps[k], 1e-4 * std::max(1.0, ps[k]));
}

TEST(MatrixFunctionTest, RejectsBadData) {
  PolynomialTerms terms{{{0}, Eigen::MatrixXd::Identity(2, 2)}};
  EXPECT_THROW(MakePolynomialFunction(terms, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1)),
               InputError);
  EXPECT_THROW(MakePolynomialFunction({}, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1)), InputError);
  PolynomialTerms bad{{{0, 1}, Eigen::MatrixXd::Identity(2, 2)}};
  EXPECT_THROW(MakePolynomialFunction(bad, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1)), InputError);
  const MatrixFunctionPtr f = SamplePolynomial();
  EXPECT_THROW(f->Evaluate(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(f->Bound(Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 0)), std::invalid_argument);
  EXPECT_THROW(Product(f, MakeConstantFunction(Eigen::MatrixXd::Ones(3, 1), 2)), std::invalid_argument);
  EXPECT_THROW(Sum(f, MakeConstantFunction(Eigen::MatrixXd::Ones(2, 2), 1)), std::invalid_argument);
}

}  // namespace
}  // namespace lpv
