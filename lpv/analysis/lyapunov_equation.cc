#include "lpv/analysis/lyapunov_equation.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace lpv {

std::optional<Eigen::MatrixXd> SolveLyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || Q.rows() != n || Q.cols() != n || n == 0) {
    throw std::invalid_argument("SolveLyapunov: A and Q must be square and of one size");
  }
  if (!A.allFinite() || !Q.allFinite()) throw std::invalid_argument("SolveLyapunov: non-finite data");
  Eigen::RealSchur<Eigen::MatrixXd> schur(A);
  if (schur.info() != Eigen::Success) return std::nullopt;
  const Eigen::MatrixXd& T = schur.matrixT();
  const Eigen::MatrixXd& U = schur.matrixU();
  // Diagonal blocks of T: a 2 x 2 block where the subdiagonal is non-zero.
  std::vector<Eigen::Index> start;
  for (Eigen::Index i = 0; i < n;) {
    start.push_back(i);
    i += (i + 1 < n && T(i + 1, i) != 0.0) ? 2 : 1;
  }
  start.push_back(n);
  const std::size_t blocks = start.size() - 1;
  const Eigen::MatrixXd C = -(U.transpose() * Q * U);
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(n, n);
  const double scale = std::max(1.0, T.cwiseAbs().maxCoeff());
  // Block (i, j): T_ii' Y_ij + Y_ij T_jj = C_ij - sum_{k<i} T_ki' Y_kj -
  // sum_{k<j} Y_ik T_kj, in order of increasing j, then i.
  for (std::size_t bj = 0; bj < blocks; ++bj) {
    const Eigen::Index j0 = start[bj], q = start[bj + 1] - start[bj];
    for (std::size_t bi = 0; bi < blocks; ++bi) {
      const Eigen::Index i0 = start[bi], p = start[bi + 1] - start[bi];
      Eigen::MatrixXd R = C.block(i0, j0, p, q);
      if (i0 > 0) R -= T.block(0, i0, i0, p).transpose() * Y.block(0, j0, i0, q);
      if (j0 > 0) R -= Y.block(i0, 0, p, j0) * T.block(0, j0, j0, q);
      const Eigen::MatrixXd Tii = T.block(i0, i0, p, p);
      const Eigen::MatrixXd Tjj = T.block(j0, j0, q, q);
      // vec(Tii' Y + Y Tjj) = (I_q kron Tii' + Tjj' kron I_p) vec(Y).
      Eigen::MatrixXd K = Eigen::MatrixXd::Zero(p * q, p * q);
      for (Eigen::Index c = 0; c < q; ++c) {
        K.block(c * p, c * p, p, p) += Tii.transpose();
        for (Eigen::Index r = 0; r < q; ++r) {
          K.block(r * p, c * p, p, p) += Tjj(c, r) * Eigen::MatrixXd::Identity(p, p);
        }
      }
      const Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
      // lambda_i + lambda_j ~ 0 relative to A: singular to working precision.
      if (lu.rank() < p * q ||
          std::abs(lu.determinant()) < std::pow(64.0 * std::numeric_limits<double>::epsilon() * scale,
                                                static_cast<double>(p * q))) {
        return std::nullopt;
      }
      const Eigen::VectorXd y = lu.solve(Eigen::Map<const Eigen::VectorXd>(R.data(), p * q));
      Y.block(i0, j0, p, q) = Eigen::Map<const Eigen::MatrixXd>(y.data(), p, q);
    }
  }
  Eigen::MatrixXd X = U * Y * U.transpose();
  X = (0.5 * (X + X.transpose())).eval();
  if (!X.allFinite()) return std::nullopt;
  return X;
}

}  // namespace lpv
