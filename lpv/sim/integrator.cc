#include "lpv/sim/integrator.h"

namespace lpv {

const char* ToString(IntegrationStatus status) noexcept {
  switch (status) {
    case IntegrationStatus::kSuccess:
      return "success";
    case IntegrationStatus::kNotInitialized:
      return "not_initialized";
    case IntegrationStatus::kInvalidInterval:
      return "invalid_interval";
    case IntegrationStatus::kNonFiniteState:
      return "non_finite_state";
    case IntegrationStatus::kTooMuchWork:
      return "too_much_work";
    case IntegrationStatus::kTooMuchAccuracy:
      return "too_much_accuracy";
    case IntegrationStatus::kErrorTestFailure:
      return "error_test_failure";
    case IntegrationStatus::kConvergenceFailure:
      return "convergence_failure";
    case IntegrationStatus::kLinearSolverFailure:
      return "linear_solver_failure";
    case IntegrationStatus::kRhsFailure:
      return "rhs_failure";
    case IntegrationStatus::kSolverFailure:
      return "solver_failure";
  }
  return "unknown";
}

}  // namespace lpv
