// Every LMI at once, or constraint generation's rounds (ipopt_rounds.h).
#include "solvers/ipopt/ipopt_rounds.h"

#include <algorithm>
#include <numeric>
#include <string>
#include <utility>

#include "lpv/core/error.h"

namespace lpv::ipopt_internal {
namespace {

/// Where a round after the first starts: instead of phase 1 from the last
/// optimum (at which the added LMIs are violated) and phase 2 from its
/// start, phase 2 from the most advanced centred point of the last round's
/// path at which every added LMI is inside by 1e-3 of its scale (phase 1's
/// stop) and every old one, inside at every centred point, is still
/// positive definite when recomputed from z (by 1e-9 of its scale).
/// Measured (docs/ipopt_backend.md): common n = 16, N = 100: 452 -> 378
/// Ipopt iterations; rate n = 12, N = 100: 132 -> 89; synthesis n = 12,
/// N = 100: 179 -> 135; same optima and verdicts. Null when no point of the
/// trail qualifies.
const TrailPoint* ReusablePoint(const ReducedProblem& rp, const std::vector<TrailPoint>& trail,
                                const std::vector<int>& active, const std::vector<int>& added) {
  for (auto it = trail.rbegin(); it != trail.rend(); ++it) {
    bool inside = true;
    for (int b : active) {
      const ReducedBlock& rb = rp.blocks[static_cast<std::size_t>(b)];
      const bool is_new = std::find(added.begin(), added.end(), b) != added.end();
      const double margin =
          (is_new ? 1e-3 : 1e-9) * std::max(1.0, rb.constant.cwiseAbs().maxCoeff());
      if (!(MinEigenvalue(rp, b, it->z) >= margin)) {
        inside = false;
        break;
      }
    }
    if (inside) return &*it;
  }
  return nullptr;
}

/// One round on `active`: phase 2 from a point of the last round's path
/// (`warm`) or, without one, phase 1 and phase 2 from z0.
SubResult SolveRound(const Phases& phases, const std::vector<int>& vars,
                     const std::vector<int>& active, const Eigen::VectorXd& z0, bool has_cost,
                     const TrailPoint* warm, SolveContext& ctx, std::vector<TrailPoint>* trail) {
  if (warm == nullptr) return phases.SolveBlocks(vars, active, z0, has_cost, ctx, trail);
  ctx.log += warm->mu > 0.0
                 ? "phase 2 from the last path's point at mu = " + FormatNumber(warm->mu) + "; "
                 : std::string("phase 2 from the last path's start; ");
  const TrailPoint from = *warm;
  // From the most centred mu at that point (MostCentredMu), not its own
  // mu: the added LMIs are not centred there (common n = 12, N = 100:
  // 228 Ipopt iterations against 250 from the trail's mu).
  SubResult sub = phases.Phase2(vars, active, from.z, ctx, trail);
  // Again from phase 1 only when that can still help: not at the
  // iteration or time limit, and not for an unbounded subproblem.
  if (sub.status != SolverStatus::kSolved && sub.status != SolverStatus::kTimeLimit &&
      sub.status != SolverStatus::kDualInfeasible &&
      ctx.iterations < ctx.options->max_iterations && Clock::now() < ctx.deadline) {
    ctx.log += "again from phase 1; ";
    sub = phases.SolveBlocks(vars, active, z0, has_cost, ctx, trail);
  }
  return sub;
}

}  // namespace

RoundsResult SolveRounds(const Phases& phases, const IpoptExperimentOptions& e,
                         const std::vector<int>& vars, bool has_cost, const Eigen::VectorXd& z0,
                         SeparationOracle* oracle, SolveContext& ctx) {
  const ReducedProblem& rp = *ctx.reduced;
  std::vector<int> active;
  if (oracle != nullptr) {
    active = oracle->active();
  } else {
    active.resize(rp.blocks.size());
    std::iota(active.begin(), active.end(), 0);
  }
  // Checked early on each round's path (early_gap): the first round's
  // optimum violates most of what is added, and the path to it was run to
  // the full tolerance for nothing.
  std::vector<std::pair<double, int>> early_violated;
  if (oracle != nullptr && has_cost && e.early_gap > 0.0) {
    ctx.early_gap = e.early_gap;
    ctx.early_check = [&early_violated, oracle](const Eigen::VectorXd& z) {
      early_violated = oracle->Violated(z);
      return !early_violated.empty();
    };
  }
  RoundsResult out;
  Eigen::VectorXd start = z0;
  std::vector<int> added;
  for (;;) {
    const TrailPoint* warm = e.reuse_path && has_cost && !added.empty()
                                 ? ReusablePoint(rp, out.trail, active, added)
                                 : nullptr;
    out.sub = SolveRound(phases, vars, active, start, has_cost, warm, ctx, &out.trail);
    if (oracle == nullptr || out.sub.status != SolverStatus::kSolved) break;
    // Check every inactive sampled LMI at the subproblem's solution (or at
    // the early check's point, where some were violated); add the most
    // violated ones, no two with nearly parallel cuts (the oracle's choice).
    const bool early = ctx.interrupted;
    ctx.interrupted = false;
    const std::vector<std::pair<double, int>> violated =
        early ? early_violated : oracle->Violated(out.sub.z);
    ctx.log += oracle->Note(violated, early);
    if (violated.empty()) break;
    added = oracle->Add(violated, out.sub.z);
    active = oracle->active();
    start = out.sub.z;
  }
  // The check refers to this function's locals.
  ctx.early_check = nullptr;
  return out;
}

}  // namespace lpv::ipopt_internal
