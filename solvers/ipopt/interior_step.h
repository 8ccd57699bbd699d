// A step from a barrier optimum into the interior, for the verdict.
//
// A barrier path keeps the LMIs of its last stage inside by about mu / z_i
// (mu the last barrier parameter, z_i the dual's eigenvalues): an LMI that
// binds with a large multiplier ends with a least eigenvalue near the
// independent check's rounding allowance (lpv/lmi/verdict.h: 10 m eps
// max(1, |F|)). Synthesis n = 4, N = 100: the effort LMI at rho = -1 ended
// 9.6e-13 inside against an allowance of 2.1e-12, so the returned point
// failed the check although the problem has an interior. StepInside moves
// the optimum z a fraction theta of the way to a point `inside` (the last
// barrier path's start, strictly inside every LMI of that path), theta set
// so that the objective rises by at most `budget`. The least eigenvalue is
// concave, so every LMI's at z + theta (inside - z) is at least
// (1 - theta) lambda(z) + theta lambda(inside). The step is taken only when
// it raises the least scaled slack over all blocks (LMIs left out by
// constraint generation may be violated at `inside`).
// Internal to solvers/ipopt.
#ifndef LPV_SOLVERS_IPOPT_INTERIOR_STEP_H_
#define LPV_SOLVERS_IPOPT_INTERIOR_STEP_H_

#include <Eigen/Core>

#include "lpv/lmi/reduced_problem.h"

namespace lpv::ipopt_internal {

/// min over every block b of lambda_min(G_b(z)) / (m_b max(1, |G_b(z)|_2)):
/// the slack in units of the verdict's rounding allowance (up to its factor
/// 10 eps). +inf without blocks. z has rp.num_reduced entries (not checked).
double LeastScaledSlack(const ReducedProblem& rp, const Eigen::VectorXd& z);

struct InteriorStep {
  Eigen::VectorXd z;           ///< z + theta (inside - z) when taken, z otherwise
  double theta = 0.0;          ///< in [0, 1]
  double slack_before = 0.0;   ///< LeastScaledSlack at z
  double slack_after = 0.0;    ///< LeastScaledSlack at z + theta (inside - z)
  bool taken = false;          ///< slack_after > slack_before
};

/// The step above: theta = min(1, budget / c'(inside - z)) with c = rp.cost
/// (1 when c'(inside - z) <= 0: the objective does not rise). budget >= 0,
/// in the units of the objective.
InteriorStep StepInside(const ReducedProblem& rp, const Eigen::VectorXd& z,
                        const Eigen::VectorXd& inside, double budget);

}  // namespace lpv::ipopt_internal

#endif  // LPV_SOLVERS_IPOPT_INTERIOR_STEP_H_
