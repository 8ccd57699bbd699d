// Integrators that advance a ContinuousPlant over one control interval with
// the input held (zero-order hold): given x(t0), u and p, compute x(t0 + h) of
//   x' = f(t, x, u, p),  t in [t0, t0 + h].
#ifndef LPV_SIM_INTEGRATOR_H_
#define LPV_SIM_INTEGRATOR_H_

#include <cstdint>

#include "lpv/sim/continuous_plant.h"

namespace lpv {

/// Outcome of one Integrator::Advance. Numerical failures are statuses, never
/// exceptions (docs/design.md).
enum class IntegrationStatus {
  kSuccess = 0,          ///< x(t0 + h) was reached.
  kNotInitialized,       ///< Advance before Initialize.
  kInvalidInterval,      ///< h <= 0 or a non-finite time.
  kNonFiniteState,       ///< the state or its derivative became NaN/inf.
  kTooMuchWork,          ///< the internal step budget was exhausted.
  kTooMuchAccuracy,      ///< the tolerances cannot be met in floating point.
  kErrorTestFailure,     ///< repeated local error test failures.
  kConvergenceFailure,   ///< repeated nonlinear (Newton) convergence failures.
  kLinearSolverFailure,  ///< the linear solver failed (e.g. singular matrix).
  kRhsFailure,           ///< the right-hand side reported a failure.
  kSolverFailure,        ///< any other solver failure (see last_solver_code()).
};

/// Short lower-case name of a status ("success", "too_much_work", ...).
const char* ToString(IntegrationStatus status) noexcept;

/// Cumulative work counters since Initialize.
struct IntegratorStats {
  std::uint64_t intervals = 0;        ///< successful Advance calls.
  std::uint64_t steps = 0;            ///< internal steps taken.
  std::uint64_t rhs_evaluations = 0;  ///< calls of ContinuousPlant::Derivative.
  /// Jacobian evaluations (analytic or by finite differences, whose
  /// Derivative calls are counted in rhs_evaluations); 0 for explicit methods.
  std::uint64_t jacobian_evaluations = 0;
  std::uint64_t failures = 0;         ///< Advance calls that did not succeed.
};

/// Advances a plant over control intervals with u and p held.
///
/// Life cycle: Initialize(plant) once (allocates every workspace; the plant
/// must outlive the integrator or the next Initialize), then any number of
/// Advance calls, which neither allocate nor throw.
class Integrator {
 public:
  virtual ~Integrator() = default;

  /// Short name for reports ("rk4", "cvode").
  virtual const char* name() const noexcept = 0;

  /// Binds the integrator to `plant` and sizes its workspaces; resets the
  /// statistics. May be called again (with the same or another plant).
  /// Throws InputError for a plant with no states.
  virtual void Initialize(const ContinuousPlant& plant) = 0;

  /// Integrates over one control interval [t0, t0 + h] (seconds, h > 0) with
  /// u (m values) and p (q values, may be null when q = 0) held. x (n values)
  /// holds x(t0) on entry and x(t0 + h) on success; on failure it holds the
  /// last state the integrator reached. The interval is given by its length
  /// so that a fixed-step method uses exactly h (not a rounded t1 - t0).
  /// noexcept; allocates nothing.
  virtual IntegrationStatus Advance(double t0, double h, const double* u, const double* p,
                                    double* x) noexcept = 0;

  /// Work counters since the last Initialize.
  virtual IntegratorStats stats() const noexcept = 0;

  /// Backend return code of the last failed Advance (0 when none or not
  /// applicable).
  virtual int last_solver_code() const noexcept { return 0; }
  /// Backend message of the last failure ("" when none or not applicable).
  virtual const char* last_solver_message() const noexcept { return ""; }
};

}  // namespace lpv

#endif  // LPV_SIM_INTEGRATOR_H_
