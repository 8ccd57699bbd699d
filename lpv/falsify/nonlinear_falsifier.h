// Falsification of a nonlinear scheduled loop (issue 5 item 1): x' = f(x,
// rho(t)) in deviation coordinates (f(0, rho) = 0 for every rho of the
// space, e.g. a plant with its scheduled state feedback and a zero
// reference), with rho(t) any admissible schedule.
//
// Method: the schedule search of falsifier.h on the loop's linearisation
// A(rho) = df/dx(0, rho) (which the caller supplies and which is checked
// against difference quotients of f), then the nonlinear loop itself
// simulated with CVODE along the best schedule from x(0) = a v for each
// amplitude a of the options (v the dominant Floquet direction of the
// linearisation), over the same horizon. Growth of the nonlinear loop,
// ln(|x(T)| / |x(0)|) / T over whole periods, is measured, not inferred:
// at small amplitudes it tends to the Floquet growth rate; at large ones the
// nonlinearity (saturation, stiffening or softening terms) decides. A run
// counts as a counterexample when its growth exceeds the tolerance and the
// simulation succeeded, or when it diverged (the integration failed after
// |x| passed 1e3 |x(0)|, as in a finite-time blow-up). The integrator's
// absolute tolerance is the options' times the amplitude.
//
// Then, with refine_evaluations > 0, the schedule is optimised on the
// nonlinear loop itself, per amplitude: Nelder-Mead over the waypoints and
// dwells (schedule_parametrisation.h; the same number of waypoints, the
// same horizon, periods at most half of it), starting from the
// linearisation's schedule, maximising the nonlinear growth from that
// amplitude measured by CVODE (periods between 1e-4 and 1/2 of the
// horizon; one waypoint: a frozen schedule). A schedule that makes the loop diverge ends
// the search for that amplitude. The run keeps the better of the two
// schedules, so refining never lowers a growth; at large amplitudes, where
// the nonlinearity decides, the linearisation's worst schedule need not be
// the nonlinear loop's.
#ifndef LPV_FALSIFY_NONLINEAR_FALSIFIER_H_
#define LPV_FALSIFY_NONLINEAR_FALSIFIER_H_

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "lpv/analysis/matrix_function.h"
#include "lpv/falsify/falsifier.h"
#include "lpv/falsify/schedule.h"

namespace lpv {

/// A scheduled closed loop x' = f(x, rho) with f(0, rho) = 0.
struct NonlinearLoop {
  std::size_t states = 0;
  /// Writes f(x, rho) to xdot (states values); x and xdot do not alias;
  /// must not throw. rho has the space's dims() entries.
  std::function<void(const Eigen::VectorXd& rho, const double* x, double* xdot)> rhs;
  /// df/dx(0, rho): states x states over the space's coordinates.
  MatrixFunctionPtr linearisation;
};

/// Options of FalsifyNonlinear (defaults here only).
struct NonlinearFalsifyOptions {
  /// The schedule search on the linearisation (rate override, horizon,
  /// waypoints, starts, seed, CVODE tolerances, growth tolerance).
  FalsifyOptions search;
  /// |x(0)| of the nonlinear runs, each > 0 and finite, 1 to 16 of them.
  std::vector<double> amplitudes{1e-3, 1e-1, 1.0, 10.0};
  /// Nonlinear simulations per amplitude for optimising the schedule on the
  /// nonlinear loop (0..100000; 0: the linearisation's schedule only).
  int refine_evaluations = 0;
  /// Throws InputError for values outside the documented ranges.
  void Check() const;
};

/// One nonlinear run along the schedule.
struct NonlinearRun {
  double amplitude = 0.0;
  /// ln(|x(T)| / |x(0)|) / T over whole periods [1/s] (+inf when the state
  /// left every bound before T).
  double growth_rate = std::numeric_limits<double>::quiet_NaN();
  double final_norm = std::numeric_limits<double>::quiet_NaN();
  double duration = 0.0;  ///< T [s]
  bool diverged = false;  ///< the integration failed after |x| passed 1e3 |x(0)|
  bool ok = false;        ///< simulated to T (or diverged)
  std::string message;    ///< integrator message when not ok
  /// The schedule of this run: the linearisation's, or the refined one when
  /// refining found a larger growth.
  PeriodicSchedule schedule;
  /// The growth along the linearisation's schedule (= growth_rate unless
  /// refined).
  double linearised_schedule_growth = std::numeric_limits<double>::quiet_NaN();
  bool refined = false;   ///< the refined schedule grows faster and is kept
  int evaluations = 0;    ///< nonlinear simulations of the refinement
};

struct NonlinearFalsifyReport {
  FalsifyReport linearised;  ///< the search on A(rho) (schedule, Floquet growth)
  std::vector<NonlinearRun> runs;
  bool found = false;  ///< some run grows (see the file comment)
  /// The largest growth over the runs, and its amplitude.
  double growth_rate = -std::numeric_limits<double>::infinity();
  double amplitude = std::numeric_limits<double>::quiet_NaN();
  /// [t, |x|, x...] of the run with the largest growth.
  Eigen::MatrixXd states;
  /// That run's schedule, and its corners [t, rho...] over the horizon.
  PeriodicSchedule schedule;
  Eigen::MatrixXd trajectory;
  /// Largest relative difference between the supplied linearisation and
  /// difference quotients of f at x = 0 (at the schedule's waypoints).
  double linearisation_error = 0.0;
  double seconds = 0.0;
  std::string summary;
};

/// Falsifies `loop` over `space`. Throws InputError for an empty loop, a
/// linearisation of the wrong size or over other coordinates, f(0, rho) != 0
/// or a linearisation that differs from df/dx(0, rho) by more than 1e-5
/// relative at a schedule waypoint, or invalid options.
NonlinearFalsifyReport FalsifyNonlinear(const NonlinearLoop& loop, const ScheduleSpace& space,
                                        const NonlinearFalsifyOptions& options);

}  // namespace lpv

#endif  // LPV_FALSIFY_NONLINEAR_FALSIFIER_H_
