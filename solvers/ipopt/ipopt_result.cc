// From the rounds' outcome to the LmiSolution (ipopt_result.h).
#include "solvers/ipopt/ipopt_result.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "lpv/core/error.h"
#include "lpv/lmi/certificate_polish.h"
#include "lpv/lmi/verdict.h"
#include "solvers/ipopt/interior_step.h"

namespace lpv::ipopt_internal {
namespace {

/// Some |z_j| at half the variable box or beyond: the barrier optimum is
/// taken to lie at the box (objective unbounded below).
bool AtBox(const IpoptBackendOptions& o, const Eigen::VectorXd& z) {
  return z.size() > 0 && z.cwiseAbs().maxCoeff() >= 0.5 * o.variable_bound;
}

/// The phase-1 multipliers satisfy the dual equations to the rounding of
/// the last iterate; corrected within their range they do to the rounding
/// of the inner products (lpv/lmi/certificate_polish.h).
void PolishInto(const LmiProblem& problem, LmiSolution* sol, SolveContext& ctx) {
  CertificatePolishReport polish;
  sol->lmi_duals = PolishCertificate(problem, sol->lmi_duals, VerdictOptions(), &polish);
  if (polish.applied) {
    ctx.log += "certificate polished (certified radius " + FormatNumber(polish.radius_before) +
               " -> " + FormatNumber(polish.radius_after) + "); ";
  } else if (polish.attempted) {
    ctx.log += "certificate not polished: " + polish.note + "; ";
  }
}

}  // namespace

void StepIntoInterior(const IpoptBackendOptions& o, const IpoptExperimentOptions& e,
                      bool has_cost, const SeparationOracle* oracle, RoundsResult* rounds,
                      SolveContext& ctx) {
  SubResult& sub = rounds->sub;
  if (!e.interior_step || !has_cost || sub.status != SolverStatus::kSolved ||
      rounds->trail.empty() || AtBox(o, sub.z)) {
    return;
  }
  const ReducedProblem& rp = *ctx.reduced;
  const double budget =
      0.1 * ctx.options->tolerance * (1.0 + std::abs(rp.cost.dot(sub.z) + rp.cost_offset));
  const InteriorStep step = StepInside(rp, sub.z, rounds->trail.front().z, budget);
  const bool keep = step.taken && !AtBox(o, step.z) &&
                    (oracle == nullptr || oracle->Violated(step.z).empty());
  ctx.log += std::string("interior step ") + (keep ? "" : "not taken ") + "(theta " +
             FormatNumber(step.theta) + ", least scaled slack " + FormatNumber(step.slack_before) +
             " -> " + FormatNumber(step.slack_after) + "); ";
  if (keep) sub.z = step.z;
}

LmiSolution AssembleSolution(const LmiProblem& problem, const IpoptBackendOptions& o,
                             const IpoptExperimentOptions& e, const SubResult& sub,
                             const SolveFacts& facts, SolveContext& ctx) {
  const ReducedProblem& rp = *ctx.reduced;
  LmiSolution sol;
  sol.x = rp.Expand(sub.z);
  sol.lmi_duals = sub.duals;
  if (sol.lmi_duals.size() != problem.lmis().size()) sol.lmi_duals.clear();
  if (sub.status == SolverStatus::kPrimalInfeasible && !sol.lmi_duals.empty() &&
      std::all_of(sol.lmi_duals.begin(), sol.lmi_duals.end(),
                  [](const Eigen::MatrixXd& Z) { return Z.allFinite(); })) {
    PolishInto(problem, &sol, ctx);
  }
  if (!sol.lmi_duals.empty()) sol.equality_duals = rp.EqualityDuals(problem, sol.lmi_duals);
  if (facts.oracle != nullptr) sol.active_lmis = facts.oracle->active();
  sol.primal_objective = problem.objective().dot(sol.x) + problem.objective_constant();
  if (!sol.lmi_duals.empty() && sub.status == SolverStatus::kSolved && facts.has_cost) {
    // Dual value of min c'z s.t. G_b(z) >= 0: offset - sum_b <Z_b, G_b0>.
    double d = rp.cost_offset;
    for (std::size_t b = 0; b < rp.blocks.size(); ++b) {
      d -= rp.blocks[b].constant.cwiseProduct(sol.lmi_duals[b]).sum();
    }
    sol.dual_objective = d;
  }
  sol.status = sub.status;
  if (sol.status == SolverStatus::kSolved && facts.has_cost &&
      e.formulation == IpoptFormulation::kBarrier && AtBox(o, sub.z)) {
    // The objective kept decreasing up to the variable box.
    sol.status = SolverStatus::kDualInfeasible;
    ctx.log += "the optimum lies at the variable bound (objective unbounded below); ";
  }
  if (sol.status == SolverStatus::kSolved && facts.free_direction_with_cost) {
    sol.status = SolverStatus::kDualInfeasible;
    ctx.log += "a scalar with nonzero cost appears in no LMI (objective unbounded); ";
  }
  sol.iterations = ctx.iterations;
  sol.subproblems = ctx.calls;
  if (ctx.dense_calls > 0) {
    ctx.log += "dense LDL' in " + std::to_string(ctx.dense_calls) + " of " +
               std::to_string(ctx.calls) + " Ipopt calls (" +
               std::to_string(ctx.dense_factorizations) + " factorisations); ";
  }
  sol.raw_status = ctx.log;
  return sol;
}

}  // namespace lpv::ipopt_internal
