// Per-LMI-block derivative machinery of the pivot formulation (lmi_nlp.h).
//
// For a symmetric positive definite block G (size m) with Cholesky factor
// G = C C', the pivots of G = L D L' (L unit lower) are D_j = C_jj^2, and for
// a coefficient matrix G_k of the block the "whitened" coefficient is
//   W_k = C^{-1} G_k C^{-T}.
// Everything the pivot formulation needs is a contraction of the W_k:
//   d D_j / d z_k        = D_j W_k(j, j)
//   d^2 D_j[k, l]        = -2 D_j sum_{i<j} W_k(i, j) W_l(i, j)
// (derivations in docs/ipopt_backend.md). Internal to solvers/ipopt.
#ifndef LPV_SOLVERS_IPOPT_BLOCK_FACTOR_H_
#define LPV_SOLVERS_IPOPT_BLOCK_FACTOR_H_

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace lpv::ipopt_internal {

class BlockFactor {
 public:
  /// Factors G; false (and the factor is unusable) when G is not positive
  /// definite or has a non-finite entry.
  bool Factor(const Eigen::MatrixXd& G);
  /// D_j (m entries).
  const Eigen::VectorXd& pivots() const { return pivots_; }
  /// C^{-1} (m x m, lower triangular).
  const Eigen::MatrixXd& inverse_factor() const { return cinv_; }
  /// diag(W) for a symmetric coefficient H (sparse), O(nnz(H) m).
  Eigen::VectorXd WhitenedDiagonal(const Eigen::SparseMatrix<double>& H) const;
  /// diag(W) for H = -I.
  Eigen::VectorXd WhitenedDiagonalMinusIdentity() const;
  /// W for a sparse symmetric H, and for H = -I.
  Eigen::MatrixXd Whitened(const Eigen::SparseMatrix<double>& H) const;
  Eigen::MatrixXd WhitenedMinusIdentity() const;

 private:
  Eigen::MatrixXd cinv_;
  Eigen::VectorXd pivots_;
};

}  // namespace lpv::ipopt_internal

#endif  // LPV_SOLVERS_IPOPT_BLOCK_FACTOR_H_
