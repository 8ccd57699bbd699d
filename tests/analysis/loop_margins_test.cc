// Tests of lpv/analysis/loop_margins.h against classical closed forms:
//  - L(s) = k / (s + 1)^3: phase crossover at w = sqrt(3), |L| = k / 8 there,
//    so GM = 8 / k;
//  - L(s) = k / (s + a): |L| = 1 at w = sqrt(k^2 - a^2), PM = 180 - atan(w / a)
//    degrees, no phase crossover (GM = inf);
//  - an unstable open loop L(s) = k / (s - 1), k = 2: stable for gains above
//    1/2 only (lower margin 0.5, -6.02 dB; upper inf), |L| = 1 at w = sqrt(3)
//    with arg L = -120 degrees (PM 60), |S - T| = |(s - 3) / (s + 1)| largest
//    (3) at w = 0, so the disk margin is 2/3 (gain [1/2, 2], phase 36.87 deg);
//  - two inputs: breaking one loop with the other closed;
//  - the missile pitch axis of the defect report (open-loop unstable at
//    aoa = 0, two gain crossovers at aoa = 6.25), against an independent
//    brute-force sweep through the determinant identity 1 + L(jw) =
//    det(jw I - Ao + b k) / det(jw I - Ao).
// Tolerance 1e-6 relative: the crossings are refined by 60 bisection steps
// on a 2000-point log grid (far below), rounding is 1e-15.
#include "lpv/analysis/loop_margins.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>

namespace lpv {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(LoopMarginsTest, ThirdOrderLagGainMargin) {
  // (s + 1)^3 = s^3 + 3 s^2 + 3 s + 1 in companion form, input on the last state.
  Eigen::MatrixXd A(3, 3);
  A << 0, 1, 0, 0, 0, 1, -1, -3, -3;
  const Eigen::Vector3d B(0, 0, 1);
  const double k = 2.0;
  Eigen::MatrixXd K(1, 3);
  K << k, 0, 0;  // L(s) = k / (s + 1)^3
  const std::vector<LoopMargins> m = InputLoopMargins(A, B, K);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NEAR(m[0].gain_margin, 8.0 / k, 1e-6 * 4.0);
  EXPECT_NEAR(m[0].gain_margin_frequency, std::sqrt(3.0), 1e-6);
  // |L| = 1 at (1 + w^2)^{3/2} = k: w = sqrt(k^{2/3} - 1); PM = 180 - 3 atan(w).
  const double w = std::sqrt(std::pow(k, 2.0 / 3.0) - 1.0);
  EXPECT_NEAR(m[0].phase_margin_frequency, w, 1e-6);
  EXPECT_NEAR(m[0].phase_margin_deg, 180.0 - 3.0 * std::atan(w) * 180.0 / kPi, 1e-5);
}

TEST(LoopMarginsTest, FirstOrderLoopHasInfiniteGainMargin) {
  const double a = 2.0, k = 5.0;
  const Eigen::MatrixXd A = Eigen::MatrixXd::Constant(1, 1, -a);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Ones(1, 1);
  const Eigen::MatrixXd K = Eigen::MatrixXd::Constant(1, 1, k);
  const std::vector<LoopMargins> m = InputLoopMargins(A, B, K);
  EXPECT_TRUE(std::isinf(m[0].gain_margin));
  const double w = std::sqrt(k * k - a * a);
  EXPECT_NEAR(m[0].phase_margin_frequency, w, 1e-6);
  EXPECT_NEAR(m[0].phase_margin_deg, 180.0 - std::atan(w / a) * 180.0 / kPi, 1e-5);
}

TEST(LoopMarginsTest, EachInputIsBrokenWithTheOthersClosed) {
  // Two decoupled first-order channels: each loop's margins are its own.
  Eigen::MatrixXd A(2, 2);
  A << -1, 0, 0, -3;
  const Eigen::MatrixXd B = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd K(2, 2);
  K << 4, 0, 0, 6;
  const std::vector<LoopMargins> m = InputLoopMargins(A, B, K);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_NEAR(m[0].phase_margin_frequency, std::sqrt(16.0 - 1.0), 1e-6);
  EXPECT_NEAR(m[1].phase_margin_frequency, std::sqrt(36.0 - 9.0), 1e-6);
  EXPECT_THROW(InputLoopMargins(A, B, Eigen::MatrixXd::Ones(1, 2)), std::invalid_argument);
}

TEST(LoopMarginsTest, UnstableOpenLoopHasALowerGainMargin) {
  const double k = 2.0;
  const std::vector<LoopMargins> m = InputLoopMargins(Eigen::MatrixXd::Constant(1, 1, 1.0),
                                                      Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Constant(1, 1, k));
  ASSERT_EQ(m.size(), 1u);
  EXPECT_TRUE(m[0].closed_loop_stable);
  EXPECT_EQ(m[0].open_loop_unstable_poles, 1);
  EXPECT_NEAR(m[0].lower_gain_margin, 0.5, 1e-9);
  EXPECT_NEAR(m[0].lower_gain_margin_db, 20.0 * std::log10(0.5), 1e-7);
  EXPECT_TRUE(std::isinf(m[0].upper_gain_margin));
  EXPECT_NEAR(m[0].gain_margin, 2.0, 1e-8);  // the gain may halve
  EXPECT_NEAR(m[0].phase_margin_deg, 60.0, 1e-5);
  EXPECT_NEAR(m[0].phase_margin_frequency, std::sqrt(3.0), 1e-6);
  EXPECT_NEAR(m[0].disk_margin, 2.0 / 3.0, 1e-9);
  EXPECT_NEAR(m[0].disk_lower_gain, 0.5, 1e-9);
  EXPECT_NEAR(m[0].disk_upper_gain, 2.0, 1e-8);
  EXPECT_NEAR(m[0].disk_phase_margin_deg, 2.0 * std::atan(1.0 / 3.0) * 180.0 / kPi, 1e-7);
  EXPECT_EQ(m[0].disk_margin_frequency, 0.0);
}

TEST(LoopMarginsTest, UnstableClosedLoopHasNoMargins) {
  const std::vector<LoopMargins> m = InputLoopMargins(Eigen::MatrixXd::Constant(1, 1, 1.0),
                                                      Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Constant(1, 1, 0.5));
  EXPECT_FALSE(m[0].closed_loop_stable);
  EXPECT_EQ(m[0].gain_margin, 0.0);
  EXPECT_EQ(m[0].disk_margin, 0.0);
}

// The independent reference: a brute-force sweep of L(jw) from determinants,
// 200001 log-spaced points plus w = 0, crossings by linear interpolation.
struct Reference {
  std::vector<double> critical_gains;  // -1 / L at crossings of the negative real axis
  std::vector<double> phase_offsets;   // |arg L + 180| (wrapped) at |L| = 1
};
Reference Sweep(const Eigen::MatrixXd& Ao, const Eigen::VectorXd& b, const Eigen::RowVectorXd& k) {
  using C = std::complex<double>;
  const Eigen::Index n = Ao.rows();
  auto L = [&](double w) {
    const Eigen::MatrixXcd M = C(0.0, w) * Eigen::MatrixXcd::Identity(n, n) - Ao.cast<C>();
    const Eigen::MatrixXcd N = M + (b * k).cast<C>();
    return N.determinant() / M.determinant() - 1.0;
  };
  Reference r;
  const C l0 = L(0.0);
  if (l0.real() < 0.0) r.critical_gains.push_back(-1.0 / l0.real());
  C prev = L(1e-4);
  double wp = 1e-4;
  for (int i = 1; i <= 200000; ++i) {
    const double w = std::pow(10.0, -4.0 + 8.0 * i / 200000.0);
    const C l = L(w);
    if ((prev.imag() > 0) != (l.imag() > 0)) {
      const double t = prev.imag() / (prev.imag() - l.imag());
      const double re = prev.real() + t * (l.real() - prev.real());
      if (re < 0.0) r.critical_gains.push_back(-1.0 / re);
    }
    if ((std::abs(prev) > 1) != (std::abs(l) > 1)) {
      // L at the crossing by linear interpolation between the grid points.
      const double t = (std::abs(prev) - 1.0) / (std::abs(prev) - std::abs(l));
      double off = std::arg(prev + t * (l - prev)) * 180.0 / kPi + 180.0;
      while (off > 180.0) off -= 360.0;
      r.phase_offsets.push_back(std::abs(off));
    }
    prev = l;
    wp = w;
  }
  (void)wp;
  return r;
}

TEST(LoopMarginsTest, MissilePitchAxisAgreesWithAnIndependentSweep) {
  // A(aoa) = A0 + aoa A1, Bu(aoa) = B0 + aoa B1 (the report's missile.json);
  // K from its synthesised table: K(0) and K(6.25) = 0.75 K(5) + 0.25 K(10).
  auto A = [](double a) {
    return (Eigen::MatrixXd(2, 2) << -0.5 - 0.175 * a, 1.0, 10.0 - 5.8 * a, -0.5 - 0.075 * a).finished();
  };
  auto B = [](double a) { return (Eigen::MatrixXd(2, 1) << -0.1 - 0.01 * a, -100.0 - 2.5 * a).finished(); };
  const Eigen::RowVector2d k0(-0.3167700709314236, -0.08753279525272328);
  const Eigen::RowVector2d k5(-0.1562, -0.057446), k10(-0.0562279, -0.0461003);
  for (const auto& [aoa, k] : std::vector<std::pair<double, Eigen::RowVector2d>>{
           {0.0, k0}, {6.25, 0.75 * k5 + 0.25 * k10}}) {
    const std::vector<LoopMargins> m = InputLoopMargins(A(aoa), B(aoa), k);
    ASSERT_TRUE(m[0].closed_loop_stable) << aoa;
    const Reference ref = Sweep(A(aoa), B(aoa), k);
    double lower = 0.0, upper = std::numeric_limits<double>::infinity();
    for (double g : ref.critical_gains) {
      if (g < 1.0) lower = std::max(lower, g);
      if (g > 1.0) upper = std::min(upper, g);
    }
    EXPECT_NEAR(m[0].lower_gain_margin, lower, 1e-6 * std::max(1.0, lower)) << aoa;
    if (std::isinf(upper)) {
      EXPECT_TRUE(std::isinf(m[0].upper_gain_margin)) << aoa;
    } else {
      EXPECT_NEAR(m[0].upper_gain_margin, upper, 1e-5 * upper) << aoa;
    }
    double pm = std::numeric_limits<double>::infinity();
    for (double p : ref.phase_offsets) pm = std::min(pm, p);
    EXPECT_NEAR(m[0].phase_margin_deg, pm, 1e-3) << aoa;
    EXPECT_GE(m[0].phase_margin_deg, 0.0);
    EXPECT_LE(m[0].phase_margin_deg, 180.0);
  }
  // The report's figures: at aoa = 0 the gain may drop to 0.27 (-11.4 dB);
  // at aoa = 6.25 the two crossovers are 169 and 89 degrees from -180.
  const std::vector<LoopMargins> at0 = InputLoopMargins(A(0.0), B(0.0), k0);
  EXPECT_EQ(at0[0].open_loop_unstable_poles, 1);
  EXPECT_NEAR(at0[0].lower_gain_margin_db, -11.38, 0.01);
  const std::vector<LoopMargins> at625 = InputLoopMargins(A(6.25), B(6.25), 0.75 * k5 + 0.25 * k10);
  EXPECT_NEAR(at625[0].phase_margin_deg, 89.0, 0.1);
}

TEST(LoopMarginsTest, GainIntervalEndsWhereTheEigenvaluesSayTheLoopLosesStability) {
  // A third-order plant, unstable open loop (poles 1, -2, -5), feedback on
  // all states: stable only for k in (k_lo, k_hi); just inside both ends the
  // loop is stable, just outside it is not.
  Eigen::MatrixXd A(3, 3);
  A << 0, 1, 0, 0, 0, 1, 10, 3, -6;  // s^3 + 6 s^2 - 3 s - 10 = (s - 1)(s + 2)(s + 5)
  const Eigen::Vector3d b(0, 0, 1);
  Eigen::MatrixXd K(1, 3);
  K << 40, 12, 1;
  const std::vector<LoopMargins> m = InputLoopMargins(A, b, K);
  ASSERT_TRUE(m[0].closed_loop_stable);
  EXPECT_EQ(m[0].open_loop_unstable_poles, 1);
  auto abscissa = [&](double g) {
    return Eigen::EigenSolver<Eigen::MatrixXd>(A - g * b * K).eigenvalues().real().maxCoeff();
  };
  const double lo = m[0].lower_gain_margin, hi = m[0].upper_gain_margin;
  ASSERT_GT(lo, 0.0);
  EXPECT_LT(abscissa(lo * (1 + 1e-6)), 0.0);
  EXPECT_GT(abscissa(lo * (1 - 1e-6)), 0.0);
  if (std::isfinite(hi)) {
    EXPECT_LT(abscissa(hi * (1 - 1e-6)), 0.0);
    EXPECT_GT(abscissa(hi * (1 + 1e-6)), 0.0);
  }
}

}  // namespace
}  // namespace lpv
