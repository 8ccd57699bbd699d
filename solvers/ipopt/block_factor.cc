#include "solvers/ipopt/block_factor.h"

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <cmath>

namespace lpv::ipopt_internal {

bool BlockFactor::Factor(const Eigen::MatrixXd& G) {
  if (!G.allFinite()) return false;
  Eigen::LLT<Eigen::MatrixXd> llt(G);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::Index m = G.rows();
  Eigen::MatrixXd C = llt.matrixL();
  pivots_ = C.diagonal().array().square();
  if (!(pivots_.minCoeff() > 0.0) || !pivots_.allFinite()) return false;
  cinv_ = Eigen::MatrixXd::Identity(m, m);
  C.triangularView<Eigen::Lower>().solveInPlace(cinv_);
  return cinv_.allFinite();
}

Eigen::VectorXd BlockFactor::WhitenedDiagonal(const Eigen::SparseMatrix<double>& H) const {
  const Eigen::Index m = cinv_.rows();
  Eigen::VectorXd d = Eigen::VectorXd::Zero(m);
  for (int col = 0; col < H.outerSize(); ++col) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(H, col); it; ++it) {
      // W(j, j) = sum_{r,s} Cinv(j, r) H(r, s) Cinv(j, s)
      d += it.value() * cinv_.col(it.row()).cwiseProduct(cinv_.col(it.col()));
    }
  }
  return d;
}

Eigen::VectorXd BlockFactor::WhitenedDiagonalMinusIdentity() const {
  return -cinv_.rowwise().squaredNorm();
}

Eigen::MatrixXd BlockFactor::Whitened(const Eigen::SparseMatrix<double>& H) const {
  const Eigen::MatrixXd HC = H * cinv_.transpose();
  Eigen::MatrixXd W = cinv_ * HC;
  return 0.5 * (W + W.transpose());
}

Eigen::MatrixXd BlockFactor::WhitenedMinusIdentity() const {
  return -(cinv_ * cinv_.transpose());
}

}  // namespace lpv::ipopt_internal
