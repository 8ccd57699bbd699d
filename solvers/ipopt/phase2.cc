// Phase 2 (phases.h): min c'z s.t. G_b(z) >= 0 from a strictly feasible point.
#include <IpIpoptApplication.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "solvers/ipopt/ipopt_status.h"
#include "solvers/ipopt/phases.h"

namespace lpv::ipopt_internal {

PathEnd Phases::Phase2Path(const std::vector<int>& vars, const std::vector<int>& blocks,
                           const Eigen::VectorXd& z1, SolveContext& ctx,
                           std::vector<TrailPoint>* trail, PathShape* shape) const {
  const ReducedProblem& rp = *ctx.reduced;
  const double total = SumOfBlockSizes(rp, blocks);
  double obj0 = 0.0;
  for (int j : vars) obj0 += rp.cost(j) * z1(j);
  shape->reduced = &rp;
  shape->blocks = blocks;
  // A scalar in none of these blocks (constraint generation: its LMIs are
  // all inactive) has a flat barrier: with no cost it keeps its value;
  // with a cost it stays in and makes the stage fail (unbounded here).
  std::vector<char> in_block(static_cast<std::size_t>(rp.num_reduced), 0);
  for (int b : blocks) {
    for (int j : rp.blocks[static_cast<std::size_t>(b)].vars) in_block[static_cast<std::size_t>(j)] = 1;
  }
  for (int j : vars) {
    if (in_block[static_cast<std::size_t>(j)] || rp.cost(j) != 0.0) shape->vars.push_back(j);
  }
  shape->cost.resize(static_cast<Eigen::Index>(shape->vars.size()));
  for (std::size_t i = 0; i < shape->vars.size(); ++i) {
    shape->cost(static_cast<Eigen::Index>(i)) = rp.cost(shape->vars[i]);
  }
  // mu0 < 0: the most centred mu at z1 (MostCentredMu), this as fallback.
  const double mu0 = -(1.0 + std::abs(obj0)) / std::max(1.0, total);
  // The start is the trail's first point (mu 0: not centred): the next
  // round can start from it when the added LMIs hold there but at no
  // centred point (common n = 2, N = 100).
  if (trail != nullptr) trail->assign(1, TrailPoint{0.0, z1});
  // Without the box an unbounded direction makes a stage run on without
  // converging (rate n = 8, N = 1000: the whole 2000-iteration budget went
  // into it); stages take 4-20 iterations, so 150 bounds that attempt.
  PathEnd end = BarrierPath(*shape, StartPoint(*shape, z1, 0.0), mu0, 2e19, ctx, 150, trail, &z1);
  if (end.status != Ipopt::Solve_Succeeded && !(end.accepted && end.last.deadline_hit) &&
      ctx.iterations < ctx.options->max_iterations) {
    // Without a box a direction of zero cost along which the blocks grow
    // leaves a barrier subproblem without a centre (constraint generation
    // on the rate grid, N = 1000: the first active set left P unbounded,
    // Restoration_Failed at |x| ~ 1e25), and an unbounded objective
    // diverges. Again with the box |z_j| <= variable_bound in the barrier.
    // Not always: with the box the path tends to the analytic centre of an
    // unbounded optimal face within the box, |z| ~ bound / 2, which on
    // constraint-generation subsets violates many inactive LMIs (rate
    // n = 16, N = 100: 69 instead of 33 LMIs active, 42 s instead of 7 s).
    ctx.log += "phase 2 without a box: " + std::string(IpoptStatusText(end.status)) +
               "; again with the box; ";
    shape->box = o_.variable_bound;
    if (trail != nullptr) trail->assign(1, TrailPoint{0.0, z1});
    end = BarrierPath(*shape, StartPoint(*shape, z1, 0.0), mu0, 2e19, ctx,
                      std::numeric_limits<int>::max(), trail, &z1);
  }
  return end;
}

SubResult Phases::Phase2(const std::vector<int>& vars, const std::vector<int>& blocks,
                         const Eigen::VectorXd& z1, SolveContext& ctx,
                         std::vector<TrailPoint>* trail) const {
  const ReducedProblem& rp = *ctx.reduced;
  NlpResult r;
  int status = Ipopt::Internal_Error;
  if (e_.formulation == IpoptFormulation::kPivots) {
    NlpSetup s;
    s.reduced = &rp;
    s.vars = vars;
    s.blocks = blocks;
    s.z_start = z1;
    const CallOutcome c = RunIpopt(s, ctx.options->tolerance, ctx);
    r = c.result;
    status = c.app_status;
  } else {
    PathShape shape;
    const PathEnd end = Phase2Path(vars, blocks, z1, ctx, trail, &shape);
    status = end.status;
    if (end.accepted) PathResultInto(shape, end, z1, &r);
  }
  SubResult sub;
  sub.z = r.have_final ? r.z : z1;
  sub.duals = r.duals;
  sub.status = r.deadline_hit ? SolverStatus::kTimeLimit : MapIpoptStatus(status);
  double obj = 0.0;
  for (int j : vars) obj += rp.cost(j) * sub.z(j);
  sub.objective = obj;
  ctx.log += std::string("phase 2: ") + IpoptStatusText(status) + "; ";
  return sub;
}

}  // namespace lpv::ipopt_internal
