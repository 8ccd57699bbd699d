#include "lpv/lmi/definiteness.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace lpv {

double InverseSqrtPowerOfTwo(double d) {
  int exponent = 0;
  std::frexp(d, &exponent);  // d = m 2^e, m in [0.5, 1)
  return std::ldexp(1.0, -(exponent / 2));
}

double RoundingGamma(int k) {
  const double eps = std::numeric_limits<double>::epsilon();
  return static_cast<double>(k) * eps / (1.0 - static_cast<double>(k) * eps);
}

DefinitenessBound PositiveDefiniteBound(const Eigen::MatrixXd& m, const Eigen::MatrixXd& error) {
  const double eps = std::numeric_limits<double>::epsilon();
  const Eigen::Index n = m.rows();
  DefinitenessBound b;
  const Eigen::MatrixXd s = 0.5 * (m + m.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> plain(s, Eigen::EigenvaluesOnly);
  if (plain.info() != Eigen::Success || !s.allFinite()) {
    b.lower = b.smallest = -std::numeric_limits<double>::infinity();
    return b;
  }
  b.smallest = plain.eigenvalues()(0);
  b.largest = plain.eigenvalues()(n - 1);
  const double e_norm = error.size() == 0 ? 0.0 : error.norm();
  const double norm = std::max(std::abs(b.smallest), std::abs(b.largest));
  b.lower = b.smallest - 10.0 * static_cast<double>(n) * eps * norm - e_norm;
  if (s.diagonal().minCoeff() > 0.0) {
    Eigen::VectorXd delta(n);
    for (Eigen::Index i = 0; i < n; ++i) delta(i) = InverseSqrtPowerOfTwo(s(i, i));
    const Eigen::MatrixXd h = delta.asDiagonal() * s * delta.asDiagonal();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> scaled(h, Eigen::EigenvaluesOnly);
    if (scaled.info() == Eigen::Success) {
      const double hmin = scaled.eigenvalues()(0);
      const double hnorm = std::max(std::abs(hmin), std::abs(scaled.eigenvalues()(n - 1)));
      const double he = error.size() == 0 ? 0.0 : (delta.asDiagonal() * error * delta.asDiagonal()).norm();
      const double hlower = hmin - 10.0 * static_cast<double>(n) * eps * hnorm - he;
      if (hlower > 0.0) {
        const double smallest_scale = 1.0 / (delta.maxCoeff() * delta.maxCoeff());
        b.lower = std::max(b.lower, hlower * smallest_scale);
        // The scaled bound may underflow to 0 for extreme scales; the
        // test itself is the sign of hlower.
        b.positive = true;
      }
    }
  }
  b.positive = b.positive || b.lower > 0.0;
  return b;
}

}  // namespace lpv
