#include "lpv/analysis/loop_margins.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>

namespace lpv {

namespace {

using Complex = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Sweep density and the range of gain factors examined by eigenvalues.
constexpr int kPointsPerDecade = 200;
constexpr double kGainScanLimit = 1e8;
constexpr int kGainScanPoints = 97;  // log-spaced over [1, 1e8] (12 per decade)

struct Channel {
  Eigen::MatrixXd Ao;    // A with the other loops closed
  Eigen::VectorXd b;     // the input column
  Eigen::RowVectorXd k;  // the gain row
};

// L(jw) = k (jw I - Ao)^{-1} b; NaN when jw is an eigenvalue of Ao.
Complex LoopAt(const Channel& c, double w) {
  const Eigen::Index n = c.Ao.rows();
  const Eigen::MatrixXcd M = Complex(0.0, w) * Eigen::MatrixXcd::Identity(n, n) - c.Ao.cast<Complex>();
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(M);
  const Eigen::VectorXcd x = lu.solve(c.b.cast<Complex>());
  const Complex l = (c.k.cast<Complex>() * x)(0);
  return std::isfinite(l.real()) && std::isfinite(l.imag()) ? l : Complex(std::nan(""), std::nan(""));
}

double SpectralAbscissa(const Eigen::MatrixXd& m) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(m, false).eigenvalues().real().maxCoeff();
}

// Stability of Ao - gain b k, with a threshold relative to the matrix's
// size so that a pole on the axis up to rounding counts as unstable.
bool StableAt(const Channel& c, double gain) {
  const Eigen::MatrixXd m = c.Ao - gain * c.b * c.k;
  return SpectralAbscissa(m) < -1e-12 * std::max(1.0, m.norm());
}

// |Im| of the eigenvalue of largest real part of Ao - gain b k: the
// frequency at which the loop loses stability at that gain.
double CrossingFrequency(const Channel& c, double gain) {
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(c.Ao - gain * c.b * c.k, false).eigenvalues();
  Eigen::Index worst = 0;
  for (Eigen::Index i = 1; i < ev.size(); ++i) {
    if (ev(i).real() > ev(worst).real()) worst = i;
  }
  return std::abs(ev(worst).imag());
}

// Bisection in log w on [a, b] for a sign change of f (f(a), f(b) of
// opposite signs).
template <typename F>
double Refine(F f, double a, double b) {
  const bool fa = f(a) > 0.0;
  for (int it = 0; it < 60; ++it) {
    const double m = std::sqrt(a * b);
    if ((f(m) > 0.0) == fa) {
      a = m;
    } else {
      b = m;
    }
  }
  return std::sqrt(a * b);
}

// The boundary between a stable gain `in` and an unstable gain `out` (either
// order), by bisection in log k on the eigenvalues.
double GainBoundary(const Channel& c, double in, double out) {
  for (int it = 0; it < 60; ++it) {
    const double m = std::sqrt(in * out);
    if (StableAt(c, m)) {
      in = m;
    } else {
      out = m;
    }
  }
  return std::sqrt(in * out);
}

double Db(double factor) { return factor > 0.0 ? 20.0 * std::log10(factor) : -kInf; }

LoopMargins ChannelMargins(const Channel& c, const Eigen::MatrixXd& closed, const LoopMarginOptions& options) {
  LoopMargins lm;
  lm.closed_loop_stable = SpectralAbscissa(closed) < -1e-12 * std::max(1.0, closed.norm());
  const Eigen::VectorXcd open = Eigen::EigenSolver<Eigen::MatrixXd>(c.Ao, false).eigenvalues();
  for (Eigen::Index i = 0; i < open.size(); ++i) lm.open_loop_unstable_poles += open(i).real() > 0.0 ? 1 : 0;
  if (!lm.closed_loop_stable) return lm;

  // The sweep covers the options' range and 1e-3 .. 1e3 times every
  // eigenvalue modulus of the open and closed loops.
  double w_lo = options.min_frequency, w_hi = options.max_frequency;
  const Eigen::VectorXcd shut = Eigen::EigenSolver<Eigen::MatrixXd>(closed, false).eigenvalues();
  for (const Eigen::VectorXcd* ev : {&open, &shut}) {
    for (Eigen::Index i = 0; i < ev->size(); ++i) {
      const double r = std::abs((*ev)(i));
      if (r > 0.0) {
        w_lo = std::min(w_lo, 1e-3 * r);
        w_hi = std::max(w_hi, 1e3 * r);
      }
    }
  }
  const double decades = std::log10(w_hi / w_lo);
  const int points = std::max(options.points, static_cast<int>(std::ceil(kPointsPerDecade * decades)));
  const double ratio = std::pow(w_hi / w_lo, 1.0 / (points - 1));

  // Critical gains -1 / L(jw) at the crossings of the negative real axis,
  // w = 0 included (L(0) is real).
  std::vector<std::pair<double, double>> critical;  // (gain, frequency)
  auto add_crossing = [&](Complex l, double w) {
    if (std::isfinite(l.real()) && l.real() < 0.0) critical.emplace_back(-1.0 / l.real(), w);
  };
  add_crossing(LoopAt(c, 0.0), 0.0);
  auto imag = [&](double w) { return LoopAt(c, w).imag(); };
  auto magnitude = [&](double w) { return std::abs(LoopAt(c, w)) - 1.0; };
  auto distance = [&](double w) {
    const Complex l = LoopAt(c, w);
    return std::abs((1.0 - l) / (1.0 + l));
  };
  lm.phase_margin_deg = kInf;
  double worst_st = 1.0;  // |S - T| tends to 1 at high frequency (L -> 0)
  lm.disk_margin_frequency = kInf;
  {
    const Complex l0 = LoopAt(c, 0.0);
    if (std::isfinite(l0.real())) {
      const double d0 = std::abs((1.0 - l0) / (1.0 + l0));
      if (d0 > worst_st) {
        worst_st = d0;
        lm.disk_margin_frequency = 0.0;
      }
    }
  }
  double w0 = w_lo;
  Complex l0 = LoopAt(c, w0);
  double d_prev2 = distance(w0), d_prev = d_prev2;
  double w_prev = w0;
  for (int p = 1; p < points; ++p) {
    const double w1 = w0 * ratio;
    const Complex l1 = LoopAt(c, w1);
    if (std::isfinite(l0.real()) && std::isfinite(l1.real())) {
      if ((l0.imag() > 0.0) != (l1.imag() > 0.0)) {
        const double w = Refine(imag, w0, w1);
        const Complex l = LoopAt(c, w);
        // A sign change through a pole on the axis is no crossing.
        if (std::abs(l) < 1e12 * std::max({1.0, std::abs(l0), std::abs(l1)})) add_crossing(l, w);
      }
      if ((std::abs(l0) > 1.0) != (std::abs(l1) > 1.0)) {
        const double w = Refine(magnitude, w0, w1);
        double offset = std::arg(LoopAt(c, w)) * 180.0 / kPi + 180.0;
        while (offset > 180.0) offset -= 360.0;
        while (offset <= -180.0) offset += 360.0;
        if (std::abs(offset) < lm.phase_margin_deg) {
          lm.phase_margin_deg = std::abs(offset);
          lm.phase_margin_frequency = w;
        }
      }
    }
    // The peak of |S - T|: a local maximum of the sweep, refined by golden
    // section on its bracket in log w.
    const double d1 = distance(w1);
    if (std::isfinite(d_prev) && d_prev >= d_prev2 && d_prev >= d1) {
      double a = std::log(w_prev / ratio), b = std::log(w1);
      const double g = 0.5 * (std::sqrt(5.0) - 1.0);
      for (int it = 0; it < 80; ++it) {
        const double x1 = b - g * (b - a), x2 = a + g * (b - a);
        if (distance(std::exp(x1)) > distance(std::exp(x2))) {
          b = x2;
        } else {
          a = x1;
        }
      }
      const double w = std::exp(0.5 * (a + b));
      const double peak = std::max(distance(w), d_prev);
      if (peak > worst_st) {
        worst_st = peak;
        lm.disk_margin_frequency = w;
      }
    }
    d_prev2 = d_prev;
    d_prev = d1;
    w_prev = w1;
    w0 = w1;
    l0 = l1;
  }

  // The stable gain interval around 1: the nearest critical gains that
  // really end stability, confirmed (and, where the sweep missed a
  // crossing, found) by the eigenvalues on a log grid of gains.
  std::sort(critical.begin(), critical.end());
  double upper = kInf, lower = 0.0;
  double upper_w = 0.0, lower_w = 0.0;
  for (const auto& [gain, w] : critical) {
    if (gain > 1.0 && !StableAt(c, gain * (1.0 + 1e-7))) {
      upper = gain;
      upper_w = w;
      break;
    }
  }
  for (auto it = critical.rbegin(); it != critical.rend(); ++it) {
    if (it->first < 1.0 && !StableAt(c, it->first * (1.0 - 1e-7))) {
      lower = it->first;
      lower_w = it->second;
      break;
    }
  }
  double previous = 1.0;
  for (int i = 1; i < kGainScanPoints; ++i) {
    const double up = std::pow(kGainScanLimit, static_cast<double>(i) / (kGainScanPoints - 1));
    if (up >= upper) break;
    if (!StableAt(c, up)) {
      upper = GainBoundary(c, previous, up);
      upper_w = CrossingFrequency(c, upper * (1.0 + 1e-9));
      break;
    }
    previous = up;
  }
  previous = 1.0;
  for (int i = 1; i < kGainScanPoints; ++i) {
    const double down = std::pow(kGainScanLimit, -static_cast<double>(i) / (kGainScanPoints - 1));
    if (down <= lower) break;
    if (!StableAt(c, down)) {
      lower = GainBoundary(c, previous, down);
      lower_w = CrossingFrequency(c, lower * (1.0 - 1e-9));
      break;
    }
    previous = down;
  }
  if (lower == 0.0 && !StableAt(c, 0.0)) {
    // Unstable open loop whose boundary lies below the scanned range.
    lower = GainBoundary(c, std::pow(kGainScanLimit, -1.0), 0.0 + std::numeric_limits<double>::min());
    lower_w = CrossingFrequency(c, lower);
  }
  lm.upper_gain_margin = upper;
  lm.lower_gain_margin = lower;
  lm.upper_gain_margin_db = Db(upper);
  lm.lower_gain_margin_db = Db(lower);
  const double from_below = lower > 0.0 ? 1.0 / lower : kInf;
  if (upper <= from_below) {
    lm.gain_margin = upper;
    lm.gain_margin_frequency = std::isinf(upper) ? 0.0 : upper_w;
  } else {
    lm.gain_margin = from_below;
    lm.gain_margin_frequency = lower_w;
  }

  lm.disk_margin = 2.0 / worst_st;
  const double a = lm.disk_margin;
  lm.disk_lower_gain = a >= 2.0 ? 0.0 : (2.0 - a) / (2.0 + a);
  lm.disk_upper_gain = a >= 2.0 ? kInf : (2.0 + a) / (2.0 - a);
  lm.disk_phase_margin_deg = 2.0 * std::atan(a / 2.0) * 180.0 / kPi;
  return lm;
}

}  // namespace

std::vector<LoopMargins> InputLoopMargins(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                          const Eigen::MatrixXd& K, const LoopMarginOptions& options) {
  const Eigen::Index n = A.rows(), m = B.cols();
  if (A.cols() != n || B.rows() != n || K.rows() != m || K.cols() != n || n == 0 || m == 0) {
    throw std::invalid_argument("InputLoopMargins: sizes of A, B, K do not fit");
  }
  if (!A.allFinite() || !B.allFinite() || !K.allFinite()) {
    throw std::invalid_argument("InputLoopMargins: non-finite entry in A, B or K");
  }
  if (!(options.min_frequency > 0.0) || !(options.max_frequency > options.min_frequency) ||
      !std::isfinite(options.max_frequency) || options.points < 2) {
    throw std::invalid_argument("InputLoopMargins: invalid sweep options");
  }
  const Eigen::MatrixXd closed = A - B * K;
  std::vector<LoopMargins> margins;
  for (Eigen::Index i = 0; i < m; ++i) {
    Channel c;
    c.Ao = closed + B.col(i) * K.row(i);
    c.b = B.col(i);
    c.k = K.row(i);
    margins.push_back(ChannelMargins(c, closed, options));
  }
  return margins;
}

}  // namespace lpv
