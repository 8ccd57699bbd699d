#include "lpv/analysis/problem_scaling.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace lpv {

namespace {

// Osborne sweeps before giving up on convergence (each sweep touches every
// state once; powers of two converge in a few sweeps on every case seen).
constexpr int kMaxSweeps = 200;
// A step is taken only when it lowers the row's and column's squared norms
// (diagonal included) below this fraction of their present value, as in
// LAPACK's xGEBAL, so that the iteration stops once the couplings are of
// the size of the diagonal.
constexpr double kImprovement = 0.95;
// The balancing is kept only when it lowers the samples' summed squared
// off-diagonal entries by at least this factor (16^2: a factor 16 in their
// norm; the diagonal does not change):
// for well-scaled data the states keep their units, so that P and the
// margins are reported in the user's coordinates; the balancing is for data
// whose states are in mismatched units (1e4 against 1e-4), where it decides
// whether a solver can find P at all.
constexpr double kMinBalanceGain = 256.0;

// Floor of the cost of BalanceExponents, relative to the largest B_ii (or
// B_ij when the diagonal is zero).
constexpr double kCouplingFloor = 1e-6;

// Power of two nearest to a positive finite value (in the log sense).
double NearestPowerOfTwo(double value) {
  int exponent = 0;
  const double mantissa = std::frexp(value, &exponent);  // value = m 2^e, m in [0.5, 1)
  // 2^(e-1) <= value < 2^e; nearer 2^e when m >= 1/sqrt(2).
  return std::ldexp(1.0, mantissa >= 1.0 / std::sqrt(2.0) ? exponent : exponent - 1);
}

// True when every non-zero entry of m is a normal finite number (scaling by
// powers of two then was exact).
bool AllNormal(const Eigen::MatrixXd& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      const double v = m(i, j);
      if (v != 0.0 && !std::isnormal(v)) return false;
    }
  }
  return true;
}

// Exponents e_i of D = diag(2^e_i) by Osborne's iteration on the summed
// squares B_ij = sum_s A_s(i, j)^2.
std::vector<int> BalanceExponents(const Eigen::MatrixXd& B) {
  const Eigen::Index n = B.rows();
  std::vector<int> e(static_cast<std::size_t>(n), 0);
  auto factor = [&](Eigen::Index i, Eigen::Index j) {
    // (D^{-1} A D)_ij = a_ij 2^(e_j - e_i); squared: 4^(e_j - e_i).
    return std::ldexp(1.0, 2 * (e[static_cast<std::size_t>(j)] - e[static_cast<std::size_t>(i)]));
  };
  const double largest_diagonal = B.diagonal().maxCoeff();
  const double floor = kCouplingFloor * (largest_diagonal > 0.0 ? largest_diagonal : B.maxCoeff());
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      double row = 0.0, col = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j == i) continue;
        row += B(i, j) * factor(i, j);
        col += B(j, i) * factor(j, i);
      }
      if (row + col == 0.0) continue;
      // The diagonal, and a floor (1e-6 of the largest squared diagonal
      // entry, or of the largest entry when A has no diagonal): a
      // state without a diagonal entry and with a one-way coupling (a
      // nilpotent or reducible A, an integrator chain) would otherwise walk
      // to the bound 2^32, shrinking the coupling and with it sigma by up to
      // 2^-64 and multiplying the scaled rate bounds by 2^64 (issue 24 item
      // 10: [[0, 1], [0, 0]] with an affine P had rate terms of 1e19 and
      // rounding allowances of 1e7). Couplings stay above ~1e-4 of the
      // largest diagonal entry.
      const double diagonal = 2.0 * B(i, i) + floor;
      const int ei = e[static_cast<std::size_t>(i)];
      // Raising e_i by k scales row i by 2^-k and column i by 2^k:
      // cost(k) = row 4^-k + col 4^k, least at 4^k = sqrt(row / col).
      int k = 0;
      if (col == 0.0) {
        k = kMaxStateScale - ei;
      } else if (row == 0.0) {
        k = -kMaxStateScale - ei;
      } else {
        k = static_cast<int>(std::lround(0.25 * std::log2(row / col)));
      }
      k = std::clamp(k, -kMaxStateScale - ei, kMaxStateScale - ei);
      // Walk towards k one factor of two at a time while each step still
      // lowers the cost by 5 %: towards a zero row or column the cost falls
      // for ever, and the walk stops once the coupling is small against
      // the diagonal.
      const int direction = k > 0 ? 1 : -1;
      auto cost = [&](int s) { return row * std::ldexp(1.0, -2 * s) + col * std::ldexp(1.0, 2 * s) + diagonal; };
      int taken = 0;
      while (taken != k && cost(taken + direction) < kImprovement * cost(taken)) taken += direction;
      if (taken == 0) continue;
      e[static_cast<std::size_t>(i)] = ei + taken;
      changed = true;
    }
    if (!changed) break;
  }
  // D and 2^c D give the same D^{-1} A D: centre the exponents.
  const auto [lo, hi] = std::minmax_element(e.begin(), e.end());
  const int shift = (*lo + *hi) / 2;
  for (int& x : e) x -= shift;
  return e;
}

}  // namespace

bool ProblemScaling::IsIdentity() const {
  if (time_scale != 1.0) return false;
  for (Eigen::Index i = 0; i < state_scale.size(); ++i) {
    if (state_scale(i) != 1.0) return false;
  }
  return true;
}

Eigen::VectorXd ProblemScaling::StateScale(Eigen::Index n) const {
  if (state_scale.size() == 0) return Eigen::VectorXd::Ones(n);
  if (state_scale.size() != n) throw std::invalid_argument("ProblemScaling: state_scale of the wrong size");
  return state_scale;
}

Eigen::MatrixXd ProblemScaling::ScaleState(const Eigen::MatrixXd& a) const {
  if (a.rows() != a.cols()) throw std::invalid_argument("ProblemScaling::ScaleState: A must be square");
  const Eigen::VectorXd d = StateScale(a.rows());
  const Eigen::VectorXd left = d.cwiseInverse() / time_scale;
  return left.asDiagonal() * a * d.asDiagonal();
}

Eigen::MatrixXd ProblemScaling::ToScaledLyapunov(const Eigen::MatrixXd& p) const {
  const Eigen::VectorXd d = StateScale(p.rows());
  return d.asDiagonal() * p * d.asDiagonal();
}

Eigen::MatrixXd ProblemScaling::ToOriginalLyapunov(const Eigen::MatrixXd& p_scaled) const {
  const Eigen::VectorXd inverse = StateScale(p_scaled.rows()).cwiseInverse();
  return inverse.asDiagonal() * p_scaled * inverse.asDiagonal();
}

ProblemScaling ComputeProblemScaling(const std::vector<Eigen::MatrixXd>& samples, bool balance) {
  if (samples.empty()) throw std::invalid_argument("ComputeProblemScaling: no samples");
  const Eigen::Index n = samples.front().rows();
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, n);
  for (const Eigen::MatrixXd& a : samples) {
    if (a.rows() != n || a.cols() != n) {
      throw std::invalid_argument("ComputeProblemScaling: samples must be square and of one size");
    }
    if (!a.allFinite()) throw std::invalid_argument("ComputeProblemScaling: non-finite sample");
    // Squares of entries near the extremes of the double range would
    // overflow or underflow; the relative sizes are what matter, so the
    // entries are taken relative to the family's largest one.
    B += a.cwiseAbs2();
  }
  const double largest = [&] {
    double m = 0.0;
    for (const Eigen::MatrixXd& a : samples) m = std::max(m, a.cwiseAbs().maxCoeff());
    return m;
  }();
  ProblemScaling scaling;
  if (!(largest > 0.0)) return scaling;  // all zero: nothing to scale
  if (!B.allFinite() || B.maxCoeff() == 0.0 || !std::isnormal(B.maxCoeff())) {
    B = Eigen::MatrixXd::Zero(n, n);
    for (const Eigen::MatrixXd& a : samples) B += (a / largest).cwiseAbs2();
  }
  std::vector<int> exponents(static_cast<std::size_t>(n), 0);
  if (balance && n > 1) {
    exponents = BalanceExponents(B);
    double before = 0.0, after = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      for (Eigen::Index i = 0; i < n; ++i) {
        if (i == j) continue;
        before += B(i, j);
        after += B(i, j) * std::ldexp(1.0, 2 * (exponents[static_cast<std::size_t>(j)] -
                                                 exponents[static_cast<std::size_t>(i)]));
      }
    }
    if (!(after * kMinBalanceGain <= before)) std::fill(exponents.begin(), exponents.end(), 0);
  }
  double reference = 0.0;
  auto time_scale_of = [&](const Eigen::VectorXd& d) {
    double norm = 0.0;
    for (const Eigen::MatrixXd& a : samples) {
      const Eigen::MatrixXd balanced = d.cwiseInverse().asDiagonal() * a * d.asDiagonal();
      // The Frobenius norm without overflow: relative to the largest entry.
      const double top = balanced.cwiseAbs().maxCoeff();
      if (top > 0.0) norm = std::max(norm, top * (balanced / top).norm());
    }
    reference = norm;
    return norm > 0.0 ? NearestPowerOfTwo(norm) : 1.0;
  };
  auto exact = [&](const ProblemScaling& s) {
    for (const Eigen::MatrixXd& a : samples) {
      const Eigen::MatrixXd scaled = s.ScaleState(a);
      if (!scaled.allFinite() || !AllNormal(scaled)) return false;
    }
    return true;
  };
  Eigen::VectorXd d(n);
  for (Eigen::Index i = 0; i < n; ++i) d(i) = std::ldexp(1.0, exponents[static_cast<std::size_t>(i)]);
  scaling.state_scale = d;
  scaling.time_scale = time_scale_of(d);
  scaling.reference_rate = reference;
  if (exact(scaling)) return scaling;
  // An entry would leave the normal range: no balancing, time scale only.
  scaling.state_scale = Eigen::VectorXd::Ones(n);
  scaling.time_scale = time_scale_of(scaling.state_scale);
  scaling.reference_rate = reference;
  if (exact(scaling)) return scaling;
  return ProblemScaling{1.0, Eigen::VectorXd::Ones(n), reference};
}

ParameterMatrix ScaleRowsAndColumns(const ParameterMatrix& m, const Eigen::VectorXd& left,
                                    const Eigen::VectorXd& right) {
  if (left.size() != m.rows() || right.size() != m.cols()) {
    throw std::invalid_argument("ScaleRowsAndColumns: scale vectors do not fit the matrix");
  }
  auto scale = [&](const Eigen::MatrixXd& x) -> Eigen::MatrixXd {
    return left.asDiagonal() * x * right.asDiagonal();
  };
  switch (m.form()) {
    case ParameterMatrix::Form::kConstant:
      return ParameterMatrix::Constant(scale(m.matrices().front()));
    case ParameterMatrix::Form::kPolynomial: {
      std::vector<PolynomialTerm> terms = m.terms();
      for (PolynomialTerm& t : terms) t.coefficient = scale(t.coefficient);
      return ParameterMatrix::Polynomial(m.n_parameters(), std::move(terms));
    }
    case ParameterMatrix::Form::kPolytopic: {
      std::vector<Eigen::MatrixXd> vertices;
      vertices.reserve(m.matrices().size());
      for (const Eigen::MatrixXd& v : m.matrices()) vertices.push_back(scale(v));
      return ParameterMatrix::Polytopic(std::move(vertices));
    }
    case ParameterMatrix::Form::kGridded: {
      std::vector<Eigen::MatrixXd> values;
      values.reserve(m.matrices().size());
      for (const Eigen::MatrixXd& v : m.matrices()) values.push_back(scale(v));
      return ParameterMatrix::Gridded(m.grid(), std::move(values));
    }
  }
  throw std::logic_error("ScaleRowsAndColumns: unknown form");
}

RateBound ScaleRate(const RateBound& rate, double sigma) {
  switch (rate.kind()) {
    case RateBoundKind::kUnbounded:
      return RateBound::Unbounded();
    case RateBoundKind::kZero:
      return RateBound::Zero();
    case RateBoundKind::kSymmetric:
      return RateBound::Symmetric(rate.upper() / sigma);
    case RateBoundKind::kInterval:
      return RateBound::Interval(rate.lower() / sigma, rate.upper() / sigma);
  }
  return rate;
}

ParameterSet ScaleRates(const ParameterSet& parameters, double sigma) {
  if (!(sigma > 0.0) || !std::isfinite(sigma)) throw std::invalid_argument("ScaleRates: sigma must be finite and > 0");
  std::vector<Parameter> list;
  list.reserve(parameters.size());
  for (const Parameter& p : parameters.parameters()) {
    list.emplace_back(p.name(), p.unit(), p.min(), p.max(), p.nominal(), ScaleRate(p.rate(), sigma),
                      p.has_grid() ? p.grid() : std::vector<double>{});
  }
  return ParameterSet(std::move(list));
}

}  // namespace lpv
