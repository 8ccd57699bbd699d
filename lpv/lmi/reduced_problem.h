// An LmiProblem with its equalities eliminated, in the affine form solver
// backends consume: blocks G_b(z) = G0_b + sum_j z_j G_jb >= 0 over the
// reduced scalars z, where x = x0 + T z parametrises every x satisfying the
// equalities (T an orthonormal basis of the null space of E in E x + e = 0,
// x0 the least-norm solution). Shared by the CSDP and Ipopt backends so that
// both see the same data.
//
// Why eliminate: writing each equality as the pair +-(E x + e) >= 0 leaves an
// interior-point method no strictly feasible point (the pair's slack is zero
// at every feasible x): it then loses accuracy or stalls.
#ifndef LPV_LMI_REDUCED_PROBLEM_H_
#define LPV_LMI_REDUCED_PROBLEM_H_

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "lpv/lmi/lmi_problem.h"

namespace lpv {

/// One LMI after the change of variables, its margin folded in:
/// G(z) = F(x0 + T z) - margin I = constant + sum_t z_{vars[t]} terms[t].
struct ReducedBlock {
  Eigen::MatrixXd constant;                        ///< size x size, symmetric
  std::vector<int> vars;                           ///< reduced scalars j with G_j != 0, increasing
  std::vector<Eigen::SparseMatrix<double>> terms;  ///< G_j, symmetric, same order as vars
};

struct ReducedProblem {
  int num_scalars = 0;  ///< size of x (LmiProblem::num_scalars())
  int num_reduced = 0;  ///< size of z
  Eigen::VectorXd x0;   ///< num_scalars
  /// num_scalars x num_reduced; empty when there are no equalities (T = I).
  Eigen::MatrixXd T;
  std::vector<ReducedBlock> blocks;  ///< one per LMI, in problem order
  Eigen::VectorXd cost;              ///< T'c (num_reduced)
  double cost_offset = 0.0;          ///< c'x0 + the objective constant
  /// used[j]: z_j appears in some block.
  std::vector<bool> used;
  /// False when the equalities contradict each other (least-squares residual
  /// above 1e-9 relative); the blocks are then empty.
  bool equalities_consistent = true;
  double equality_residual = 0.0;  ///< |E x0 + e|_2

  /// x = x0 + T z.
  Eigen::VectorXd Expand(const Eigen::VectorXd& z) const;
  /// G_b(z) as a dense symmetric matrix.
  Eigen::MatrixXd BlockValue(int b, const Eigen::VectorXd& z) const;
  /// Equality multipliers lambda (one per row of LmiProblem::EqualityRows())
  /// for LMI multipliers Z_b with the Lagrangian
  ///   c'x - sum_b tr(Z_b (F_b(x) - m_b I)) + lambda'(E x + e):
  /// lambda = pinv(E') g, g_k = sum_b tr(Z_b F_kb) - c_k. Empty without
  /// equalities.
  Eigen::VectorXd EqualityDuals(const LmiProblem& problem,
                                const std::vector<Eigen::MatrixXd>& Z) const;

  // The SVD pieces of E used by EqualityDuals (empty without equalities).
  Eigen::MatrixXd eq_range;      ///< U_r
  Eigen::MatrixXd eq_corange;    ///< V_r
  Eigen::VectorXd eq_inv_sigma;  ///< 1 / sigma_r
};

/// Eliminates the equalities of `problem` (SVD of E; rank threshold
/// max(rows, cols) * eps * sigma_max) and expresses every LMI in z. Entries
/// of a reduced coefficient below 1e-14 of its largest are dropped
/// (roundoff of the orthonormal change of variables). Does not throw for a
/// valid problem.
ReducedProblem ReduceProblem(const LmiProblem& problem);

}  // namespace lpv

#endif  // LPV_LMI_REDUCED_PROBLEM_H_
