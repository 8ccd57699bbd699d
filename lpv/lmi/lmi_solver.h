// The solver interface for LMI problems and the result it returns.
//
// A backend (solvers/<name>/) turns an LmiProblem into its own form (an NLP
// for Ipopt, an SDP for CSDP/SDPA) and returns an LmiSolution: the solver's
// status and raw details. A solver's status is never a verdict: verdicts come
// from the independent checks of the analysis layer (docs/design.md).
#ifndef LPV_LMI_LMI_SOLVER_H_
#define LPV_LMI_LMI_SOLVER_H_

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lpv/lmi/lmi_problem.h"

namespace lpv {

struct LmiSolution;
class SeparationOracle;  // lpv/lmi/constraint_generation.h

/// What the solver reports (not a verdict).
enum class SolverStatus {
  kNotSet = 0,          ///< no solve has run
  kSolved,              ///< converged to an optimum within tolerance
  kPrimalInfeasible,    ///< the solver reports the LMI set empty
  kDualInfeasible,      ///< the solver reports the objective unbounded below
  kIterationLimit,
  kTimeLimit,
  kNumericalFailure,    ///< lost accuracy, or NaN/inf in an evaluation
  kInvalidProblem,      ///< the backend cannot take this problem
  kNotAvailable,        ///< the backend is not built into this library
};

/// Short lower_snake name of a status ("solved", "primal_infeasible", ...).
const char* SolverStatusName(SolverStatus status);

struct LmiSolveOptions;
/// Throws InputError (source `source`) unless max_iterations > 0,
/// time_limit_seconds > 0 (+inf allowed) and tolerance is in (0, 1).
void CheckSolveOptions(const LmiSolveOptions& options, const std::string& source);

struct LmiSolveOptions {
  /// Iterations over the whole solve: the Ipopt backend counts every
  /// subproblem (phases, barrier steps, constraint-generation rounds; n = 12
  /// with 100 sampled LMIs took 422), CSDP its interior-point iterations.
  int max_iterations = 2000;
  double time_limit_seconds = std::numeric_limits<double>::infinity();
  double tolerance = 1e-8;  ///< relative optimality / feasibility tolerance
  bool verbose = false;     ///< solver's own log on stdout
  /// Optional starting point (same problem structure): x and duals.
  const LmiSolution* warm_start = nullptr;
};

struct LmiSolution {
  SolverStatus status = SolverStatus::kNotSet;
  Eigen::VectorXd x;  ///< decision scalars (num_scalars())
  /// Dual matrices Z_i >= 0, one per LMI constraint (same order as
  /// problem.lmis()), when the backend provides them; empty otherwise.
  std::vector<Eigen::MatrixXd> lmi_duals;
  /// Multipliers of the equality constraints (one per scalar equation, in the
  /// order of LmiProblem::EqualityRows()), when provided.
  Eigen::VectorXd equality_duals;
  double primal_objective = std::numeric_limits<double>::quiet_NaN();
  double dual_objective = std::numeric_limits<double>::quiet_NaN();
  /// Indices (into problem.lmis()) of the LMIs the solver handled
  /// explicitly when it used constraint generation; empty when it handled
  /// all of them. A warm start passes them on as the first active set.
  std::vector<int> active_lmis;
  int iterations = 0;         ///< solver iterations (summed over subproblems)
  int subproblems = 0;        ///< solver calls (phases, constraint-generation rounds)
  double seconds = 0.0;       ///< wall time of the solve
  std::string solver;         ///< backend name
  std::string raw_status;     ///< the backend's own status text/code
};

class LmiSolver {
 public:
  virtual ~LmiSolver() = default;
  virtual std::string name() const = 0;
  /// False when the backend was not compiled in; Solve then returns kNotAvailable.
  virtual bool available() const = 0;
  /// Solves `problem`. Never throws for numerical outcomes (statuses); throws
  /// InputError for options that are invalid (negative limits, NaN tolerance).
  virtual LmiSolution Solve(const LmiProblem& problem, const LmiSolveOptions& options) = 0;

  /// Constraint generation inside the solver's own path (optional; see
  /// lpv/lmi/constraint_generation.h): true when SolveSeparated is this
  /// solver's own. The constraint-generation layer then hands it its oracle
  /// instead of solving subproblems one after the other.
  virtual bool separates_in_path() const { return false; }
  /// Solves `problem` with its sampled LMIs handled through `oracle`: the
  /// solver calls oracle.Start with its reduced problem, solves on
  /// oracle.active(), checks oracle.Violated and adds through oracle.Add
  /// until nothing is violated, and returns the active set in active_lmis.
  /// The default (a solver without it) is Solve(problem, options).
  virtual LmiSolution SolveSeparated(const LmiProblem& problem, const LmiSolveOptions& options,
                                     SeparationOracle& oracle);
};

}  // namespace lpv

#endif  // LPV_LMI_LMI_SOLVER_H_
