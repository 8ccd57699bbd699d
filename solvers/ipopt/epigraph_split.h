// Phase 1 without the epigraph scalars of a problem.
//
// A reduced scalar z_j whose coefficient is definite, of one sign, in every
// block it appears in (the t of max t s.t. N(x) - t I >= 0, t <= 1; the
// gamma of min gamma s.t. gamma I - M(x) >= 0) can make all of its blocks
// positive definite on its own: its blocks are feasible for every value of
// the other scalars once z_j is far enough in that direction. For phase 1
// (max t' s.t. G_b(z) >= t' I, |z| <= box) such a scalar is a direction
// along which the blocks grow without bound, so the barrier's centres lie
// at the box, |z_j| ~ 1e6, and Ipopt's full Newton steps reach them by
// doubling |z_j| per iteration (measured: docs/ipopt_backend.md, "Phase 1
// without the epigraph blocks"). SplitEpigraph finds these scalars;
// phase 1 then runs on the blocks that contain none of them, and
// EpigraphShift moves the scalars afterwards so that their blocks are
// inside by a given margin. An infeasibility certificate of the kept
// blocks (zero multipliers on the dropped ones) is one of the whole
// problem: its dual equations hold for the kept blocks' scalars, and every
// other scalar appears in no kept block.
// Internal to solvers/ipopt.
#ifndef LPV_SOLVERS_IPOPT_EPIGRAPH_SPLIT_H_
#define LPV_SOLVERS_IPOPT_EPIGRAPH_SPLIT_H_

#include <vector>

#include <Eigen/Core>

#include "lpv/lmi/reduced_problem.h"

namespace lpv::ipopt_internal {

struct EpigraphSplit {
  /// Blocks (of the given set) that contain no epigraph scalar.
  std::vector<int> kept_blocks;
  /// Blocks that contain at least one.
  std::vector<int> dropped_blocks;
  /// Scalars (of the given set) that appear in some kept block, increasing.
  std::vector<int> kept_vars;
  /// num_reduced entries: +1 (coefficients positive definite) or -1
  /// (negative definite) on the epigraph scalars, 0 elsewhere. Moving z
  /// along it adds a positive definite matrix to every dropped block.
  Eigen::VectorXd direction;
};

/// The epigraph scalars among `vars` (reduced scalars) over `blocks` (of
/// rp): a scalar is one when its coefficient is definite (least eigenvalue
/// above 1e-10 of the largest in modulus and above 1e-12 of the block's
/// largest entry, after the same sign on every diagonal entry as a cheap
/// pre-test on the sparse diagonal) with the same sign in every block of
/// `blocks` it appears in, and it appears in at least one. Scalars outside
/// `vars` are never epigraph scalars. Costs one eigenvalue decomposition
/// per (scalar, block) pair that passes the diagonal pre-test.
EpigraphSplit SplitEpigraph(const ReducedProblem& rp, const std::vector<int>& vars,
                            const std::vector<int>& blocks);

/// The step s such that every dropped block at z + s direction has least
/// eigenvalue at least tau, the tightest exactly tau (the largest of the
/// per-block generalized eigenvalues
/// lambda_max(tau I - G_b(z), D_b), D_b the block's coefficient along the
/// direction); NaN when a D_b is not positive definite numerically or z
/// has non-finite entries. z has num_reduced entries.
double EpigraphShift(const ReducedProblem& rp, const EpigraphSplit& split,
                     const Eigen::VectorXd& z, double tau);

}  // namespace lpv::ipopt_internal

#endif  // LPV_SOLVERS_IPOPT_EPIGRAPH_SPLIT_H_
