#include "lpv/lmi/lmi_solver.h"

#include <string>

#include "lpv/core/error.h"

namespace lpv {

const char* SolverStatusName(SolverStatus status) {
  switch (status) {
    case SolverStatus::kNotSet:
      return "not_set";
    case SolverStatus::kSolved:
      return "solved";
    case SolverStatus::kPrimalInfeasible:
      return "primal_infeasible";
    case SolverStatus::kDualInfeasible:
      return "dual_infeasible";
    case SolverStatus::kIterationLimit:
      return "iteration_limit";
    case SolverStatus::kTimeLimit:
      return "time_limit";
    case SolverStatus::kNumericalFailure:
      return "numerical_failure";
    case SolverStatus::kInvalidProblem:
      return "invalid_problem";
    case SolverStatus::kNotAvailable:
      return "not_available";
  }
  return "unknown";
}

void CheckSolveOptions(const LmiSolveOptions& options, const std::string& source) {
  if (options.max_iterations <= 0) {
    ThrowInputError(source, "max_iterations", "must be positive",
                    std::to_string(options.max_iterations));
  }
  if (!(options.time_limit_seconds > 0.0)) {
    ThrowInputError(source, "time_limit_seconds", "must be positive",
                    FormatNumber(options.time_limit_seconds));
  }
  if (!(options.tolerance > 0.0 && options.tolerance < 1.0)) {
    ThrowInputError(source, "tolerance", "must be in (0, 1)", FormatNumber(options.tolerance));
  }
}

LmiSolution LmiSolver::SolveSeparated(const LmiProblem& problem, const LmiSolveOptions& options,
                                      SeparationOracle& /*oracle*/) {
  return Solve(problem, options);
}

}  // namespace lpv
