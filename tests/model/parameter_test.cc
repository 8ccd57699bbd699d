// Tests of Parameter, RateBound and ParameterSet: validation, defaults,
// normalisation and rate vertices.
#include "tests/support/input_error_of.h"
#include "lpv/model/parameter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "lpv/core/error.h"

namespace lpv {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::function<void()>& f) { return testing_support::InputErrorOf(f); }

TEST(RateBoundTest, KindsAndVertices) {
  const RateBound unbounded;
  EXPECT_EQ(unbounded.kind(), RateBoundKind::kUnbounded);
  EXPECT_FALSE(unbounded.bounded());
  EXPECT_TRUE(unbounded.Contains(1e300));
  EXPECT_THAT(ErrorOf([&] { unbounded.Vertices("parameter 'rho'"); }),
              HasSubstr("parameter 'rho': rate: an unbounded rate has no vertices"));

  const RateBound zero = RateBound::Zero();
  EXPECT_EQ(zero.Vertices(), std::vector<double>{0.0});
  EXPECT_TRUE(zero.Contains(0.0));
  EXPECT_FALSE(zero.Contains(1e-300));

  const RateBound sym = RateBound::Symmetric(0.5);
  EXPECT_EQ(sym.kind(), RateBoundKind::kSymmetric);
  EXPECT_EQ(sym.Vertices(), (std::vector<double>{-0.5, 0.5}));
  EXPECT_TRUE(sym.Contains(-0.5));
  EXPECT_FALSE(sym.Contains(0.5000001));
  EXPECT_EQ(sym.ToString(), "|rate| <= 0.5");

  const RateBound interval = RateBound::Interval(-1.0, 3.0);
  EXPECT_EQ(interval.kind(), RateBoundKind::kInterval);
  EXPECT_EQ(interval.Vertices(), (std::vector<double>{-1.0, 3.0}));
  EXPECT_FALSE(interval.Contains(-1.5));
  EXPECT_EQ(interval.ToString(), "[-1, 3]");

  // A one-sided rate (the parameter only increases) has 0 as a vertex.
  EXPECT_EQ(RateBound::Interval(0.0, 2.0).Vertices(), (std::vector<double>{0.0, 2.0}));
}

TEST(RateBoundTest, NormalisesEqualSets) {
  EXPECT_EQ(RateBound::Symmetric(0.0), RateBound::Zero());
  EXPECT_EQ(RateBound::Interval(0.0, 0.0), RateBound::Zero());
  EXPECT_EQ(RateBound::Interval(-2.0, 2.0), RateBound::Symmetric(2.0));
  EXPECT_NE(RateBound::Interval(-1.0, 2.0), RateBound::Symmetric(2.0));
}

TEST(RateBoundTest, RejectsInvalidBounds) {
  EXPECT_THAT(ErrorOf([] { RateBound::Symmetric(-0.1); }),
              HasSubstr("negative rate bound (got -0.1)"));
  EXPECT_THAT(ErrorOf([] { RateBound::Symmetric(std::numeric_limits<double>::infinity()); }),
              HasSubstr("not finite (got inf)"));
  EXPECT_THAT(ErrorOf([] { RateBound::Interval(1.0, -1.0); }), HasSubstr("lo <= hi (got [1, -1])"));
  EXPECT_THAT(ErrorOf([] { RateBound::Interval(std::nan(""), 1.0); }), HasSubstr("(got NaN)"));
  // An interval that excludes 0 (issue 24 item 9): a parameter whose rate
  // stays in [1, 2] leaves any bounded range after (max - min) / 1 s, so no
  // schedule obeys it; a constant nonzero rate neither.
  EXPECT_THAT(ErrorOf([] { RateBound::Interval(1.0, 2.0); }), HasSubstr("must contain 0"));
  EXPECT_THAT(ErrorOf([] { RateBound::Interval(-2.0, -0.5); }), HasSubstr("must contain 0"));
  EXPECT_THAT(ErrorOf([] { RateBound::Interval(2.0, 2.0); }), HasSubstr("must contain 0"));
}

TEST(ParameterTest, DefaultsAndNormalisation) {
  const Parameter p("rho", "m/s", 10.0, 30.0);
  EXPECT_EQ(p.nominal(), 20.0);
  EXPECT_EQ(p.rate().kind(), RateBoundKind::kUnbounded);
  EXPECT_FALSE(p.has_grid());
  EXPECT_EQ(p.grid(), (std::vector<double>{10.0, 30.0}));
  EXPECT_EQ(p.Normalize(10.0), 0.0);
  EXPECT_EQ(p.Normalize(30.0), 1.0);
  EXPECT_EQ(p.Normalize(15.0), 0.25);
  EXPECT_EQ(p.Denormalize(0.75), 25.0);
  EXPECT_TRUE(p.Contains(30.0));
  EXPECT_FALSE(p.Contains(30.000001));
  EXPECT_FALSE(p.Contains(std::nan("")));
}

TEST(ParameterTest, RejectsInvalidFieldsWithPath) {
  const auto make = [](double min, double max, std::optional<double> nominal,
                       std::vector<double> grid, std::string name = "rho") {
    return [=] {
      Parameter(name, "", min, max, nominal, RateBound(), grid, "f.json", "parameters[1]");
    };
  };
  EXPECT_THAT(ErrorOf(make(1.0, 1.0, std::nullopt, {})),
              HasSubstr("f.json: parameters[1].max: need min < max (got min 1, max 1)"));
  EXPECT_THAT(
      ErrorOf(make(0.0, 1.0, 1.5, {})),
      HasSubstr("f.json: parameters[1].nominal: nominal value outside the range [0, 1] (got 1.5)"));
  EXPECT_THAT(
      ErrorOf(make(0.0, 1.0, std::nullopt, {0.0, 0.7, 0.3})),
      HasSubstr(
          "f.json: parameters[1].grid[2]: grid must be strictly increasing (got 0.7 then 0.3)"));
  EXPECT_THAT(
      ErrorOf(make(0.0, 1.0, std::nullopt, {0.0, 2.0})),
      HasSubstr("f.json: parameters[1].grid[1]: grid point outside the range [0, 1] (got 2)"));
  EXPECT_THAT(ErrorOf(make(0.0, 1.0, std::nullopt, {}, "a*b")),
              HasSubstr("f.json: parameters[1].name:"));
  EXPECT_THAT(ErrorOf(make(-std::numeric_limits<double>::infinity(), 1.0, std::nullopt, {})),
              HasSubstr("f.json: parameters[1].min: min is not finite (got -inf)"));
}

ParameterSet TwoParameters() {
  return ParameterSet(
      {Parameter("v", "m/s", 0.0, 10.0, std::nullopt, RateBound::Symmetric(1.0), {0.0, 5.0, 10.0}),
       Parameter("h", "m", -100.0, 100.0, 0.0, RateBound::Interval(-2.0, 3.0))});
}

TEST(ParameterSetTest, LookupGridAndNormalisation) {
  const ParameterSet set = TwoParameters();
  EXPECT_EQ(set.size(), 2u);
  EXPECT_EQ(set.IndexOf("h"), 1);
  EXPECT_EQ(set.IndexOf("x"), -1);
  EXPECT_EQ(set.Get("v").unit(), "m/s");
  EXPECT_THAT(ErrorOf([&] { set.Get("x"); }), HasSubstr("(got 'x')"));

  const RectilinearGrid grid = set.Grid();
  ASSERT_EQ(grid.dims(), 2u);
  EXPECT_EQ(grid.size(), 6u);  // 3 given points x default {min, max}
  EXPECT_EQ(grid.axis(0).name, "v");
  EXPECT_EQ(grid.axis(0).unit, "m/s");
  EXPECT_EQ(grid.axis(1).points, (std::vector<double>{-100.0, 100.0}));

  Eigen::VectorXd rho(2);
  rho << 2.5, 50.0;
  const Eigen::VectorXd eta = set.Normalize(rho);
  EXPECT_EQ(eta[0], 0.25);
  EXPECT_EQ(eta[1], 0.75);
  EXPECT_EQ(set.Denormalize(eta), rho);
  EXPECT_TRUE(set.Contains(rho));
  rho[1] = 101.0;
  EXPECT_FALSE(set.Contains(rho));
  EXPECT_THROW(set.Normalize(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_EQ(set.Nominal(), (Eigen::Vector2d(5.0, 0.0)));
}

TEST(ParameterSetTest, RateVerticesAreTheCartesianProduct) {
  const std::vector<Eigen::VectorXd> vertices = TwoParameters().RateVertices();
  ASSERT_EQ(vertices.size(), 4u);
  // First parameter slowest.
  EXPECT_EQ(vertices[0], Eigen::Vector2d(-1.0, -2.0));
  EXPECT_EQ(vertices[1], Eigen::Vector2d(-1.0, 3.0));
  EXPECT_EQ(vertices[2], Eigen::Vector2d(1.0, -2.0));
  EXPECT_EQ(vertices[3], Eigen::Vector2d(1.0, 3.0));

  const ParameterSet with_zero({Parameter("a", "", 0, 1, std::nullopt, RateBound::Zero()),
                                Parameter("b", "", 0, 1, std::nullopt, RateBound::Symmetric(2))});
  EXPECT_EQ(with_zero.RateVertices().size(), 2u);

  const ParameterSet unbounded({Parameter("a", "", 0, 1), Parameter("b", "", 0, 1)});
  EXPECT_THAT(ErrorOf([&] { unbounded.RateVertices(); }), HasSubstr("parameter 'a'"));
  EXPECT_EQ(ParameterSet().RateVertices().size(), 1u);
}

TEST(ParameterSetTest, RejectsDuplicateNames) {
  EXPECT_THAT(ErrorOf([] {
                ParameterSet({Parameter("a", "", 0, 1), Parameter("a", "", 0, 2)}, "f.json");
              }),
              HasSubstr("f.json: parameters[1].name: duplicate parameter name (got 'a')"));
}

}  // namespace
}  // namespace lpv
