// Which violated LMIs a constraint-generation round adds.
//
// A round ends with a list of inactive sampled LMIs violated at the round's
// point z, most violated first. On a dense grid the most violated LMIs are
// neighbours: their least eigenvalues define nearly the same cut, and adding
// a batch of them buys the constraint of one LMI at the cost of many blocks
// in every later barrier iteration (rate n = 16, N = 1000, batches of the 32
// most violated: 317 of 4001 LMIs ended active, 745 Ipopt iterations,
// 175 s). SelectDiverseCuts takes them in order of violation but skips
// every LMI whose cut is nearly parallel to one already taken; the skipped
// ones are checked again after the next round, where most hold (the same
// case: 66 active, 450 iterations; docs/ipopt_backend.md).
//
// The cut of LMI b at z: with v a unit eigenvector of the least eigenvalue
// of G_b(z) = G_b0 + sum_j z_j G_bj, the linearisation of that eigenvalue
// is lambda_min(G_b(z)) + g'(z' - z), g_j = v' G_bj v (its gradient when
// the eigenvalue is simple). Two cuts are compared by the cosine of their
// normals g in the reduced coordinates z.
// Used by the constraint-generation layer (constraint_generation.h).
#ifndef LPV_LMI_CUT_SELECTION_H_
#define LPV_LMI_CUT_SELECTION_H_

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "lpv/lmi/reduced_problem.h"

namespace lpv {

/// The unit normal g / |g| (rp.num_reduced entries) of LMI b's cut at z
/// (see above); the zero vector when g = 0 (a block that does not depend on
/// z). b must index rp.blocks and z have rp.num_reduced entries (not
/// checked).
Eigen::VectorXd CutNormal(const ReducedProblem& rp, int b, const Eigen::VectorXd& z);

/// Blocks to add, from `violated` ((least eigenvalue, block) pairs, most
/// violated first): taken in that order, at most `batch` of them, skipping
/// every block whose cut normal at z has a cosine above max_cosine with that
/// of a block already taken (opposite cuts bound from two sides: both are
/// kept). The first is always taken, so a non-empty list
/// gives at least one block. max_cosine >= 1 takes the first `batch`
/// (no eigenvectors are computed then).
std::vector<int> SelectDiverseCuts(const ReducedProblem& rp,
                                   const std::vector<std::pair<double, int>>& violated,
                                   const Eigen::VectorXd& z, int batch, double max_cosine);

}  // namespace lpv

#endif  // LPV_LMI_CUT_SELECTION_H_
