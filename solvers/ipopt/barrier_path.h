// The barrier path of the barrier formulation (ipopt_options.h): stages in
// coordinates scaled at each stage's base point (scaled_stage.h), each one
// Ipopt call stopped by the Newton decrement, mu reduced by a predictor
// along the central path, until the duality gap is below the tolerance.
// Shared by phase 1 (with t, a box) and phase 2 (the objective).
// Internal to solvers/ipopt.
#ifndef LPV_SOLVERS_IPOPT_BARRIER_PATH_H_
#define LPV_SOLVERS_IPOPT_BARRIER_PATH_H_

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "lpv/lmi/reduced_problem.h"
#include "solvers/ipopt/ipopt_call.h"
#include "solvers/ipopt/lmi_nlp.h"
#include "solvers/ipopt/scaled_stage.h"
#include "solvers/ipopt/stage_nlp.h"

namespace lpv::ipopt_internal {

/// Phase 1's path starts at this mu. Measured and not adopted: starting at
/// 0.01 saves the first stage's centring (7-18 Ipopt iterations; nine
/// benchmark cases n = 2..12: 323 -> 220 iterations in all, 0.1: 224), but
/// on weakly infeasible problems (sup t = 0, e.g. the bounded real lemma of
/// an unstable A, tests/analysis/l2_gain_test.cc) the path then ends where
/// the box multipliers leave the infeasibility certificate's radius below
/// 1e6 (6.7e4 instead of 1.8e6): `unknown` instead of `infeasible`.
constexpr double kPhase1Mu = 1.0;

/// A centred point of a phase-2 path: its mu and the reduced z.
struct TrailPoint {
  double mu = 0.0;
  Eigen::VectorXd z;
};

/// Where a barrier path ended.
struct PathEnd {
  BarrierPoint point;     ///< the last accepted point (the start if none)
  StageResult last;       ///< the last accepted stage's result
  int status = Ipopt::Internal_Error;  ///< Solve_Succeeded when converged
  bool accepted = false;  ///< some stage was accepted
};

/// sum of m_b over `blocks` (the barrier's duality-gap bound is mu times it).
double SumOfBlockSizes(const ReducedProblem& rp, const std::vector<int>& blocks);

/// A bound on the duality gap of the LMI problem over the box (not of the
/// boxed barrier problem) at a stage's end. The blocks' duals alone satisfy
/// the dual equations up to r = u_lo - u_hi (the box multipliers), so for
/// every feasible z* in the box c'z* >= -<F_0, Z> - r'z* >= -<F_0, Z> -
/// box |r|_1, and c'z - that <= sum <G_b, Z_b> - r'z + box |r|_1. With the
/// box inactive the last two terms are about 2 mu sum |z_j| / box, far below
/// the box's own share mu * 2 n of the barrier problem's gap (a stage).
double ProblemGap(const PathShape& shape, const StageResult& r, const BarrierPoint& p);

/// The start of a barrier path: u = (z_vars, t), G_b(z) - t I.
BarrierPoint StartPoint(const PathShape& shape, const Eigen::VectorXd& z, double t);

/// The barrier path over `shape` from `start`: mu from mu0 (mu0 < 0: the
/// most centred mu at the start, -mu0 as fallback) down by the predictor,
/// until the duality gap is below the solve tolerance, phase 1 stops early
/// (t >= stop_t, or t + gap < 0), the path stalls, Ipopt fails, the
/// deadline passes, or (phase 2, with z_template) ctx.early_check finds a
/// violated inactive LMI at a centred point of small gap (ctx.interrupted).
/// Every stage takes at most stage_cap Ipopt iterations. With `trail` and
/// `z_template` (the reduced z whose path scalars the path moves), the
/// centred points are appended to *trail.
PathEnd BarrierPath(const PathShape& shape, const BarrierPoint& start, double mu0,
                    double stop_t, SolveContext& ctx,
                    int stage_cap = std::numeric_limits<int>::max(),
                    std::vector<TrailPoint>* trail = nullptr,
                    const Eigen::VectorXd* z_template = nullptr);

/// The path's end as reduced z (z_start with the path's scalars set),
/// duals in problem order (zero for the blocks not on the path), t.
void PathResultInto(const PathShape& shape, const PathEnd& end, const Eigen::VectorXd& z_start,
                    NlpResult* r);

}  // namespace lpv::ipopt_internal

#endif  // LPV_SOLVERS_IPOPT_BARRIER_PATH_H_
