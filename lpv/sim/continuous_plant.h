// Continuous-time nonlinear plants for sampled-data simulation:
//   x'(t) = f(t, x(t), u, p)
// with n states x, m control inputs u and q exogenous parameters p (for
// example the raw scheduling variable that drives the plant's coefficients).
// Over one control interval both u and p are held constant (zero-order hold).
#ifndef LPV_SIM_CONTINUOUS_PLANT_H_
#define LPV_SIM_CONTINUOUS_PLANT_H_

#include <cstddef>

#include "lpv/model/signal.h"

namespace lpv {

/// A continuous nonlinear plant x' = f(t, x, u, p). Implementations are
/// immutable after construction (Derivative is const) so one plant may be
/// shared by several integrators.
class ContinuousPlant {
 public:
  virtual ~ContinuousPlant() = default;

  /// The n state signals, in the order of x (names and units).
  virtual const SignalList& states() const = 0;
  /// The m control inputs, in the order of u.
  virtual const SignalList& inputs() const = 0;
  /// The q exogenous parameters, in the order of p (may be empty).
  virtual const SignalList& parameters() const = 0;

  std::size_t n_states() const { return states().size(); }
  std::size_t n_inputs() const { return inputs().size(); }
  std::size_t n_parameters() const { return parameters().size(); }

  /// Writes f(t, x, u, p) to xdot (n values, units of x per second). t in
  /// seconds; x: n values; u: m values; p: q values (may be null when q = 0).
  /// xdot must not alias x. Must not throw or allocate (called from the
  /// integrators' stepping path); a non-finite result is reported by the
  /// integrator as a status.
  virtual void Derivative(double t, const double* x, const double* u, const double* p,
                          double* xdot) const noexcept = 0;

  /// Optional analytic Jacobian of f with respect to x at (t, x, u, p):
  /// writes jacobian[i + j n] = d f_i / d x_j (n x n, column-major, the
  /// layout of an Eigen::MatrixXd and of a SUNDIALS dense matrix) and returns
  /// true. The default returns false without writing, meaning "not
  /// provided": implicit integrators (CVODE) then form the Jacobian by finite
  /// differences of Derivative. Arguments as for Derivative; must not throw
  /// or allocate; a non-finite entry is reported by the integrator as a
  /// failure of the step (recoverable) rather than used.
  virtual bool Jacobian(double /*t*/, const double* /*x*/, const double* /*u*/,
                        const double* /*p*/, double* /*jacobian*/) const noexcept {
    return false;
  }
};

}  // namespace lpv

#endif  // LPV_SIM_CONTINUOUS_PLANT_H_
