// Tests of ParameterMatrix: constant, polynomial (values and derivatives),
// polytopic and gridded (exact at grid points, multilinear in between).
#include "lpv/model/parameter_matrix.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "lpv/core/error.h"

namespace lpv {
namespace {

using ::testing::HasSubstr;

Eigen::MatrixXd M(std::initializer_list<std::initializer_list<double>> rows) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()),
                    static_cast<Eigen::Index>(rows.begin()->size()));
  Eigen::Index r = 0;
  for (const auto& row : rows) {
    Eigen::Index c = 0;
    for (double v : row) m(r, c++) = v;
    ++r;
  }
  return m;
}

Eigen::VectorXd V(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

// Polynomial over (th1, th2, th3): C0 + th1*th3 C1 + th1^2 C2 + th2 C3.
ParameterMatrix ThreeParameterPolynomial() {
  return ParameterMatrix::Polynomial(3, {{{0, 0, 0}, M({{1, 2}, {3, 4}})},
                                         {{1, 0, 1}, M({{0, 1}, {0, 0}})},
                                         {{2, 0, 0}, M({{0, 0}, {1, 0}})},
                                         {{0, 1, 0}, M({{1, 0}, {0, -1}})}});
}

TEST(ParameterMatrixTest, ConstantIgnoresParameters) {
  const ParameterMatrix m = ParameterMatrix::Constant(M({{1, 2, 3}}));
  EXPECT_EQ(m.form(), ParameterMatrix::Form::kConstant);
  EXPECT_EQ(m.rows(), 1);
  EXPECT_EQ(m.cols(), 3);
  EXPECT_EQ(m.Evaluate(V({0.3, 7.0})), M({{1, 2, 3}}));
  EXPECT_EQ(m.EvaluateWeights(V({0.5, 0.5})), M({{1, 2, 3}}));
  EXPECT_EQ(m.Derivative(V({}), 0), Eigen::MatrixXd::Zero(1, 3));
  EXPECT_EQ(m.Degree(), 0);
  EXPECT_THROW(ParameterMatrix::Constant(M({{std::nan("")}})), InputError);
}

TEST(ParameterMatrixTest, PolynomialMatchesHandComputedValue) {
  const ParameterMatrix m = ThreeParameterPolynomial();
  EXPECT_EQ(m.form(), ParameterMatrix::Form::kPolynomial);
  EXPECT_EQ(m.n_parameters(), 3u);
  EXPECT_EQ(m.Degree(), 2);
  // rho = (2, 5, -3): th1*th3 = -6, th1^2 = 4, th2 = 5. Integer arithmetic:
  // exact in double, so compared exactly.
  //   [[1, 2], [3, 4]] + (-6) [[0, 1], [0, 0]] + 4 [[0, 0], [1, 0]] + 5 [[1, 0], [0, -1]]
  EXPECT_EQ(m.Evaluate(V({2, 5, -3})), M({{6, -4}, {7, -1}}));
  EXPECT_EQ(m.Evaluate(V({0, 0, 0})), M({{1, 2}, {3, 4}}));
  EXPECT_THROW(m.Evaluate(V({1, 2})), std::invalid_argument);
  EXPECT_THROW(m.EvaluateWeights(V({1})), std::logic_error);
}

TEST(ParameterMatrixTest, PolynomialDerivativeHandComputed) {
  const ParameterMatrix m = ThreeParameterPolynomial();
  const Eigen::VectorXd rho = V({2, 5, -3});
  // d/dth1 = th3 C1 + 2 th1 C2; d/dth2 = C3; d/dth3 = th1 C1 (exact integers).
  EXPECT_EQ(m.Derivative(rho, 0), M({{0, -3}, {4, 0}}));
  EXPECT_EQ(m.Derivative(rho, 1), M({{1, 0}, {0, -1}}));
  EXPECT_EQ(m.Derivative(rho, 2), M({{0, 2}, {0, 0}}));
  EXPECT_THROW(m.Derivative(rho, 3), std::invalid_argument);
}

TEST(ParameterMatrixTest, PolynomialDerivativeMatchesFiniteDifferences) {
  // Cubic with cross terms at a non-integer point.
  const ParameterMatrix m =
      ParameterMatrix::Polynomial(2, {{{0, 0}, M({{0.3, -1.1}, {2.0, 0.7}})},
                                      {{1, 0}, M({{1.5, 0.0}, {-0.4, 2.2}})},
                                      {{2, 1}, M({{-0.8, 0.25}, {0.6, -1.3}})},
                                      {{0, 3}, M({{0.1, 0.9}, {-2.0, 0.5}})}});
  const Eigen::VectorXd rho = V({0.7, -1.3});
  // Central differences: truncation h^2/6 |d^3M| ~ 1e-10 and rounding
  // eps |M| / h ~ 1e-11 for h = 1e-5, so 1e-8 leaves two orders of margin
  // while still catching any wrong coefficient or exponent.
  constexpr double kH = 1e-5;
  constexpr double kTolerance = 1e-8;
  for (std::size_t j = 0; j < 2; ++j) {
    Eigen::VectorXd plus = rho, minus = rho;
    plus[static_cast<Eigen::Index>(j)] += kH;
    minus[static_cast<Eigen::Index>(j)] -= kH;
    const Eigen::MatrixXd fd = (m.Evaluate(plus) - m.Evaluate(minus)) / (2 * kH);
    EXPECT_LT((m.Derivative(rho, j) - fd).cwiseAbs().maxCoeff(), kTolerance) << "j = " << j;
  }
}

TEST(ParameterMatrixTest, PolynomialRejectsMalformedTerms) {
  EXPECT_THROW(ParameterMatrix::Polynomial(1, {}), InputError);
  EXPECT_THROW(ParameterMatrix::Polynomial(2, {{{1}, M({{1}})}}), InputError);
  EXPECT_THROW(ParameterMatrix::Polynomial(1, {{{-1}, M({{1}})}}), InputError);
  EXPECT_THROW(ParameterMatrix::Polynomial(1, {{{1}, M({{1}})}, {{1}, M({{2}})}}), InputError);
  EXPECT_THROW(ParameterMatrix::Polynomial(1, {{{0}, M({{1}})}, {{1}, M({{2, 3}})}}), InputError);
}

TEST(ParameterMatrixTest, MonomialNames) {
  EXPECT_EQ(MonomialName({0, 0}, {"a", "b"}), "1");
  EXPECT_EQ(MonomialName({2, 1}, {"a", "b"}), "a*a*b");
  EXPECT_EQ(MonomialName({0, 1}, {"th1", "th3"}), "th3");
  EXPECT_THROW(MonomialName({1}, {"a", "b"}), std::invalid_argument);
}

TEST(ParameterMatrixTest, PolytopeIsTheConvexCombination) {
  const ParameterMatrix m =
      ParameterMatrix::Polytopic({M({{-1, 0}, {0, -2}}), M({{-3, 1}, {0, -1}})});
  EXPECT_EQ(m.form(), ParameterMatrix::Form::kPolytopic);
  EXPECT_EQ(m.n_vertices(), 2u);
  EXPECT_EQ(m.n_parameters(), 0u);
  // Quarter weights are exact in binary.
  EXPECT_EQ(m.EvaluateWeights(V({0.25, 0.75})), M({{-2.5, 0.75}, {0, -1.25}}));
  EXPECT_EQ(m.EvaluateWeights(V({1, 0})), M({{-1, 0}, {0, -2}}));
  EXPECT_THROW(m.EvaluateWeights(V({0.5, 0.6})), std::invalid_argument);
  EXPECT_THROW(m.EvaluateWeights(V({1.5, -0.5})), std::invalid_argument);
  EXPECT_THROW(m.EvaluateWeights(V({1})), std::invalid_argument);
  EXPECT_THROW(m.Evaluate(V({0.5})), std::logic_error);
  EXPECT_THROW(m.Derivative(V({}), 0), std::logic_error);
  EXPECT_THROW(ParameterMatrix::Polytopic({}), InputError);
  EXPECT_THROW(ParameterMatrix::Polytopic({M({{1}}), M({{1, 2}})}), InputError);
}

RectilinearGrid Grid2D() {
  return RectilinearGrid({{"v", "m/s", {0.0, 1.0, 3.0}}, {"h", "m", {0.0, 2.0}}});
}

// f(v, h) = 1 + 2v - h + 0.5 v h: bilinear, so multilinear interpolation
// reproduces it inside every cell.
double Bilinear(double v, double h) { return 1.0 + 2.0 * v - h + 0.5 * v * h; }

ParameterMatrix GriddedBilinear() {
  const RectilinearGrid grid = Grid2D();
  std::vector<Eigen::MatrixXd> values;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const Eigen::VectorXd p = grid.Point(i);
    const double f = Bilinear(p[0], p[1]);
    values.push_back(M({{f, -f}}));
  }
  return ParameterMatrix::Gridded(grid, values);
}

TEST(ParameterMatrixTest, GriddedExactAtGridPoints) {
  const ParameterMatrix m = GriddedBilinear();
  EXPECT_EQ(m.form(), ParameterMatrix::Form::kGridded);
  EXPECT_EQ(m.n_parameters(), 2u);
  const RectilinearGrid grid = Grid2D();
  for (std::size_t i = 0; i < grid.size(); ++i) {
    EXPECT_EQ(m.Evaluate(grid.Point(i)), m.matrices()[i]) << "grid point " << i;
  }
  // Row-major, first parameter slowest: point 3 is (v=1, h=2).
  EXPECT_EQ(m.matrices()[3](0, 0), Bilinear(1.0, 2.0));
}

TEST(ParameterMatrixTest, GriddedIsMultilinearBetweenPoints) {
  const ParameterMatrix m = GriddedBilinear();
  // Reproduces a bilinear function up to rounding (a few ulps of values ~10).
  constexpr double kRounding = 1e-13;
  for (const auto& [v, h] :
       std::vector<std::pair<double, double>>{{0.3, 1.7}, {2.2, 0.4}, {1.0, 1.0}}) {
    const Eigen::MatrixXd value = m.Evaluate(V({v, h}));
    EXPECT_NEAR(value(0, 0), Bilinear(v, h), kRounding) << v << ", " << h;
    EXPECT_NEAR(value(0, 1), -Bilinear(v, h), kRounding) << v << ", " << h;
  }
  // Piecewise: data g = v^2 at v = 0, 1, 3 is interpolated linearly per cell,
  // (1 + 9) / 2 = 5 at v = 2 (not 4). Exact: halves of integers.
  const RectilinearGrid line({{"v", "", {0.0, 1.0, 3.0}}});
  const ParameterMatrix g = ParameterMatrix::Gridded(line, {M({{0}}), M({{1}}), M({{9}})});
  EXPECT_EQ(g.Evaluate(V({2.0}))(0, 0), 5.0);
  EXPECT_EQ(g.Evaluate(V({0.5}))(0, 0), 0.5);
  // Outside the grid: clamped to the nearest boundary value.
  EXPECT_EQ(g.Evaluate(V({-1.0}))(0, 0), 0.0);
  EXPECT_EQ(g.Evaluate(V({4.0}))(0, 0), 9.0);
  EXPECT_THROW(g.Evaluate(V({1.0, 2.0})), std::invalid_argument);
  EXPECT_THROW(g.Derivative(V({1.0}), 0), std::logic_error);
}

TEST(ParameterMatrixTest, GriddedRejectsMalformedValues) {
  const RectilinearGrid line({{"v", "", {0.0, 1.0}}});
  EXPECT_THROW(ParameterMatrix::Gridded(line, {M({{0}})}), InputError);
  EXPECT_THROW(ParameterMatrix::Gridded(line, {M({{0}}), M({{1, 2}})}), InputError);
  try {
    ParameterMatrix::Gridded(line, {M({{0}}), M({{std::numeric_limits<double>::infinity()}})});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("values[1][0][0]: entry is not finite (got inf)"));
  }
}

}  // namespace
}  // namespace lpv
