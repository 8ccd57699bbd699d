// Factory for the CVODE integrator (SUNDIALS; the adapter lives in
// solvers/cvode/ so that no SUNDIALS header appears in an lpv/ header).
#ifndef LPV_SIM_CVODE_FACTORY_H_
#define LPV_SIM_CVODE_FACTORY_H_

#include <memory>
#include <string>

#include "lpv/sim/integrator.h"

namespace lpv {

/// Options of the CVODE integrator: BDF with Newton iteration and a dense
/// direct linear solver. The Newton matrix uses the plant's analytic
/// ContinuousPlant::Jacobian when it provides one, otherwise forward
/// differences of Derivative (CVODE's increment rule) computed in buffers
/// allocated by Initialize. The local error test
/// is |e_i| <= rtol |x_i| + atol (weighted RMS norm <= 1).
struct CvodeOptions {
  double rtol = 1e-8;       ///< Relative tolerance, > 0 and < 1.
  double atol = 1e-10;      ///< Absolute tolerance [units of x], > 0.
  long max_steps = 100000;  ///< Internal steps allowed per control interval, >= 1.
  int max_order = 5;        ///< BDF order limit, 1..5.
  double max_step = 0.0;    ///< Largest internal step [s]; 0 = unlimited.
  /// True when usable; otherwise writes the reason (naming the field and the
  /// value) to *error when error != nullptr.
  bool IsValid(std::string* error) const;
};

/// Creates a CVODE integrator. Per control interval [t0, t0 + h] it sets the held
/// input, re-initialises CVODE at t0 with the current state (CVodeReInit),
/// sets the stop time t0 + h (one-shot in SUNDIALS 6.4.1, so every interval) and
/// integrates in CV_NORMAL mode to it. The CVODE memory, vectors, matrix and
/// linear solver are created in Initialize and reused for every interval.
/// Throws InputError when !options.IsValid().
std::unique_ptr<Integrator> MakeCvodeIntegrator(const CvodeOptions& options = {});

}  // namespace lpv

#endif  // LPV_SIM_CVODE_FACTORY_H_
