#include "lpv/model/interpolation.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "lpv/core/error.h"
#include "lpv/model/grid.h"

namespace lpv {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

RectilinearGrid MakeGrid(const std::vector<std::vector<double>>& axes) {
  std::vector<GridAxis> grid_axes;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    grid_axes.push_back({"p" + std::to_string(a), "1", axes[a]});
  }
  return RectilinearGrid(std::move(grid_axes));
}

// Non-uniform axes used throughout.
const std::vector<double> kAxis1D{-1.0, -0.3, 0.0, 0.15, 0.9, 2.5, 2.6, 4.0};
const std::vector<std::vector<double>> kAxes2D{{0.0, 0.2, 0.7, 1.0}, {-3.0, -1.0, 0.5}};
const std::vector<std::vector<double>> kAxes3D{
    {0.0, 0.1, 0.5, 1.0}, {10.0, 20.0, 45.0}, {-2.0, -1.5, 0.0, 0.25, 3.0}};

std::vector<double> RandomValues(std::size_t n, unsigned seed) {
  std::mt19937 engine(seed);
  std::uniform_real_distribution<double> dist(-10.0, 10.0);
  std::vector<double> v(n);
  for (double& x : v) x = dist(engine);
  return v;
}

void ExpectExactAtNodes(const std::vector<std::vector<double>>& axes, unsigned seed) {
  const RectilinearGrid grid = MakeGrid(axes);
  const MultilinearInterpolator interp(grid);
  const std::vector<double> values = RandomValues(grid.size(), seed);
  for (std::size_t flat = 0; flat < grid.size(); ++flat) {
    const Eigen::VectorXd point = grid.Point(flat);
    // Exact equality: at a node every weight is exactly 0 or 1 and every
    // alpha exactly 0 or 1, so the sum reproduces the stored double.
    EXPECT_EQ(interp.Interpolate(values.data(), point.data()), values[flat]) << "flat " << flat;
    CellLocation location;
    EXPECT_FALSE(interp.Locate(point.data(), &location)) << "a node is inside the grid";
  }
}

TEST(MultilinearInterpolatorTest, ExactAtEveryNode1D) { ExpectExactAtNodes({kAxis1D}, 1); }
TEST(MultilinearInterpolatorTest, ExactAtEveryNode2D) { ExpectExactAtNodes(kAxes2D, 2); }
TEST(MultilinearInterpolatorTest, ExactAtEveryNode3D) { ExpectExactAtNodes(kAxes3D, 3); }

TEST(MultilinearInterpolatorTest, ContinuousAcrossCellBoundaries) {
  const RectilinearGrid grid = MakeGrid(kAxes3D);
  const MultilinearInterpolator interp(grid);
  const std::vector<double> values = RandomValues(grid.size(), 4);
  // Other coordinates sit mid-cell; the tested coordinate is an interior
  // breakpoint approached from both sides by one ulp.
  const double mid[3] = {0.3, 30.0, 0.1};
  for (std::size_t a = 0; a < 3; ++a) {
    const std::vector<double>& points = kAxes3D[a];
    for (std::size_t i = 1; i + 1 < points.size(); ++i) {
      double below[3] = {mid[0], mid[1], mid[2]};
      double above[3] = {mid[0], mid[1], mid[2]};
      below[a] = std::nextafter(points[i], -kInf);
      above[a] = std::nextafter(points[i], kInf);
      CellLocation loc_below, loc_above;
      interp.Locate(below, &loc_below);
      interp.Locate(above, &loc_above);
      ASSERT_EQ(loc_below.lower[a] + 1, loc_above.lower[a]) << "the two sides use different cells";
      // 1e-12: values are O(10) and one ulp of the coordinate moves the
      // interpolant by ~|slope| * 1e-16; rounding adds a few ulps of 10.
      EXPECT_NEAR(interp.Interpolate(values.data(), below),
                  interp.Interpolate(values.data(), above), 1e-12)
          << "axis " << a << " breakpoint " << i;
    }
  }
}

TEST(MultilinearInterpolatorTest, OutOfRangeIsClampedAndFlagged) {
  const RectilinearGrid grid = MakeGrid(kAxes3D);
  const MultilinearInterpolator interp(grid);
  const std::vector<double> values = RandomValues(grid.size(), 5);
  const double inside[3] = {0.3, 30.0, 0.1};
  for (std::size_t a = 0; a < 3; ++a) {
    for (const bool high : {false, true}) {
      for (const double excess : {1e-9, 1.0, kInf}) {
        double outside[3] = {inside[0], inside[1], inside[2]};
        double boundary[3] = {inside[0], inside[1], inside[2]};
        boundary[a] = high ? kAxes3D[a].back() : kAxes3D[a].front();
        outside[a] = high ? boundary[a] + excess : boundary[a] - excess;
        CellLocation location;
        EXPECT_TRUE(interp.Locate(outside, &location));
        EXPECT_EQ(location.clamped_mask, std::uint32_t{1} << a);
        // Exact: the clamped coordinate is the boundary breakpoint itself, so
        // both evaluations perform identical arithmetic.
        EXPECT_EQ(interp.Interpolate(values.data(), outside),
                  interp.Interpolate(values.data(), boundary));
      }
    }
  }
  // Several axes out of range at once set several bits.
  const double corner_out[3] = {-5.0, 100.0, 0.1};
  CellLocation location;
  interp.Locate(corner_out, &location);
  EXPECT_EQ(location.clamped_mask, 0b011u);
}

TEST(MultilinearInterpolatorTest, NaNCoordinateTakesLowestBreakpointAndIsFlagged) {
  const RectilinearGrid grid = MakeGrid(kAxes2D);
  const MultilinearInterpolator interp(grid);
  const std::vector<double> values = RandomValues(grid.size(), 6);
  const double with_nan[2] = {0.5, kNaN};
  const double lowest[2] = {0.5, kAxes2D[1].front()};
  CellLocation location;
  EXPECT_TRUE(interp.Locate(with_nan, &location));
  EXPECT_EQ(location.clamped_mask, 0b10u);
  const double value = interp.Interpolate(values.data(), with_nan);
  EXPECT_TRUE(std::isfinite(value));
  EXPECT_EQ(value, interp.Interpolate(values.data(), lowest));  // Same arithmetic: exact.
}

TEST(MultilinearInterpolatorTest, ReproducesMultilinearFunctionAnywhere) {
  const RectilinearGrid grid = MakeGrid(kAxes3D);
  const MultilinearInterpolator interp(grid);
  const auto f = [](double x, double y, double z) {
    return 1.5 - 2.0 * x + 0.03 * y + 0.7 * z + 0.25 * x * y - 1.1 * x * z + 0.02 * y * z +
           0.5 * x * y * z;
  };
  std::vector<double> values(grid.size());
  for (std::size_t flat = 0; flat < grid.size(); ++flat) {
    const Eigen::VectorXd p = grid.Point(flat);
    values[flat] = f(p[0], p[1], p[2]);
  }
  std::mt19937 engine(7);
  std::uniform_real_distribution<double> ux(0.0, 1.0), uy(10.0, 45.0), uz(-2.0, 3.0);
  for (int k = 0; k < 2000; ++k) {
    const double rho[3] = {ux(engine), uy(engine), uz(engine)};
    // 1e-12: multilinear interpolation is exact for a function multilinear in
    // each cell; what remains is rounding (|f| <= ~100, a few dozen flops).
    EXPECT_NEAR(interp.Interpolate(values.data(), rho), f(rho[0], rho[1], rho[2]), 1e-12)
        << rho[0] << " " << rho[1] << " " << rho[2];
  }
}

TEST(MultilinearInterpolatorTest, WeightsAreNonNegativeAndSumToOne) {
  const RectilinearGrid grid = MakeGrid(kAxes3D);
  const MultilinearInterpolator interp(grid);
  std::mt19937 engine(8);
  std::uniform_real_distribution<double> ux(-0.5, 1.5), uy(0.0, 50.0), uz(-3.0, 4.0);
  for (int k = 0; k < 2000; ++k) {
    const double rho[3] = {ux(engine), uy(engine), uz(engine)};
    CellLocation location;
    interp.Locate(rho, &location);
    CornerWeights corners;
    interp.Weights(location, &corners);
    ASSERT_EQ(corners.count, 8u);
    double sum = 0.0;
    for (std::size_t c = 0; c < corners.count; ++c) {
      EXPECT_GE(corners.weight[c], 0.0);
      EXPECT_LT(corners.index[c], grid.size());
      sum += corners.weight[c];
    }
    // 4e-15: eight products of three factors in [0, 1], each rounded, then
    // summed: a few ulps of 1.
    EXPECT_NEAR(sum, 1.0, 4e-15);
  }
}

TEST(MultilinearInterpolatorTest, BinarySearchFindsEnclosingCell) {
  std::vector<double> axis;
  for (int i = 0; i < 20; ++i) axis.push_back(0.05 * i * i - 3.0);  // non-uniform
  const MultilinearInterpolator interp(MakeGrid({axis}));
  std::mt19937 engine(9);
  std::uniform_real_distribution<double> u(axis.front(), axis.back());
  for (int k = 0; k < 5000; ++k) {
    const double rho = u(engine);
    CellLocation location;
    interp.Locate(&rho, &location);
    ASSERT_LE(location.lower[0] + 1, axis.size() - 1);
    EXPECT_LE(axis[location.lower[0]], rho);
    EXPECT_LE(rho, axis[location.lower[0] + 1]);
    EXPECT_GE(location.alpha[0], 0.0);
    EXPECT_LE(location.alpha[0], 1.0);
  }
}

// The lesson's interpolate() (§11) on one scalar value per node: a linear
// scan for the first cell whose right node is >= rho, then the lerp.
double LessonInterpolate(const std::vector<double>& rho_nodes, const std::vector<double>& values,
                         double rho) {
  const double clamped = std::max(rho_nodes.front(), std::min(rho_nodes.back(), rho));
  for (std::size_t i = 0; i + 1 < rho_nodes.size(); ++i) {
    if (clamped <= rho_nodes[i + 1]) {
      const double alpha = (clamped - rho_nodes[i]) / (rho_nodes[i + 1] - rho_nodes[i]);
      return (1.0 - alpha) * values[i] + alpha * values[i + 1];
    }
  }
  return values.back();
}

TEST(MultilinearInterpolatorTest, MatchesLessonLinearScanIn1D) {
  const MultilinearInterpolator interp(MakeGrid({kAxis1D}));
  const std::vector<double> values = RandomValues(kAxis1D.size(), 10);
  std::mt19937 engine(11);
  std::uniform_real_distribution<double> u(-2.0, 5.0);  // includes out of range
  std::vector<double> samples(kAxis1D);
  for (int k = 0; k < 20000; ++k) samples.push_back(u(engine));
  for (const double rho : samples) {
    const double expected = LessonInterpolate(kAxis1D, values, rho);
    // 1e-15 relative: same cell, same alpha and the same (1-a) v0 + a v1, so
    // the results are expected bit-identical; at an interior node the two
    // searches may pick adjacent cells, which both give the node value.
    EXPECT_NEAR(interp.Interpolate(values.data(), &rho), expected,
                1e-15 * std::max(1.0, std::fabs(expected)))
        << "rho " << rho;
  }
}

TEST(MultilinearInterpolatorTest, SinglePointAxis) {
  const RectilinearGrid grid = MakeGrid({{0.0, 1.0, 3.0}, {5.0}});
  const MultilinearInterpolator interp(grid);
  const std::vector<double> values{2.0, 4.0, -8.0};
  const double on[2] = {2.0, 5.0};
  CellLocation location;
  EXPECT_FALSE(interp.Locate(on, &location));
  EXPECT_EQ(location.lower[1], 0u);
  EXPECT_EQ(location.alpha[1], 0.0);
  CornerWeights corners;
  interp.Weights(location, &corners);
  EXPECT_EQ(corners.count, 2u) << "a one-point axis does not double the corners";
  // alpha = 0.5 exactly; 0.5 * 4 + 0.5 * (-8) = -2 exactly.
  EXPECT_EQ(interp.Interpolate(values.data(), on), -2.0);
  const double off[2] = {2.0, 7.0};
  EXPECT_TRUE(interp.Locate(off, &location));
  EXPECT_EQ(location.clamped_mask, 0b10u);
  EXPECT_EQ(interp.Interpolate(values.data(), off), -2.0);

  const MultilinearInterpolator scalar(MakeGrid({{1.0}}));
  const double v = 42.0, rho = 1.0;
  EXPECT_EQ(scalar.Interpolate(&v, &rho), 42.0);
}

TEST(MultilinearInterpolatorTest, RejectsTooManyDimensions) {
  std::vector<std::vector<double>> axes(kMaxScheduleDims + 1, std::vector<double>{0.0, 1.0});
  EXPECT_THROW(MultilinearInterpolator{MakeGrid(axes)}, InputError);
  axes.pop_back();
  EXPECT_NO_THROW(MultilinearInterpolator{MakeGrid(axes)});
}

}  // namespace
}  // namespace lpv
