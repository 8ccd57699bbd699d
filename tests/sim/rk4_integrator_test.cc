// Tests of Rk4Integrator: the step is the classical RK4 formula, it converges
// with order 4, and failures are statuses.
#include "tests/support/signal_names.h"
#include "lpv/sim/rk4_integrator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <limits>
#include <vector>

#include "lpv/core/error.h"

namespace lpv {
namespace {

using testing_support::Names;

// x1' = x2 u0 + sin(t) + p0, x2' = -x1^3 - 0.5 x2 + u1: time-varying,
// nonlinear, with inputs and a parameter so that every argument matters.
class TestPlant final : public ContinuousPlant {
 public:
  TestPlant() : states_(Names({"a", "b"})), inputs_(Names({"u0", "u1"})), params_(Names({"p"})) {}
  const SignalList& states() const override { return states_; }
  const SignalList& inputs() const override { return inputs_; }
  const SignalList& parameters() const override { return params_; }
  void Derivative(double t, const double* x, const double* u, const double* p,
                  double* xdot) const noexcept override {
    xdot[0] = x[1] * u[0] + std::sin(t) + p[0];
    xdot[1] = -x[0] * x[0] * x[0] - 0.5 * x[1] + u[1];
  }

 private:
  SignalList states_, inputs_, params_;
};

// x' = lambda x.
class ScalarLinearPlant final : public ContinuousPlant {
 public:
  explicit ScalarLinearPlant(double lambda) : lambda_(lambda), states_(Names({"x"})) {}
  const SignalList& states() const override { return states_; }
  const SignalList& inputs() const override { return empty_; }
  const SignalList& parameters() const override { return empty_; }
  void Derivative(double, const double* x, const double*, const double*,
                  double* xdot) const noexcept override {
    xdot[0] = lambda_ * x[0];
  }

 private:
  double lambda_;
  SignalList states_, empty_;
};

// x' = x^2 blows up in finite time (at t = 1 for x(0) = 1).
class BlowUpPlant final : public ContinuousPlant {
 public:
  BlowUpPlant() : states_(Names({"x"})) {}
  const SignalList& states() const override { return states_; }
  const SignalList& inputs() const override { return empty_; }
  const SignalList& parameters() const override { return empty_; }
  void Derivative(double, const double* x, const double*, const double*,
                  double* xdot) const noexcept override {
    xdot[0] = x[0] * x[0];
  }

 private:
  SignalList states_, empty_;
};

// The classical RK4 step written out by hand for TestPlant.
void HandRk4(const TestPlant& plant, double t, double h, const double* u, const double* p,
             double* x) {
  double k1[2], k2[2], k3[2], k4[2], s[2];
  plant.Derivative(t, x, u, p, k1);
  s[0] = x[0] + 0.5 * h * k1[0];
  s[1] = x[1] + 0.5 * h * k1[1];
  plant.Derivative(t + 0.5 * h, s, u, p, k2);
  s[0] = x[0] + 0.5 * h * k2[0];
  s[1] = x[1] + 0.5 * h * k2[1];
  plant.Derivative(t + 0.5 * h, s, u, p, k3);
  s[0] = x[0] + h * k3[0];
  s[1] = x[1] + h * k3[1];
  plant.Derivative(t + h, s, u, p, k4);
  for (int i = 0; i < 2; ++i) x[i] = x[i] + h * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0;
}

TEST(Rk4IntegratorTest, OneStepEqualsHandWrittenFormula) {
  TestPlant plant;
  Rk4Integrator rk4;
  rk4.Initialize(plant);
  const double u[2] = {0.7, -1.2};
  const double p[1] = {0.3};
  double x[2] = {0.4, -0.9};
  double expected[2] = {0.4, -0.9};
  ASSERT_EQ(rk4.Advance(1.1, 0.05, u, p, x), IntegrationStatus::kSuccess);
  HandRk4(plant, 1.1, 0.05, u, p, expected);
  // Same formula, same order of operations: equal to the last bit.
  EXPECT_EQ(x[0], expected[0]);
  EXPECT_EQ(x[1], expected[1]);
  EXPECT_EQ(rk4.stats().steps, 1u);
  EXPECT_EQ(rk4.stats().rhs_evaluations, 4u);
  EXPECT_EQ(rk4.stats().intervals, 1u);
}

TEST(Rk4IntegratorTest, SubstepsEqualRepeatedHandSteps) {
  TestPlant plant;
  Rk4Options options;
  options.substeps = 4;
  Rk4Integrator rk4(options);
  rk4.Initialize(plant);
  const double u[2] = {1.5, 0.25};
  const double p[1] = {-0.2};
  double x[2] = {-0.3, 0.8};
  double expected[2] = {-0.3, 0.8};
  const double t0 = 0.6, h = 0.2;
  ASSERT_EQ(rk4.Advance(t0, h, u, p, x), IntegrationStatus::kSuccess);
  for (int s = 0; s < 4; ++s) HandRk4(plant, t0 + s * (h / 4), h / 4, u, p, expected);
  // Same operations in the same order: equal to the last bit.
  EXPECT_EQ(x[0], expected[0]);
  EXPECT_EQ(x[1], expected[1]);
  EXPECT_EQ(rk4.stats().rhs_evaluations, 16u);
}

TEST(Rk4IntegratorTest, ConvergesWithOrderFour) {
  const double lambda = -1.3, horizon = 1.0;
  ScalarLinearPlant plant(lambda);
  const double exact = std::exp(lambda * horizon);
  double previous_error = 0.0;
  for (int steps : {20, 40, 80, 160}) {
    Rk4Integrator rk4;
    rk4.Initialize(plant);
    double x = 1.0;
    const double h = horizon / steps;
    for (int k = 0; k < steps; ++k) {
      ASSERT_EQ(rk4.Advance(k * h, h, nullptr, nullptr, &x), IntegrationStatus::kSuccess);
    }
    const double error = std::abs(x - exact);
    if (previous_error > 0.0) {
      // Halving h divides a 4th-order global error by 2^4 = 16. For these h
      // (|lambda h| <= 0.065) the next term shifts the observed order by
      // <= 0.04 and the errors (>= 1e-11) are far above rounding: 0.05.
      const double order = std::log2(previous_error / error);
      EXPECT_NEAR(order, 4.0, 0.05) << "steps " << steps;
    }
    previous_error = error;
  }
  // The finest error is small but far above double rounding, so the orders
  // above measure truncation, not noise.
  EXPECT_GT(previous_error, 1e-12);
}

TEST(Rk4IntegratorTest, SubstepsGiveTheStabilityPolynomialPower) {
  // On x' = lambda x one RK4 step multiplies x by the stability polynomial
  // R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24, z = lambda h; 8 substeps of h/8
  // give R(z/8)^8.
  ScalarLinearPlant plant(-2.0);
  Rk4Options options;
  options.substeps = 8;
  Rk4Integrator fine(options);
  fine.Initialize(plant);
  double x = 1.0;
  ASSERT_EQ(fine.Advance(0.0, 1.0, nullptr, nullptr, &x), IntegrationStatus::kSuccess);
  const double z = -2.0 / 8.0;
  const double r = 1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0;
  // Different but equivalent evaluation orders of the same polynomial: a few
  // ulps of x ~ 0.135 over 8 steps; 1e-15 absolute.
  EXPECT_NEAR(x, std::pow(r, 8), 1e-15);
  // And it is an approximation of exp(-2) with error ~ 8 |z|^5 / 120 e^-2
  // = 9e-6 (third-order bound 2e-5), far better than one step of h = 1
  // (R(-2) = 0.333 vs 0.135).
  EXPECT_NEAR(x, std::exp(-2.0), 2e-5);
}

TEST(Rk4IntegratorTest, RejectsBadOptionsAndReportsStatuses) {
  Rk4Options bad;
  bad.substeps = 0;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("substeps"), std::string::npos) << error;
  EXPECT_THROW(Rk4Integrator{bad}, InputError);

  ScalarLinearPlant plant(1.0);
  Rk4Integrator rk4;
  double x = 1.0;
  EXPECT_EQ(rk4.Advance(0.0, 0.1, nullptr, nullptr, &x), IntegrationStatus::kNotInitialized);
  rk4.Initialize(plant);
  EXPECT_EQ(rk4.Advance(0.0, 0.0, nullptr, nullptr, &x), IntegrationStatus::kInvalidInterval);
  EXPECT_EQ(rk4.Advance(0.0, -0.1, nullptr, nullptr, &x), IntegrationStatus::kInvalidInterval);
  EXPECT_EQ(rk4.Advance(0.0, std::numeric_limits<double>::quiet_NaN(), nullptr, nullptr, &x),
            IntegrationStatus::kInvalidInterval);
  EXPECT_EQ(x, 1.0);  // untouched by rejected intervals
  EXPECT_EQ(rk4.stats().failures, 3u);
}

TEST(Rk4IntegratorTest, NonFiniteStateIsAStatus) {
  BlowUpPlant plant;
  Rk4Integrator rk4;
  rk4.Initialize(plant);
  double x = 1e200;  // x^2 overflows to inf in the first stage
  EXPECT_EQ(rk4.Advance(0.0, 0.1, nullptr, nullptr, &x), IntegrationStatus::kNonFiniteState);
  EXPECT_STREQ(ToString(IntegrationStatus::kNonFiniteState), "non_finite_state");
}

}  // namespace
}  // namespace lpv
