// Phase 1 and the solve on one set of blocks (phases.h).
#include "solvers/ipopt/phases.h"

#include <IpIpoptApplication.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "lpv/core/error.h"
#include "lpv/lmi/constraint_generation.h"
#include "solvers/ipopt/epigraph_split.h"
#include "solvers/ipopt/ipopt_status.h"

namespace lpv::ipopt_internal {
namespace {

/// z clamped to 0.9 of the box |z_j| <= bound (phase 1's barrier needs a
/// positive slack to it).
Eigen::VectorXd InsideBox(const Eigen::VectorXd& z, double bound) {
  return z.cwiseMax(-0.9 * bound).cwiseMin(0.9 * bound);
}

}  // namespace

double MinEigenvalue(const ReducedProblem& rp, int b, const Eigen::VectorXd& z) {
  return BlockMinEigenvalue(rp, b, z);
}

double LeastEigenvalue(const ReducedProblem& rp, const std::vector<int>& blocks,
                       const Eigen::VectorXd& z) {
  double lam = std::numeric_limits<double>::infinity();
  for (int b : blocks) lam = std::min(lam, MinEigenvalue(rp, b, z));
  return lam;
}

SubResult Phases::Phase1(const std::vector<int>& vars, const std::vector<int>& blocks,
                          const Eigen::VectorXd& z0, double stop_t, SolveContext& ctx,
                          double* t_out) const {
  const ReducedProblem& rp = *ctx.reduced;
  const Eigen::VectorXd zs = InsideBox(z0, o_.variable_bound);
  const double lam = LeastEigenvalue(rp, blocks, zs);
  SubResult sub;
  sub.z = zs;
  if (!std::isfinite(lam)) {
    sub.status = SolverStatus::kNumericalFailure;
    ctx.log += "phase 1: non-finite block at the start; ";
    return sub;
  }
  if (lam >= stop_t) {
    *t_out = lam;
    sub.status = SolverStatus::kSolved;
    ctx.log += "phase 1: start strictly feasible; ";
    return sub;
  }
  NlpSetup s;
  s.reduced = &rp;
  s.vars = vars;
  s.blocks = blocks;
  s.with_t = true;
  s.box = o_.variable_bound;
  s.z_start = zs;
  s.t_start = lam - (1.0 + 0.1 * std::abs(lam));
  s.stop_t = stop_t;
  const double tol = ctx.options->tolerance;
  NlpResult r;
  int status = Ipopt::Internal_Error;
  // Pivots: a converged t* < 0; barrier: t + gap < 0 (the gap is known).
  bool infeasible = false;
  if (e_.formulation == IpoptFormulation::kPivots) {
    const CallOutcome c = RunIpopt(s, tol, ctx);
    r = c.result;
    status = c.app_status;
    infeasible = r.t < 0.0;
  } else {
    // Barrier path from mu = kPhase1Mu (BarrierPath).
    PathShape shape;
    shape.reduced = &rp;
    shape.vars = vars;
    shape.blocks = blocks;
    shape.with_t = true;
    shape.box = o_.variable_bound;
    shape.cost = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(vars.size()) + 1);
    shape.cost(shape.cost.size() - 1) = -1.0;
    const PathEnd end =
        BarrierPath(shape, StartPoint(shape, zs, s.t_start), kPhase1Mu, stop_t, ctx);
    status = end.status;
    if (end.accepted) {
      PathResultInto(shape, end, zs, &r);
      infeasible = r.t + ProblemGap(shape, end.last, end.point) < 0.0;
    }
  }
  sub.z = r.have_final ? r.z : zs;
  sub.duals = r.duals;
  *t_out = r.t;
  if (r.deadline_hit) {
    sub.status = SolverStatus::kTimeLimit;
  } else if (r.early_stop) {
    sub.status = SolverStatus::kSolved;
  } else {
    sub.status = MapIpoptStatus(status);
    if (sub.status == SolverStatus::kDualInfeasible) sub.status = SolverStatus::kNumericalFailure;
    // Converged with t* < 0 but t + gap >= 0 (t* within the gap of 0):
    // neither verdict; SolveBlocks reports that.
    if (sub.status == SolverStatus::kSolved && infeasible) sub.phase1_infeasible = true;
  }
  ctx.log += std::string("phase 1: ") + (r.early_stop ? "stopped at t = " : "t* = ") +
             FormatNumber(r.t) + " (" + IpoptStatusText(status) + "); ";
  return sub;
}

bool Phases::SplitPhase1(const std::vector<int>& vars, const std::vector<int>& blocks,
                          const Eigen::VectorXd& z0, double stop_t, SolveContext& ctx,
                          SubResult* p1, double* t1) const {
  if (!e_.phase1_epigraph_split) return false;
  const ReducedProblem& rp = *ctx.reduced;
  // A start inside every block is returned unchanged by Phase1 (a warm
  // start of a feasibility problem must come back as it was).
  if (LeastEigenvalue(rp, blocks, InsideBox(z0, o_.variable_bound)) >= stop_t) return false;
  const EpigraphSplit split = SplitEpigraph(rp, vars, blocks);
  if (split.dropped_blocks.empty()) return false;
  ctx.log += "phase 1 without " + std::to_string(split.dropped_blocks.size()) +
             " epigraph blocks; ";
  if (split.kept_blocks.empty()) {
    *p1 = SubResult();
    p1->z = z0;
    p1->status = SolverStatus::kSolved;
    *t1 = stop_t;
  } else {
    *p1 = Phase1(split.kept_vars, split.kept_blocks, z0, stop_t, ctx, t1);
    // A failure or a certificate of the kept blocks is the whole answer
    // (the certificate's multipliers on the dropped blocks are zero).
    if (p1->status != SolverStatus::kSolved || p1->phase1_infeasible || !(*t1 > 0.0)) return true;
  }
  // The dropped blocks inside by the kept blocks' margin (t1, at least
  // stop_t): the fewest Ipopt iterations of the choices compared in
  // docs/ipopt_backend.md (phase 1's shift).
  const double tau = std::max(stop_t, *t1);
  const double shift = EpigraphShift(rp, split, p1->z, tau);
  // The fall-backs run Phase1 on every block from the kept blocks' point.
  const auto again = [&](const std::string& why) {
    ctx.log += "epigraph shift " + why + ", phase 1 again with every block; ";
    const Eigen::VectorXd from = p1->z;
    *p1 = Phase1(vars, blocks, from, stop_t, ctx, t1);
    return true;
  };
  if (!std::isfinite(shift)) return again("not computable");
  const Eigen::VectorXd z = p1->z + shift * split.direction;
  // |z_j| of the moved scalars only (unused scalars of a warm start may be
  // large and are not this shift's doing).
  const double moved = z.cwiseProduct(split.direction).cwiseAbs().maxCoeff();
  if (!(moved < 0.9 * o_.variable_bound)) {
    return again("beyond the box (" + FormatNumber(moved) + ")");
  }
  const double lam = LeastEigenvalue(rp, blocks, z);
  // The kept blocks are inside by t1 <= tau, the dropped ones by tau.
  if (!(lam > 0.5 * *t1)) return again("left a block at " + FormatNumber(lam));
  p1->z = z;
  *t1 = lam;
  return true;
}

SubResult Phases::SolveBlocks(const std::vector<int>& vars, const std::vector<int>& blocks,
                               const Eigen::VectorXd& z0, bool has_cost, SolveContext& ctx,
                               std::vector<TrailPoint>* trail) const {
  // Phase 1 stops once the point is inside by 1e-3 of the data's scale:
  // enough for the verdict's rounding allowance (~1e-14 relative) and for
  // phase 2 to start away from the boundary.
  double scale = 1.0;
  for (int b : blocks) {
    const ReducedBlock& rb = ctx.reduced->blocks[static_cast<std::size_t>(b)];
    scale = std::max(scale, rb.constant.cwiseAbs().maxCoeff());
  }
  double t1 = 0.0;
  const double stop_t = 1e-3 * scale;
  SubResult p1;
  if (!SplitPhase1(vars, blocks, z0, stop_t, ctx, &p1, &t1)) {
    p1 = Phase1(vars, blocks, z0, stop_t, ctx, &t1);
  }
  if (p1.status != SolverStatus::kSolved || p1.phase1_infeasible) {
    if (p1.phase1_infeasible) p1.status = SolverStatus::kPrimalInfeasible;
    return p1;
  }
  if (!(t1 > 0.0)) {
    // Phase 1 converged to t* = 0 (to roundoff): the set has no interior
    // point; neither verdict can be claimed from here.
    p1.status = SolverStatus::kNumericalFailure;
    ctx.log += "phase 1: no strictly feasible point (t* <= 0 without certificate); ";
    return p1;
  }
  if (!has_cost) return p1;
  return Phase2(vars, blocks, p1.z, ctx, trail);
}

}  // namespace lpv::ipopt_internal
