// Tests of the CVODE integrator (through the lpv/sim factory) against the
// exact zero-order-hold discretisation of LTI plants x' = A x + B u:
//   x_{k+1} = Phi x_k + Gamma u_k,  [Phi Gamma; 0 I] = exp([A B; 0 0] h).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "lpv/core/error.h"
#include "lpv/sim/cvode_factory.h"

namespace lpv {
namespace {

SignalList Names(const std::string& prefix, Eigen::Index count) {
  std::vector<Signal> signals;
  for (Eigen::Index i = 0; i < count; ++i) signals.push_back({prefix + std::to_string(i), ""});
  return SignalList(signals, "test signals");
}

class LtiPlant final : public ContinuousPlant {
 public:
  LtiPlant(Eigen::MatrixXd a, Eigen::MatrixXd b)
      : a_(std::move(a)),
        b_(std::move(b)),
        states_(Names("x", a_.rows())),
        inputs_(Names("u", b_.cols())) {}
  const SignalList& states() const override { return states_; }
  const SignalList& inputs() const override { return inputs_; }
  const SignalList& parameters() const override { return none_; }
  void Derivative(double, const double* x, const double* u, const double*,
                  double* xdot) const noexcept override {
    const Eigen::Index n = a_.rows(), m = b_.cols();
    for (Eigen::Index i = 0; i < n; ++i) {
      double sum = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) sum += a_(i, j) * x[j];
      for (Eigen::Index j = 0; j < m; ++j) sum += b_(i, j) * u[j];
      xdot[i] = sum;
    }
  }

 private:
  Eigen::MatrixXd a_, b_;
  SignalList states_, inputs_, none_;
};

// x' = NaN: every right-hand side evaluation fails.
class NanPlant final : public ContinuousPlant {
 public:
  NanPlant() : states_(Names("x", 1)) {}
  const SignalList& states() const override { return states_; }
  const SignalList& inputs() const override { return none_; }
  const SignalList& parameters() const override { return none_; }
  void Derivative(double, const double*, const double*, const double*,
                  double* xdot) const noexcept override {
    xdot[0] = std::numeric_limits<double>::quiet_NaN();
  }

 private:
  SignalList states_, none_;
};

struct ZohComparison {
  double max_error = 0.0;  // max_k |x_cvode(t_k) - x_exact(t_k)|_inf
  double max_state = 0.0;  // max_k |x_exact(t_k)|_inf
  IntegratorStats stats;
};

// Integrates `samples` intervals of length h with the held input u_k =
// sin(0.7 t_k) + 0.5 [k mod 50 < 25] (smooth part plus steps) through CVODE
// and through the exact ZOH map, from x0 = (1, 0, ...).
ZohComparison CompareWithExactZoh(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double h,
                                  int samples, const CvodeOptions& options) {
  const Eigen::Index n = a.rows(), m = b.cols();
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + m, n + m);
  augmented.topLeftCorner(n, n) = a * h;
  augmented.topRightCorner(n, m) = b * h;
  const Eigen::MatrixXd exponential = augmented.exp();
  const Eigen::MatrixXd phi = exponential.topLeftCorner(n, n);
  const Eigen::MatrixXd gamma = exponential.topRightCorner(n, m);

  LtiPlant plant(a, b);
  std::unique_ptr<Integrator> cvode = MakeCvodeIntegrator(options);
  cvode->Initialize(plant);
  Eigen::VectorXd exact = Eigen::VectorXd::Zero(n);
  exact(0) = 1.0;
  Eigen::VectorXd x = exact;
  Eigen::VectorXd u(m);
  ZohComparison result;
  for (int k = 0; k < samples; ++k) {
    const double t = k * h;
    u.setConstant(std::sin(0.7 * t) + ((k % 50) < 25 ? 0.5 : 0.0));
    const IntegrationStatus status = cvode->Advance(t, h, u.data(), nullptr, x.data());
    EXPECT_EQ(status, IntegrationStatus::kSuccess) << "sample " << k;
    if (status != IntegrationStatus::kSuccess) break;
    exact = phi * exact + gamma * u;
    result.max_error = std::max(result.max_error, (x - exact).lpNorm<Eigen::Infinity>());
    result.max_state = std::max(result.max_state, exact.lpNorm<Eigen::Infinity>());
  }
  result.stats = cvode->stats();
  return result;
}

// Error bound used below: kGlobalFactor times rtol * max|x| + atol. CVODE
// controls only the local error of each internal step (weighted RMS norm
// <= 1, i.e. about rtol |x| + atol per step); the global error after
// thousands of steps is their sum propagated through the plant, which has
// no a-priori bound in terms of the tolerances alone. So the factor is
// measured, not derived. Measured ratios max_k |x_cvode - x_exact|_inf /
// (rtol max|x| + atol) (SUNDIALS 6.4.1, x86-64, Release and ASan builds alike;
// printed by the tests below):
//   lightly damped oscillator, rtol 1e-8:   14.9  (9747 steps, 400 intervals)
//   3-state plant, rtol 1e-5 / 1e-7 / 1e-9: 11.9 / 10.0 / 14.7
//   stiff plant (ratio 1e4), rtol 1e-8:      3.7
// The largest is 14.9. We allow 30: twice the largest measurement, for a
// different step sequence (another SUNDIALS patch release, compiler or libm
// rounding) while a systematic error (a wrong Jacobian sign that still
// converges, a wrong hold of u, one interval lost) is much larger than that
// and still fails.
constexpr double kGlobalFactor = 30.0;

TEST(CvodeIntegratorTest, MatchesExactZohOfALightlyDampedOscillator) {
  Eigen::MatrixXd a(2, 2), b(2, 1);
  a << 0.0, 1.0, -4.0, -0.6;
  b << 0.0, 1.0;
  CvodeOptions options;
  options.rtol = 1e-8;
  options.atol = 1e-10;
  const ZohComparison c = CompareWithExactZoh(a, b, 0.05, 400, options);
  const double bound = kGlobalFactor * (options.rtol * c.max_state + options.atol);
  std::printf("oscillator: max error %.3e (bound %.3e, ratio %.3f), %llu steps / %llu intervals\n",
              c.max_error, bound, c.max_error / (options.rtol * c.max_state + options.atol), static_cast<unsigned long long>(c.stats.steps),
              static_cast<unsigned long long>(c.stats.intervals));
  EXPECT_LE(c.max_error, bound);
  EXPECT_EQ(c.stats.intervals, 400u);
  EXPECT_GT(c.stats.steps, 400u);  // adaptive: several internal steps per interval
}

TEST(CvodeIntegratorTest, ErrorShrinksWithTheTolerance) {
  Eigen::MatrixXd a(3, 3), b(3, 2);
  a << -0.5, 2.0, 0.0, -2.0, -0.5, 1.0, 0.0, -1.0, -3.0;
  b << 1.0, 0.0, 0.0, 1.0, 0.5, -0.5;
  double previous = 0.0;
  for (double rtol : {1e-5, 1e-7, 1e-9}) {
    CvodeOptions options;
    options.rtol = rtol;
    options.atol = rtol * 1e-2;
    const ZohComparison c = CompareWithExactZoh(a, b, 0.1, 200, options);
    const double bound = kGlobalFactor * (options.rtol * c.max_state + options.atol);
    std::printf("3-state, rtol %.0e: max error %.3e, ratio to rtol max|x| + atol %.3f\n", rtol,
                c.max_error, c.max_error / (options.rtol * c.max_state + options.atol));
    EXPECT_LE(c.max_error, bound) << "rtol " << rtol;
    if (previous > 0.0) {
      // 100x tighter tolerances must buy at least 10x smaller errors.
      EXPECT_LT(c.max_error, previous / 10.0) << "rtol " << rtol;
    }
    previous = c.max_error;
  }
}

TEST(CvodeIntegratorTest, MatchesExactZohOfAStiffPlant) {
  // Eigenvalues -1 and -1e4 (stiffness ratio 1e4); DC gain x1/u = 1. An
  // explicit method would need steps below 2e-4 s (2 / 1e4) for stability.
  Eigen::MatrixXd a(2, 2), b(2, 1);
  a << 0.0, 1.0, -1e4, -10001.0;
  b << 0.0, 1e4;
  CvodeOptions options;
  options.rtol = 1e-8;
  options.atol = 1e-10;
  const double h = 0.5;
  const int samples = 40;
  const ZohComparison c = CompareWithExactZoh(a, b, h, samples, options);
  const double bound = kGlobalFactor * (options.rtol * c.max_state + options.atol);
  std::printf("stiff: max error %.3e (bound %.3e, ratio %.3f), %llu steps, %llu rhs / %d intervals\n",
              c.max_error, bound, c.max_error / (options.rtol * c.max_state + options.atol), static_cast<unsigned long long>(c.stats.steps),
              static_cast<unsigned long long>(c.stats.rhs_evaluations), samples);
  EXPECT_LE(c.max_error, bound);
  // Each held-input change excites the fast mode, so every interval starts
  // with a transient CVODE must resolve; after it, BDF is not bound by the
  // explicit stability limit (h / 2e-4 = 2500 steps per interval) and takes
  // less than a tenth of that.
  EXPECT_LT(c.stats.steps, static_cast<std::uint64_t>(samples) * 2500u / 10u);
}

TEST(CvodeIntegratorTest, FailuresAreStatusesNotExceptions) {
  Eigen::MatrixXd a(2, 2), b(2, 1);
  a << 0.0, 1.0, -1e4, -10001.0;
  b << 0.0, 1e4;
  LtiPlant plant(a, b);
  CvodeOptions options;
  options.max_steps = 2;  // far too few for a stiff transient to tight tolerances
  std::unique_ptr<Integrator> cvode = MakeCvodeIntegrator(options);
  double x[2] = {1.0, 0.0};
  const double u[1] = {1.0};
  EXPECT_EQ(cvode->Advance(0.0, 1.0, u, nullptr, x), IntegrationStatus::kNotInitialized);
  cvode->Initialize(plant);
  EXPECT_EQ(cvode->Advance(0.0, 1.0, u, nullptr, x), IntegrationStatus::kTooMuchWork);
  EXPECT_EQ(cvode->last_solver_code(), -1);  // CV_TOO_MUCH_WORK
  EXPECT_NE(std::string(cvode->last_solver_message()), "");
  EXPECT_EQ(cvode->Advance(0.0, -1.0, u, nullptr, x), IntegrationStatus::kInvalidInterval);
  EXPECT_EQ(cvode->stats().failures, 2u);

  NanPlant nan_plant;
  std::unique_ptr<Integrator> other = MakeCvodeIntegrator();
  other->Initialize(nan_plant);
  double y = 1.0;
  EXPECT_EQ(other->Advance(0.0, 0.1, nullptr, nullptr, &y), IntegrationStatus::kRhsFailure);
}

TEST(CvodeIntegratorTest, ReinitialisesForAnotherPlant) {
  // The same integrator serves a 2-state then a 1-state plant (new CVODE
  // objects for the new size) and then the 2-state plant again.
  Eigen::MatrixXd a2(2, 2), b2(2, 1), a1(1, 1), b1(1, 1);
  a2 << 0.0, 1.0, -4.0, -0.6;
  b2 << 0.0, 1.0;
  a1 << -2.0;
  b1 << 2.0;
  LtiPlant two(a2, b2), one(a1, b1);
  std::unique_ptr<Integrator> cvode = MakeCvodeIntegrator();
  const double u[1] = {1.0};
  cvode->Initialize(one);
  double y = 0.0;
  ASSERT_EQ(cvode->Advance(0.0, 1.0, u, nullptr, &y), IntegrationStatus::kSuccess);
  // y' = -2 y + 2: y(1) = 1 - e^-2; rtol 1e-8 default: 1e-6 is loose.
  EXPECT_NEAR(y, 1.0 - std::exp(-2.0), 1e-6);
  cvode->Initialize(two);
  double x[2] = {0.0, 0.0};
  ASSERT_EQ(cvode->Advance(0.0, 0.5, u, nullptr, x), IntegrationStatus::kSuccess);
  cvode->Initialize(one);
  y = 0.0;
  ASSERT_EQ(cvode->Advance(0.0, 1.0, u, nullptr, &y), IntegrationStatus::kSuccess);
  EXPECT_NEAR(y, 1.0 - std::exp(-2.0), 1e-6);
  EXPECT_EQ(cvode->stats().intervals, 1u);  // statistics restart at Initialize
  EXPECT_STREQ(cvode->name(), "cvode");
}

// The lesson's axis x1' = x2, x2' = -a x2 - b x1 - 0.08 x1^3 + g u with its
// coefficients at p = rho, and an analytic Jacobian that counts its calls
// (optionally NaN, to exercise the failure path).
class CountingAxisPlant final : public ContinuousPlant {
 public:
  explicit CountingAxisPlant(bool provide_jacobian, bool nan_jacobian = false)
      : provide_jacobian_(provide_jacobian),
        nan_jacobian_(nan_jacobian),
        states_(Names("x", 2)),
        inputs_(Names("u", 1)),
        parameters_(Names("rho", 1)) {}
  const SignalList& states() const override { return states_; }
  const SignalList& inputs() const override { return inputs_; }
  const SignalList& parameters() const override { return parameters_; }
  void Derivative(double, const double* x, const double* u, const double* p,
                  double* xdot) const noexcept override {
    const double a = 0.8 + 0.7 * p[0], b = 1.4 - 0.5 * p[0], g = 1.0 / (1.0 + 0.8 * p[0]);
    xdot[0] = x[1];
    xdot[1] = -a * x[1] - b * x[0] - 0.08 * x[0] * x[0] * x[0] + g * u[0];
  }
  bool Jacobian(double, const double* x, const double*, const double* p,
                double* jacobian) const noexcept override {
    if (!provide_jacobian_) return false;
    ++jacobian_calls_;
    const double a = 0.8 + 0.7 * p[0], b = 1.4 - 0.5 * p[0];
    jacobian[0] = 0.0;
    jacobian[1] = nan_jacobian_ ? std::numeric_limits<double>::quiet_NaN()
                                : -b - 0.24 * x[0] * x[0];
    jacobian[2] = 1.0;
    jacobian[3] = -a;
    return true;
  }
  std::uint64_t jacobian_calls() const { return jacobian_calls_; }

 private:
  bool provide_jacobian_, nan_jacobian_;
  mutable std::uint64_t jacobian_calls_ = 0;
  SignalList states_, inputs_, parameters_;
};

// Runs `samples` intervals of 0.01 s with a varying held input and parameter.
std::vector<double> RunAxis(const ContinuousPlant& plant, Integrator& integrator, int samples) {
  integrator.Initialize(plant);
  std::vector<double> trajectory;
  double x[2] = {0.5, 0.0};
  for (int k = 0; k < samples; ++k) {
    const double t = 0.01 * k;
    const double u[1] = {2.0 * std::sin(1.3 * t) + ((k / 50) % 2 == 0 ? 1.0 : -1.0)};
    const double p[1] = {0.5 + 0.4 * std::sin(0.7 * t)};
    EXPECT_EQ(integrator.Advance(t, 0.01, u, p, x), IntegrationStatus::kSuccess) << k;
    trajectory.push_back(x[0]);
    trajectory.push_back(x[1]);
  }
  return trajectory;
}

TEST(CvodeIntegratorTest, UsesThePlantsAnalyticJacobianWhenProvided) {
  CountingAxisPlant analytic(true);
  const std::unique_ptr<Integrator> cvode = MakeCvodeIntegrator();
  const std::vector<double> with_jacobian = RunAxis(analytic, *cvode, 500);
  const IntegratorStats stats = cvode->stats();
  // CVodeReInit forces one Jacobian evaluation per interval, at least.
  EXPECT_GE(stats.jacobian_evaluations, 500u);
  EXPECT_EQ(analytic.jacobian_calls(), stats.jacobian_evaluations);

  // Without an analytic Jacobian: our forward differences (2 extra
  // Derivative calls per evaluation, counted in rhs_evaluations).
  CountingAxisPlant differences(false);
  const std::vector<double> with_differences = RunAxis(differences, *cvode, 500);
  EXPECT_EQ(differences.jacobian_calls(), 0u);
  EXPECT_GE(cvode->stats().jacobian_evaluations, 500u);
  EXPECT_GE(cvode->stats().rhs_evaluations, cvode->stats().steps + 2 * 500u);
  // The Jacobian only steers the Newton iteration, not the error test: each
  // trajectory is within kGlobalFactor (rtol max|x| + atol) of the exact one
  // (defaults rtol 1e-8, atol 1e-10; |x| < 2 here), so they differ by at
  // most twice that. Measured: 3.1e-12 (the two Newton iterations converge
  // to nearly the same BDF solution).
  const double bound = 2.0 * kGlobalFactor * (1e-8 * 2.0 + 1e-10);
  ASSERT_EQ(with_jacobian.size(), with_differences.size());
  double max_difference = 0.0;
  for (std::size_t i = 0; i < with_jacobian.size(); ++i) {
    max_difference = std::max(max_difference, std::abs(with_jacobian[i] - with_differences[i]));
  }
  std::printf("axis: analytic vs finite-difference Jacobian: max |dx| %.3e\n", max_difference);
  EXPECT_LE(max_difference, bound);
}

TEST(CvodeIntegratorTest, NonFiniteJacobianIsAStatus) {
  CountingAxisPlant broken(true, true);
  const std::unique_ptr<Integrator> cvode = MakeCvodeIntegrator();
  cvode->Initialize(broken);
  double x[2] = {0.5, 0.0};
  const double u[1] = {1.0}, p[1] = {0.5};
  const IntegrationStatus status = cvode->Advance(0.0, 0.01, u, p, x);
  // CVODE treats each recoverable Jacobian failure as a failed nonlinear
  // solve, retries with smaller steps, then gives up (CV_CONV_FAILURE):
  // reported as a status, never used as a matrix.
  EXPECT_EQ(status, IntegrationStatus::kConvergenceFailure) << ToString(status);
  EXPECT_EQ(cvode->stats().failures, 1u);
  EXPECT_GT(broken.jacobian_calls(), 0u);
}

TEST(CvodeIntegratorTest, RejectsBadOptions) {
  std::string error;
  CvodeOptions options;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  options.rtol = 0.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("rtol"), std::string::npos) << error;
  EXPECT_THROW(MakeCvodeIntegrator(options), InputError);
  options = CvodeOptions{};
  options.atol = -1.0;
  EXPECT_THROW(MakeCvodeIntegrator(options), InputError);
  options = CvodeOptions{};
  options.max_order = 6;
  EXPECT_THROW(MakeCvodeIntegrator(options), InputError);
  options = CvodeOptions{};
  options.max_steps = 0;
  EXPECT_THROW(MakeCvodeIntegrator(options), InputError);
}

}  // namespace
}  // namespace lpv
