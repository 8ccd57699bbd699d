// The blocks an Ipopt LMI solve runs on: every LMI at once, or constraint
// generation's rounds (lpv/lmi/constraint_generation.h) inside the barrier
// path, where the layer's oracle is asked at every round's optimum and at
// centred points of small gap (IpoptExperimentOptions::early_gap), and a
// round after the first starts phase 2 on the previous round's path
// (IpoptExperimentOptions::reuse_path). Internal to solvers/ipopt.
#ifndef LPV_SOLVERS_IPOPT_IPOPT_ROUNDS_H_
#define LPV_SOLVERS_IPOPT_IPOPT_ROUNDS_H_

#include <vector>

#include <Eigen/Core>

#include "lpv/lmi/constraint_generation.h"
#include "solvers/ipopt/barrier_path.h"
#include "solvers/ipopt/ipopt_call.h"
#include "solvers/ipopt/ipopt_options.h"
#include "solvers/ipopt/phases.h"

namespace lpv::ipopt_internal {

/// The last round's outcome and the trail of its last phase-2 path.
struct RoundsResult {
  SubResult sub;
  std::vector<TrailPoint> trail;
};

/// Solves on every block of ctx.reduced when `oracle` is null, else on the
/// oracle's active set, round after round, until its check finds no
/// violated LMI at an optimum (or a round does not end in an optimum).
/// `vars`: the reduced scalars in some block; z0 the start of phase 1.
RoundsResult SolveRounds(const Phases& phases, const IpoptExperimentOptions& e,
                         const std::vector<int>& vars, bool has_cost, const Eigen::VectorXd& z0,
                         SeparationOracle* oracle, SolveContext& ctx);

}  // namespace lpv::ipopt_internal

#endif  // LPV_SOLVERS_IPOPT_IPOPT_ROUNDS_H_
