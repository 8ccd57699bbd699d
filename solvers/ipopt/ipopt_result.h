// From the last round's outcome to the LmiSolution of an Ipopt LMI solve:
// the step into the interior, the certificate's polish, the duals in problem
// order, objectives and the statuses the verdict layer reads. Internal to
// solvers/ipopt.
#ifndef LPV_SOLVERS_IPOPT_IPOPT_RESULT_H_
#define LPV_SOLVERS_IPOPT_IPOPT_RESULT_H_

#include <vector>

#include <Eigen/Core>

#include "lpv/lmi/constraint_generation.h"
#include "lpv/lmi/lmi_problem.h"
#include "lpv/lmi/lmi_solver.h"
#include "solvers/ipopt/ipopt_call.h"
#include "solvers/ipopt/ipopt_options.h"
#include "solvers/ipopt/ipopt_rounds.h"

namespace lpv::ipopt_internal {

/// Into the interior by a tenth of the solve tolerance in the objective
/// (interior_step.h): LMIs binding with large multipliers end the path
/// inside by less than the verdict's rounding allowance. Towards the last
/// path's start, inside every LMI of that path (the barrier formulation's
/// trail; the pivots formulation keeps none). Not from an optimum at the
/// variable box (reported as unbounded below), not to a point at it, and
/// not when an LMI left out by constraint generation (`oracle`) would
/// become violated there (the least slack over all LMIs rises, but a
/// tolerated one below 0 could make another fall below its tolerance).
/// Moves rounds->sub.z when taken.
void StepIntoInterior(const IpoptBackendOptions& o, const IpoptExperimentOptions& e,
                      bool has_cost, const SeparationOracle* oracle, RoundsResult* rounds,
                      SolveContext& ctx);

/// What the solve found besides the rounds' outcome.
struct SolveFacts {
  bool has_cost = false;
  /// A scalar with a nonzero cost in no LMI: the objective is unbounded.
  bool free_direction_with_cost = false;
  /// The active set when constraint generation ran (null otherwise).
  const SeparationOracle* oracle = nullptr;
};

/// The LmiSolution of `sub` on `problem` (reduced as ctx.reduced); the
/// iterations, calls and log from ctx. Not the time (the caller's).
LmiSolution AssembleSolution(const LmiProblem& problem, const IpoptBackendOptions& o,
                             const IpoptExperimentOptions& e, const SubResult& sub,
                             const SolveFacts& facts, SolveContext& ctx);

}  // namespace lpv::ipopt_internal

#endif  // LPV_SOLVERS_IPOPT_IPOPT_RESULT_H_
