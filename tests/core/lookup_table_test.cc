// Lookup tables (lpv/core/lookup_table.h) and their calls in expressions:
// the interpolant reproduces multilinear functions exactly (closed form),
// derivatives inside cells agree with central differences, the breakpoint
// rule is the documented one, extrapolation follows its mode, and
// enclosures contain every sampled value.
#include "lpv/core/lookup_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "lpv/core/error.h"
#include "lpv/core/expression.h"

namespace lpv {
namespace {

using Extrapolation = LookupTable::Extrapolation;

// f(x, y) = 2 + 3x - y + 0.5xy sampled on an uneven grid: multilinear, so
// the interpolant equals f everywhere (with linear extrapolation, also
// outside the grid).
LookupTable Bilinear(Extrapolation e) {
  const std::vector<double> xs = {-1.0, 0.0, 0.5, 2.0}, ys = {0.0, 1.0, 3.0};
  std::vector<double> v;
  for (double x : xs) {
    for (double y : ys) v.push_back(2 + 3 * x - y + 0.5 * x * y);
  }
  return LookupTable("F", {xs, ys}, v, e, "test");
}

double F(double x, double y) { return 2 + 3 * x - y + 0.5 * x * y; }

std::string ErrorOf(const std::vector<std::vector<double>>& b, const std::vector<double>& v) {
  try {
    LookupTable("T", b, v, Extrapolation::kLinear, "plant.json: tables.T");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LookupTableTest, RefusesMalformedTablesNamingTheField) {
  EXPECT_NE(ErrorOf({{0, 1, 1}}, {1, 2, 3}).find("breakpoints[0][2]: breakpoints must be strictly increasing"),
            std::string::npos)
      << ErrorOf({{0, 1, 1}}, {1, 2, 3});
  EXPECT_NE(ErrorOf({{0, 1}, {0, 1, 2}}, {1, 2, 3}).find("values: must have 6 entries (2 x 3 breakpoints)"),
            std::string::npos);
  EXPECT_NE(ErrorOf({{0}}, {1}).find("needs at least 2 breakpoints"), std::string::npos);
  EXPECT_NE(ErrorOf({{0, 1}, {0, 1}, {0, 1}, {0, 1}}, std::vector<double>(16, 0.0)).find("1 to 3 arguments"),
            std::string::npos);
  EXPECT_NE(ErrorOf({{0, NAN}}, {1, 2}).find("breakpoints[0][1]: must be finite"), std::string::npos);
  EXPECT_NE(ErrorOf({{0, 1}}, {1, INFINITY}).find("values[1]: must be finite"), std::string::npos);
  EXPECT_EQ(ErrorOf({{0, 1}}, {1, 2}), "");
}

TEST(LookupTableTest, ReproducesAMultilinearFunctionAndItsDerivativesExactly) {
  const LookupTable t = Bilinear(Extrapolation::kLinear);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-2.0, 3.0), uy(-1.0, 4.0);  // also outside the grid
  const int dx[2] = {1, 0}, dy[2] = {0, 1}, dxy[2] = {1, 1}, dxx[2] = {2, 0};
  for (int i = 0; i < 200; ++i) {
    const double p[2] = {ux(rng), uy(rng)};
    // Tolerance: a few units of rounding on values of magnitude <= 30.
    EXPECT_NEAR(t.Evaluate(p), F(p[0], p[1]), 1e-13);
    EXPECT_NEAR(t.Partial(p, dx), 3 + 0.5 * p[1], 1e-13);
    EXPECT_NEAR(t.Partial(p, dy), -1 + 0.5 * p[0], 1e-13);
    EXPECT_NEAR(t.Partial(p, dxy), 0.5, 1e-13);
    EXPECT_EQ(t.Partial(p, dxx), 0.0);
  }
  // At the breakpoints the stored values themselves.
  const double node[2] = {0.5, 3.0};
  EXPECT_EQ(t.Evaluate(node), F(0.5, 3.0));
}

TEST(LookupTableTest, DerivativesInsideCellsAgreeWithCentralDifferences) {
  // A 3-D table of a smooth non-multilinear function: inside a cell the
  // interpolant is linear along each axis, so a central difference with
  // h = 1e-6 is exact up to rounding (about 1e-16 * |T| / h = 1e-10).
  std::vector<std::vector<double>> b = {{0, 0.3, 1, 1.5}, {-2, -1, 0, 2}, {10, 20, 30}};
  std::vector<double> v;
  for (double x : b[0]) {
    for (double y : b[1]) {
      for (double z : b[2]) v.push_back(std::sin(x + y) * std::exp(0.01 * z) + x * y * z);
    }
  }
  const LookupTable t("G", b, v, Extrapolation::kLinear, "test");
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 300; ++i) {
    double p[3] = {-0.2 + 1.9 * u(rng), -2.5 + 5.0 * u(rng), 5 + 30 * u(rng)};
    for (int k = 0; k < 3; ++k) {
      int orders[3] = {0, 0, 0};
      orders[k] = 1;
      const double h = 1e-6;
      double up[3] = {p[0], p[1], p[2]}, down[3] = {p[0], p[1], p[2]};
      up[k] += h;
      down[k] -= h;
      // Skip points within h of a breakpoint (the difference straddles cells).
      bool near = false;
      for (double bp : b[k]) near = near || std::abs(p[k] - bp) < 2 * h;
      if (near) continue;
      const double fd = (t.Evaluate(up) - t.Evaluate(down)) / (2 * h);
      EXPECT_NEAR(t.Partial(p, orders), fd, 1e-6 * (1 + std::abs(fd))) << "axis " << k << " at " << p[0] << ", "
                                                                         << p[1] << ", " << p[2];
    }
  }
}

TEST(LookupTableTest, AtABreakpointTheDerivativeIsTheCellAbove) {
  const LookupTable t("H", {{0, 1, 3}}, {0, 2, 3}, Extrapolation::kLinear, "test");
  const int d[1] = {1};
  const double at0[1] = {0.0}, at1[1] = {1.0}, at3[1] = {3.0}, past[1] = {4.0}, before[1] = {-1.0};
  EXPECT_EQ(t.Partial(at1, d), 0.5);  // the cell [1, 3] (slope 1/2), not [0, 1] (slope 2)
  EXPECT_EQ(t.Partial(at0, d), 2.0);
  EXPECT_EQ(t.Partial(at3, d), 0.5);  // the last breakpoint: the last cell
  EXPECT_EQ(t.Evaluate(past), 3.5);   // linear extrapolation from the end cell
  EXPECT_EQ(t.Evaluate(before), -2.0);
}

TEST(LookupTableTest, ClampHoldsTheEndValueWithZeroSlopeOutside) {
  const LookupTable t("H", {{0, 1, 3}}, {0, 2, 3}, Extrapolation::kClamp, "test");
  const int d[1] = {1};
  const double past[1] = {4.0}, before[1] = {-1.0}, at3[1] = {3.0};
  EXPECT_EQ(t.Evaluate(past), 3.0);
  EXPECT_EQ(t.Evaluate(before), 0.0);
  EXPECT_EQ(t.Partial(past, d), 0.0);
  EXPECT_EQ(t.Partial(at3, d), 0.5);  // on the last breakpoint: still inside
  const Interval box[1] = {Interval::Of(-5.0, 0.5)};
  const Interval e = t.Enclose(box, nullptr);
  EXPECT_LE(e.lo, 0.0);
  EXPECT_GE(e.hi, 1.0);
  EXPECT_LT(e.hi, 1.0 + 1e-12);
  const Interval s = t.Enclose(box, d);  // slopes 0 (outside) and 2
  EXPECT_LE(s.lo, 0.0);
  EXPECT_GE(s.hi, 2.0);
  EXPECT_GT(s.lo, -1e-12);
  // Unbounded boxes are fine when clamped, undefined when extrapolated.
  const Interval all[1] = {Interval{-INFINITY, INFINITY}};
  EXPECT_TRUE(t.Enclose(all, nullptr).defined());
  const LookupTable linear("H", {{0, 1, 3}}, {0, 2, 3}, Extrapolation::kLinear, "test");
  EXPECT_FALSE(linear.Enclose(all, nullptr).defined());
}

TEST(LookupTableTest, EnclosuresContainEverySampledValueAndPartial) {
  const LookupTable t = Bilinear(Extrapolation::kClamp);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 4.0);
  for (int i = 0; i < 100; ++i) {
    double a = u(rng), b = u(rng), c = u(rng), d = u(rng);
    if (a > b) std::swap(a, b);
    if (c > d) std::swap(c, d);
    const Interval box[2] = {Interval::Of(a, b), Interval::Of(c, d)};
    for (const std::vector<int>& o : {std::vector<int>{0, 0}, {1, 0}, {0, 1}, {1, 1}}) {
      const Interval e = t.Enclose(box, o.data());
      ASSERT_TRUE(e.defined());
      for (int s = 0; s <= 10; ++s) {
        for (int r = 0; r <= 10; ++r) {
          const double p[2] = {a + (b - a) * s / 10.0, c + (d - c) * r / 10.0};
          const double v = t.Partial(p, o.data());
          EXPECT_TRUE(e.Contains(v)) << v << " not in [" << e.lo << ", " << e.hi << "]";
        }
      }
    }
  }
}

TEST(LookupTableExpressionTest, TablesAreCalledByNameAndDifferentiatedByTheChainRule) {
  const auto t = std::make_shared<const LookupTable>(Bilinear(Extrapolation::kLinear));
  const std::vector<std::string> vars = {"alpha", "el"};
  const Expression e = Expression::Parse("2 * F(alpha^2, el) + alpha", vars, {t}, "plant.json", "f[0]");
  const double at[2] = {0.7, 1.3};
  EXPECT_NEAR(e.Evaluate(at, 2), 2 * F(0.49, 1.3) + 0.7, 1e-13);
  // d/dalpha = 2 * dF/dx(alpha^2, el) * 2 alpha + 1 = 2 (3 + 0.5 el) 2 alpha + 1.
  EXPECT_NEAR(e.Derivative(0).Evaluate(at, 2), 2 * (3 + 0.5 * 1.3) * 2 * 0.7 + 1, 1e-12);
  // d2/dalpha del = 2 * 0.5 * 2 alpha (the mixed partial); d2/del2 = 0.
  EXPECT_NEAR(e.Derivative(0).Derivative(1).Evaluate(at, 2), 2 * 0.5 * 2 * 0.7, 1e-12);
  EXPECT_EQ(e.Derivative(1).Derivative(1).Evaluate(at, 2), 0.0);
  EXPECT_EQ(e.Derivative(0).ToString(vars).find("F_d10((alpha^2), el)") != std::string::npos, true)
      << e.Derivative(0).ToString(vars);
  EXPECT_TRUE(e.DependsOn(1));
  const Interval box[2] = {Interval::Of(0.5, 0.9), Interval::Of(1.0, 2.0)};
  const Interval enclosed = e.Enclose({box[0], box[1]});
  EXPECT_TRUE(enclosed.Contains(e.Evaluate(at, 2)));
}

TEST(LookupTableExpressionTest, WrongArityAndUnknownTablesAreInputErrors) {
  const auto t = std::make_shared<const LookupTable>(Bilinear(Extrapolation::kLinear));
  try {
    Expression::Parse("F(alpha)", {"alpha"}, {t}, "plant.json", "f[0]");
    ADD_FAILURE() << "accepted a call with one argument";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("table F takes 2 arguments, not 1"), std::string::npos) << e.what();
  }
  try {
    Expression::Parse("G(alpha, 1)", {"alpha"}, {t}, "plant.json", "f[0]");
    ADD_FAILURE() << "accepted an unknown table";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown function 'G' (known: sqrt, exp, log, sin, cos, F)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace lpv
