// Tests of lpv/core/expression.h: parsing with the documented precedence,
// symbolic first and second derivatives against central differences,
// enclosures that contain every sampled value, and clear errors.
#include "lpv/core/expression.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lpv/core/error.h"

namespace lpv {
namespace {

const std::vector<std::string> kNames{"rho", "v"};

Expression P(const std::string& text) { return Expression::Parse(text, kNames, "test", "f"); }

TEST(ExpressionTest, EvaluatesWithTheDocumentedPrecedence) {
  EXPECT_DOUBLE_EQ(P("1/(1+0.8*rho)").Evaluate({0.5, 0.0}), 1.0 / 1.4);
  EXPECT_DOUBLE_EQ(P("-rho^2").Evaluate({2.0, 0.0}), -4.0);  // -(rho^2)
  EXPECT_DOUBLE_EQ(P("2^3^2").Evaluate({0.0, 0.0}), 512.0);  // right associative
  EXPECT_DOUBLE_EQ(P("2*rho - v/4 + 1").Evaluate({3.0, 8.0}), 5.0);
  EXPECT_DOUBLE_EQ(P("rho^-1").Evaluate({4.0, 0.0}), 0.25);
  EXPECT_DOUBLE_EQ(P("rho^0.5").Evaluate({9.0, 0.0}), 3.0);
  EXPECT_NEAR(P("rho^1.5").Evaluate({4.0, 0.0}), 8.0, 1e-14);
  EXPECT_NEAR(P("sin(pi/2) + cos(0) + exp(log(2)) + sqrt(16)").Evaluate({0.0, 0.0}), 8.0, 1e-14);
  EXPECT_DOUBLE_EQ(P(" 1.5e-1 * ( rho ) ").Evaluate({2.0, 0.0}), 0.3);
}

TEST(ExpressionTest, DerivativesMatchCentralDifferences) {
  // h = 1e-4: the central difference's error is about h^2 |f'''| / 6 <= 1e-8
  // for these functions on the sampled box, plus rounding about 1e-12 / h.
  const double h = 1e-4;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.5, 2.0);
  for (const char* text : {"1/(1+0.8*rho)", "sqrt(rho)*v", "exp(-rho*v) + sin(v)^2", "log(rho + v^2)",
                           "rho^3 - 2*rho*v + cos(rho/v)", "rho^1.7", "(rho - v)/(rho + v)"}) {
    const Expression f = P(text);
    for (int trial = 0; trial < 20; ++trial) {
      const std::vector<double> x{u(rng), u(rng)};
      for (std::size_t j = 0; j < 2; ++j) {
        std::vector<double> up = x, down = x;
        up[j] += h;
        down[j] -= h;
        const Expression df = f.Derivative(j);
        const double fd = (f.Evaluate(up) - f.Evaluate(down)) / (2 * h);
        EXPECT_NEAR(df.Evaluate(x), fd, 1e-6 * std::max(1.0, std::abs(fd))) << text << " d/d" << kNames[j];
        for (std::size_t i = 0; i < 2; ++i) {
          std::vector<double> ui = x, di = x;
          ui[i] += h;
          di[i] -= h;
          const double fd2 = (df.Evaluate(ui) - df.Evaluate(di)) / (2 * h);
          EXPECT_NEAR(df.Derivative(i).Evaluate(x), fd2, 1e-6 * std::max(1.0, std::abs(fd2))) << text;
        }
      }
    }
  }
  EXPECT_TRUE(P("v^2").Derivative(0).IsConstant());
  EXPECT_EQ(P("v^2").Derivative(0).Evaluate({1.0, 1.0}), 0.0);
}

TEST(ExpressionTest, EnclosuresContainEverySampledValue) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const char* text : {"1/(1+0.8*rho)", "rho*v - rho^2", "sin(3*rho) * cos(v)", "exp(rho) / (2 + v)",
                           "sqrt(rho + 1) - log(v + 2)", "(rho - v)^2"}) {
    const Expression f = P(text);
    for (int box = 0; box < 30; ++box) {
      const double r0 = 2.0 * u(rng), v0 = -1.0 + u(rng);
      const double rw = u(rng), vw = u(rng);
      const std::vector<Interval> b{Interval::Of(r0, r0 + rw), Interval::Of(v0, v0 + vw)};
      const Interval e = f.Enclose(b);
      ASSERT_TRUE(e.defined()) << text;
      for (int k = 0; k < 50; ++k) {
        const std::vector<double> x{r0 + u(rng) * rw, v0 + u(rng) * vw};
        EXPECT_TRUE(e.Contains(f.Evaluate(x))) << text << " at " << x[0] << ", " << x[1];
      }
    }
  }
  // Singularities make the enclosure undefined.
  const std::vector<Interval> across{Interval::Of(-1.0, 1.0), Interval::Of(0.0, 1.0)};
  EXPECT_FALSE(P("1/rho").Enclose(across).defined());
  EXPECT_FALSE(P("log(v)").Enclose(across).defined());
  EXPECT_TRUE(P("sqrt(v)").Enclose(across).defined());
  EXPECT_FALSE(P("sqrt(v)").Derivative(1).Enclose(across).defined());  // 1 / (2 sqrt(v)) is unbounded
  // An even power through 0 is enclosed from 0, not from a negative bound.
  EXPECT_EQ(P("(rho - v)^2").Enclose(across).lo, 0.0);
}

TEST(ExpressionTest, RendersSomethingThatParsesBack) {
  for (const char* text : {"1/(1+0.8*rho)", "-rho^2 + v^-3", "exp(-(rho - 1)^2) * sin(v)", "rho^1.5"}) {
    const Expression f = P(text);
    const Expression g = P(f.ToString(kNames));
    EXPECT_DOUBLE_EQ(f.Evaluate({1.3, 0.7}), g.Evaluate({1.3, 0.7})) << f.ToString(kNames);
  }
  EXPECT_TRUE(P("rho").DependsOn(0));
  EXPECT_FALSE(P("rho").DependsOn(1));
  EXPECT_TRUE(P("2*pi").IsConstant());
}

TEST(ExpressionTest, RejectsBadTextWithTheReason) {
  auto message = [](const std::string& text) {
    try {
      P(text);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("alpha + 1").find("unknown name 'alpha' (known names: rho, v)"), std::string::npos);
  EXPECT_NE(message("tan(rho)").find("unknown function 'tan'"), std::string::npos);
  EXPECT_NE(message("rho)").find("unexpected ')' at position 4"), std::string::npos);
  EXPECT_NE(message("(rho").find("expected ')'"), std::string::npos);
  EXPECT_NE(message("rho +").find("unexpected end"), std::string::npos);
  EXPECT_NE(message("").find("empty expression"), std::string::npos);
  EXPECT_NE(message("1e999").find("out of range"), std::string::npos);
  EXPECT_NE(message("rho $ 2").find("unexpected '$'"), std::string::npos);
  EXPECT_NE(message(std::string(300, '-') + "rho").find("nested too deeply"), std::string::npos);
  EXPECT_THROW(P("rho").Evaluate(std::vector<double>{}), std::invalid_argument);
}

}  // namespace
}  // namespace lpv
