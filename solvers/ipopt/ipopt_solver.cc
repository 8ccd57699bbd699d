// The Ipopt backend of LmiSolver (lpv/lmi/ipopt_solver.h): option checks,
// the reduced problem and its NLP variables, and the solve's outline. The
// parts: ipopt_call (one Ipopt call, the lock, the clocks), barrier_path
// (the barrier path), phase1 / phase2 (phases.h), ipopt_rounds (every LMI or
// constraint generation's rounds in the path), ipopt_result (the step into
// the interior and the LmiSolution). docs/ipopt_backend.md has what was
// measured.
#include "lpv/lmi/ipopt_solver.h"

#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "lpv/core/error.h"
#include "lpv/lmi/constraint_generation.h"
#include "lpv/lmi/reduced_problem.h"
#include "solvers/ipopt/ipopt_call.h"
#include "solvers/ipopt/ipopt_options.h"
#include "solvers/ipopt/ipopt_result.h"
#include "solvers/ipopt/ipopt_rounds.h"
#include "solvers/ipopt/phases.h"

namespace lpv {
namespace ipopt_internal {
namespace {

constexpr const char* kSource = "ipopt solver options";

/// The NLP variables of a reduced problem: the reduced scalars that appear
/// in some block. A scalar in no block with a nonzero cost makes the
/// objective unbounded.
struct NlpVariables {
  std::vector<int> vars;
  bool free_direction_with_cost = false;
  bool has_cost = false;  ///< some NLP variable has a nonzero cost
};

NlpVariables FindNlpVariables(const ReducedProblem& rp) {
  NlpVariables v;
  const double c_scale = std::max(1.0, rp.cost.size() > 0 ? rp.cost.cwiseAbs().maxCoeff() : 0.0);
  for (int j = 0; j < rp.num_reduced; ++j) {
    if (rp.used[static_cast<std::size_t>(j)]) {
      v.vars.push_back(j);
    } else if (std::abs(rp.cost(j)) > 1e-12 * c_scale) {
      v.free_direction_with_cost = true;
    }
  }
  for (int j : v.vars) v.has_cost = v.has_cost || rp.cost(j) != 0.0;
  return v;
}

/// Phase 1's start: 0, or the warm start's x in reduced coordinates.
Eigen::VectorXd StartingPoint(const ReducedProblem& rp, const LmiSolveOptions& options) {
  if (options.warm_start == nullptr) return Eigen::VectorXd::Zero(rp.num_reduced);
  const Eigen::VectorXd dx = options.warm_start->x - rp.x0;
  Eigen::VectorXd z0 = rp.T.size() == 0 ? dx : Eigen::VectorXd(rp.T.transpose() * dx);
  if (!z0.allFinite()) {
    ThrowInputError(kSource, "warm_start.x", "has a NaN or infinite entry");
  }
  return z0;
}

class IpoptSolver final : public LmiSolver {
 public:
  IpoptSolver(const IpoptBackendOptions& o, const IpoptExperimentOptions& e) : o_(o), e_(e) {}
  std::string name() const override {
    return std::string("ipopt-") + IpoptFormulationName(e_.formulation);
  }
  bool available() const override { return true; }
  LmiSolution Solve(const LmiProblem& problem, const LmiSolveOptions& options) override {
    return SolveWith(problem, options, nullptr);
  }
  bool separates_in_path() const override { return true; }
  LmiSolution SolveSeparated(const LmiProblem& problem, const LmiSolveOptions& options,
                             SeparationOracle& oracle) override {
    return SolveWith(problem, options, &oracle);
  }

 private:
  /// Solve, with constraint generation's rounds when `oracle` is set.
  LmiSolution SolveWith(const LmiProblem& problem, const LmiSolveOptions& options,
                        SeparationOracle* oracle) const;

  IpoptBackendOptions o_;
  IpoptExperimentOptions e_;
};

LmiSolution IpoptSolver::SolveWith(const LmiProblem& problem, const LmiSolveOptions& options,
                                   SeparationOracle* oracle) const {
  CheckIpoptOptions(o_, e_, options);
  const Clock::time_point start = Clock::now();
  const auto elapsed = [&start] {
    return std::chrono::duration<double>(Clock::now() - start).count();
  };
  LmiSolution sol;
  sol.solver = name();
  const int nx = problem.num_scalars();
  sol.x = Eigen::VectorXd::Zero(nx);
  if (problem.lmis().empty() || nx == 0) {
    sol.status = SolverStatus::kInvalidProblem;
    sol.raw_status = "ipopt backend needs at least one LMI and one decision scalar";
    sol.seconds = elapsed();
    return sol;
  }
  if (options.warm_start != nullptr && options.warm_start->x.size() != nx) {
    ThrowInputError(kSource, "warm_start.x",
                    "has the wrong size (expected " + std::to_string(nx) + ")",
                    std::to_string(options.warm_start->x.size()));
  }

  std::lock_guard<std::mutex> lock(IpoptMutex());
  const ReducedProblem rp = ReduceProblem(problem);
  if (!rp.equalities_consistent) {
    sol.status = SolverStatus::kPrimalInfeasible;
    sol.x = rp.x0;
    sol.raw_status = "equality constraints inconsistent (least-squares residual " +
                     FormatNumber(rp.equality_residual) + "); Ipopt not called";
    sol.seconds = elapsed();
    return sol;
  }
  SolveContext ctx;
  ctx.reduced = &rp;
  ctx.options = &options;
  ctx.linear_solver = o_.linear_solver;
  if (std::isfinite(options.time_limit_seconds)) {
    ctx.deadline = start + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(options.time_limit_seconds));
  }
  const NlpVariables nv = FindNlpVariables(rp);
  const Eigen::VectorXd z0 = StartingPoint(rp, options);
  if (oracle != nullptr) oracle->Start(rp, options);

  RoundsResult rounds =
      SolveRounds(Phases(o_, e_), e_, nv.vars, nv.has_cost, z0, oracle, ctx);
  StepIntoInterior(o_, e_, nv.has_cost, oracle, &rounds, ctx);
  SolveFacts facts;
  facts.has_cost = nv.has_cost;
  facts.free_direction_with_cost = nv.free_direction_with_cost;
  facts.oracle = oracle;
  LmiSolution out = AssembleSolution(problem, o_, e_, rounds.sub, facts, ctx);
  out.solver = sol.solver;
  out.seconds = elapsed();
  return out;
}

}  // namespace

const char* IpoptFormulationName(IpoptFormulation f) {
  return f == IpoptFormulation::kPivots ? "pivots" : "barrier";
}

void CheckIpoptOptions(const IpoptBackendOptions& o, const IpoptExperimentOptions& e,
                       const LmiSolveOptions& options) {
  if (!(o.variable_bound > 0.0) || !std::isfinite(o.variable_bound)) {
    ThrowInputError(kSource, "variable_bound", "must be finite and positive",
                    FormatNumber(o.variable_bound));
  }
  if (!(e.early_gap >= 0.0) || !std::isfinite(e.early_gap)) {
    ThrowInputError(kSource, "early_gap", "must be finite and >= 0", FormatNumber(e.early_gap));
  }
  CheckSolveOptions(options, kSource);
}

std::unique_ptr<LmiSolver> MakeIpoptBackend(const IpoptBackendOptions& o,
                                            const IpoptExperimentOptions& e) {
  return std::make_unique<IpoptSolver>(o, e);
}

std::unique_ptr<LmiSolver> MakeIpoptSolverWith(const IpoptBackendOptions& o,
                                               const IpoptExperimentOptions& e) {
  return MakeConstraintGenerationSolver(MakeIpoptBackend(o, e), o.constraint_generation);
}

}  // namespace ipopt_internal

const char* IpoptLinearSolverName(IpoptLinearSolver s) {
  switch (s) {
    case IpoptLinearSolver::kDense:
      return "dense";
    case IpoptLinearSolver::kMumps:
      return "mumps";
    case IpoptLinearSolver::kAuto:
      break;
  }
  return "auto";
}

std::unique_ptr<LmiSolver> MakeIpoptSolver(const IpoptBackendOptions& options) {
  return ipopt_internal::MakeIpoptSolverWith(options, ipopt_internal::IpoptExperimentOptions());
}

}  // namespace lpv
