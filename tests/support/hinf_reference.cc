#include "tests/support/hinf_reference.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <stdexcept>

namespace lpv::testing {

namespace {

using Eigen::MatrixXd;

bool HasImaginaryEigenvalue(const MatrixXd& H) {
  const Eigen::VectorXcd ev = Eigen::EigenSolver<MatrixXd>(H, false).eigenvalues();
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    if (std::abs(ev(i).real()) <= 1e-9 * std::max(1.0, std::abs(ev(i)))) return true;
  }
  return false;
}

// DGKF condition at gamma: a stabilising X >= 0 of the Riccati equation.
bool RiccatiSolvable(const MatrixXd& A, const MatrixXd& B1, const MatrixXd& B2, const MatrixXd& C1, double gamma) {
  const Eigen::Index n = A.rows();
  MatrixXd H(2 * n, 2 * n);
  H << A, B1 * B1.transpose() / (gamma * gamma) - B2 * B2.transpose(), -C1.transpose() * C1, -A.transpose();
  if (HasImaginaryEigenvalue(H)) return false;
  const Eigen::ComplexEigenSolver<MatrixXd> es(H);
  Eigen::MatrixXcd V(2 * n, n);
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    if (es.eigenvalues()(i).real() < 0.0) {
      if (k == n) return false;
      V.col(k++) = es.eigenvectors().col(i);
    }
  }
  if (k != n) return false;
  const Eigen::MatrixXcd X1 = V.topRows(n), X2 = V.bottomRows(n);
  const Eigen::FullPivLU<Eigen::MatrixXcd> lu(X1);
  if (!lu.isInvertible()) return false;
  const Eigen::MatrixXcd X = X2 * lu.inverse();
  if (X.imag().norm() > 1e-6 * std::max(1.0, X.real().norm())) return false;
  const MatrixXd Xr = 0.5 * (X.real() + X.real().transpose());
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(Xr).eigenvalues().minCoeff() >= -1e-9 * std::max(1.0, Xr.norm());
}

}  // namespace

double HinfNorm(const MatrixXd& A, const MatrixXd& B, const MatrixXd& C) {
  if (Eigen::EigenSolver<MatrixXd>(A, false).eigenvalues().real().maxCoeff() >= 0.0) {
    throw std::invalid_argument("HinfNorm: A is not Hurwitz");
  }
  const Eigen::Index n = A.rows();
  auto above = [&](double gamma) {
    MatrixXd H(2 * n, 2 * n);
    H << A, B * B.transpose() / (gamma * gamma), -C.transpose() * C, -A.transpose();
    return !HasImaginaryEigenvalue(H);
  };
  double hi = 1.0;
  while (!above(hi)) hi *= 2.0;
  double lo = 0.0;
  while (hi - lo > 1e-10 * hi) {
    const double mid = 0.5 * (lo + hi);
    (above(mid) ? hi : lo) = mid;
  }
  return hi;
}

double StateFeedbackHinfOptimum(const MatrixXd& A, const MatrixXd& B1, const MatrixXd& B2, const MatrixXd& C1) {
  double hi = 1.0;
  int doublings = 0;
  while (!RiccatiSolvable(A, B1, B2, C1, hi)) {
    hi *= 2.0;
    if (++doublings > 60) throw std::invalid_argument("StateFeedbackHinfOptimum: no finite bound");
  }
  double lo = 0.0;
  while (hi - lo > 1e-9 * hi) {
    const double mid = 0.5 * (lo + hi);
    (RiccatiSolvable(A, B1, B2, C1, mid) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace lpv::testing
