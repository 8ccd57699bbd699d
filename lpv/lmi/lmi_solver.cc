#include "lpv/lmi/lmi_solver.h"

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

}  // namespace lpv
