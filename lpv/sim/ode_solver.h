// Offline solution of a general ODE y' = f(t, y) with CVODE (BDF, Newton,
// dense direct linear solver), for analyses that are not the real-time loop:
// monodromy matrices and confirming simulations in falsification (issue 5).
// Unlike ContinuousPlant, f is a std::function that may allocate; it must
// not throw (an exception is caught at the C boundary and reported as a
// right-hand-side failure).
#ifndef LPV_SIM_ODE_SOLVER_H_
#define LPV_SIM_ODE_SOLVER_H_

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "lpv/sim/cvode_factory.h"
#include "lpv/sim/integrator.h"

namespace lpv {

/// y' = f(t, y) of `size` states.
struct OdeSystem {
  std::size_t size = 0;
  /// Writes f(t, y) to ydot (size values).
  std::function<void(double t, const double* y, double* ydot)> rhs;
  /// Optional df/dy at (t, y), column-major size x size; when empty, CVODE
  /// forms it by difference quotients.
  std::function<void(double t, const double* y, double* jacobian)> jacobian;
  /// Optional: called with k before the interval [times[k], times[k + 1]]
  /// is integrated, so that f can use the piece of a piecewise definition
  /// that the interval covers (CVODE evaluates f at the interval's ends,
  /// where a time-based lookup could pick the neighbouring piece).
  std::function<void(std::size_t interval)> begin_interval;
};

/// Outcome of SolveOde.
struct OdeResult {
  IntegrationStatus status = IntegrationStatus::kSuccess;
  /// y at each entry of `times` (states[0] = y0); on failure, the states
  /// reached before it.
  std::vector<Eigen::VectorXd> states;
  long steps = 0;       ///< internal steps taken in all
  std::string message;  ///< CVODE's message on failure

  /// Rows [t, |y|_2, y...] for the states reached, t from `times` (the
  /// times of the SolveOde call: at least states.size() entries).
  Eigen::MatrixXd Table(const std::vector<double>& times) const {
    const auto rows = static_cast<Eigen::Index>(states.size());
    const Eigen::Index n = rows > 0 ? states.front().size() : 0;
    Eigen::MatrixXd table(rows, n + 2);
    for (Eigen::Index k = 0; k < rows; ++k) {
      const Eigen::VectorXd& y = states[static_cast<std::size_t>(k)];
      table(k, 0) = times[static_cast<std::size_t>(k)];
      table(k, 1) = y.norm();
      table.row(k).tail(n) = y.transpose();
    }
    return table;
  }
};

/// Integrates from (times[0], y0) through every later entry of `times`
/// (strictly increasing), restarting the method at each one, so that f may
/// be non-smooth there (schedule corners). Throws InputError for an empty
/// system, y0 of the wrong size, fewer than one time, times that do not
/// increase, or invalid options; numerical failures are statuses.
OdeResult SolveOde(const OdeSystem& system, const Eigen::VectorXd& y0, const std::vector<double>& times,
                   const CvodeOptions& options = {});

}  // namespace lpv

#endif  // LPV_SIM_ODE_SOLVER_H_
