// Tests of RectilinearGrid: validation messages (source, field, value),
// row-major strides with the first axis slowest, flat index <-> multi-index
// round trip, Point and equality.
#include "lpv/model/grid.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "tests/support/input_error_of.h"

namespace lpv {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using testing_support::InputErrorOf;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// 3 x 4 x 2 grid, non-uniform.
RectilinearGrid Grid342() {
  return RectilinearGrid({{"mach", "1", {0.3, 0.5, 0.8}},
                          {"alt", "km", {0.0, 2.0, 5.0, 11.0}},
                          {"mass", "t", {40.0, 70.0}}});
}

TEST(RectilinearGridTest, ValidationNamesSourceFieldAndValue) {
  EXPECT_EQ(InputErrorOf([] { RectilinearGrid({}, "table grid"); }),
            "table grid: axes: a grid needs at least one axis");
  EXPECT_EQ(InputErrorOf([] {
              RectilinearGrid({{"", "1", {0.0}}}, "g");
            }),
            "g: axes[0].name: empty axis name");
  EXPECT_EQ(InputErrorOf([] {
              RectilinearGrid({{"a", "1", {0.0}}, {"a", "m", {1.0}}}, "g");
            }),
            "g: axes[1].name: duplicate axis name (got 'a')");
  EXPECT_EQ(InputErrorOf([] {
              RectilinearGrid({{"a", "1", {0.0}}, {"b", "m", {}}}, "g");
            }),
            "g: axes[1].points: axis has no points");
  EXPECT_EQ(InputErrorOf([] {
              RectilinearGrid({{"a", "1", {0.0, kNaN}}}, "g");
            }),
            "g: axes[0].points[1]: breakpoint is not finite (got NaN)");
  EXPECT_EQ(InputErrorOf([] {
              RectilinearGrid({{"a", "1", {-kInf, 0.0}}}, "g");
            }),
            "g: axes[0].points[0]: breakpoint is not finite (got -inf)");
  EXPECT_EQ(InputErrorOf([] {
              RectilinearGrid({{"a", "1", {0.0, 1.0, 1.0}}}, "g");
            }),
            "g: axes[0].points[2]: breakpoints must be strictly increasing (got 1 then 1)");
  EXPECT_EQ(InputErrorOf([] {
              RectilinearGrid({{"a", "1", {0.0, 2.5, 1.0}}}, "g");
            }),
            "g: axes[0].points[2]: breakpoints must be strictly increasing (got 2.5 then 1)");
  // The default source is "grid".
  EXPECT_THAT(InputErrorOf([] { RectilinearGrid(std::vector<GridAxis>{}); }),
              HasSubstr("grid: axes: "));
}

TEST(RectilinearGridTest, SizesAndRowMajorStrides) {
  const RectilinearGrid grid = Grid342();
  EXPECT_EQ(grid.dims(), 3u);
  EXPECT_EQ(grid.size(), 24u);
  EXPECT_EQ(grid.extent(0), 3u);
  EXPECT_EQ(grid.extent(1), 4u);
  EXPECT_EQ(grid.extent(2), 2u);
  // First axis slowest, last axis stride 1.
  EXPECT_EQ(grid.stride(0), 8u);
  EXPECT_EQ(grid.stride(1), 2u);
  EXPECT_EQ(grid.stride(2), 1u);
  EXPECT_EQ(grid.axis(1).name, "alt");
  EXPECT_EQ(grid.axis(1).unit, "km");
  EXPECT_EQ(grid.axes().size(), 3u);

  const RectilinearGrid single({{"rho", "1", {0.25}}});
  EXPECT_EQ(single.size(), 1u);
  EXPECT_EQ(single.stride(0), 1u);

  const RectilinearGrid empty;
  EXPECT_EQ(empty.dims(), 0u);
  EXPECT_EQ(empty.size(), 0u);
}

TEST(RectilinearGridTest, FlatIndexAndMultiIndexRoundTrip) {
  const RectilinearGrid grid = Grid342();
  std::size_t expected_flat = 0;
  // Nested loops in row-major order enumerate flat indices 0, 1, 2, ...
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 4; ++j) {
      for (std::size_t k = 0; k < 2; ++k) {
        const std::array<std::size_t, 3> index{i, j, k};
        EXPECT_EQ(grid.FlatIndex(index.data()), expected_flat);
        std::array<std::size_t, 3> back{99, 99, 99};
        grid.MultiIndex(expected_flat, back.data());
        EXPECT_EQ(back, index) << "flat " << expected_flat;
        ++expected_flat;
      }
    }
  }
  EXPECT_EQ(expected_flat, grid.size());
}

TEST(RectilinearGridTest, PointHasTheBreakpointsOfTheMultiIndex) {
  const RectilinearGrid grid = Grid342();
  for (std::size_t flat = 0; flat < grid.size(); ++flat) {
    std::array<std::size_t, 3> index{};
    grid.MultiIndex(flat, index.data());
    const Eigen::VectorXd p = grid.Point(flat);
    ASSERT_EQ(p.size(), 3);
    for (std::size_t a = 0; a < 3; ++a) {
      EXPECT_EQ(p[static_cast<Eigen::Index>(a)], grid.axis(a).points[index[a]])
          << "flat " << flat << " axis " << a;
    }
  }
  // Spot checks: flat 0 is all lowest; flat 13 = (1, 2, 1).
  EXPECT_EQ(grid.Point(0), (Eigen::VectorXd(3) << 0.3, 0.0, 40.0).finished());
  EXPECT_EQ(grid.Point(13), (Eigen::VectorXd(3) << 0.5, 5.0, 70.0).finished());
  EXPECT_EQ(grid.Point(23), (Eigen::VectorXd(3) << 0.8, 11.0, 70.0).finished());
}

TEST(RectilinearGridTest, EqualityComparesNamesUnitsAndBreakpointsExactly) {
  const RectilinearGrid a({{"rho", "1", {0.0, 0.5, 1.0}}});
  EXPECT_TRUE(a == RectilinearGrid({{"rho", "1", {0.0, 0.5, 1.0}}}));
  EXPECT_FALSE(a != RectilinearGrid({{"rho", "1", {0.0, 0.5, 1.0}}}));
  EXPECT_TRUE(a != RectilinearGrid({{"eta", "1", {0.0, 0.5, 1.0}}}));                     // name
  EXPECT_TRUE(a != RectilinearGrid({{"rho", "m", {0.0, 0.5, 1.0}}}));                     // unit
  EXPECT_TRUE(a != RectilinearGrid({{"rho", "1", {0.0, 0.5000000000000001, 1.0}}}));      // value
  EXPECT_TRUE(a != RectilinearGrid({{"rho", "1", {0.0, 1.0}}}));                          // count
  EXPECT_TRUE(a != RectilinearGrid({{"rho", "1", {0.0, 0.5, 1.0}}, {"s", "1", {2.0}}}));  // axes
  EXPECT_TRUE(a != RectilinearGrid());
  EXPECT_TRUE(RectilinearGrid() == RectilinearGrid());
}

}  // namespace
}  // namespace lpv
