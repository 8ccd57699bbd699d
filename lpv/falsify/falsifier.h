// Falsification of stability claims for x' = A(rho(t)) x (issue 5 item 1):
// a search of the admissible schedules (inside the parameter set, rates
// within their bounds) for one along which the loop grows.
//
// Method: closed periodic schedules through K = 1..max_waypoints waypoints
// at the largest admissible speed, with dwell times (schedule.h; with K = 2
// and no dwell, the rate-saturated triangle wave; with unbounded rates,
// switching), whose Floquet growth rate ln(max |multiplier|) / period is
// maximised over the waypoints and dwells by Nelder-Mead, from structured
// starts (every pair of box corners or polytope vertices, up to 64 pairs)
// and seeded random ones. The best schedule is then confirmed with CVODE:
// its monodromy matrix on the n^2 matrix ODE, and a simulation of x over the
// horizon from the dominant Floquet vector. A periodic schedule with growth
// rate g > 0 is a real counterexample: |x(t)| grows like e^{g t}.
//
// Deterministic for a given seed (one thread).
#ifndef LPV_FALSIFY_FALSIFIER_H_
#define LPV_FALSIFY_FALSIFIER_H_

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>

#include "lpv/analysis/matrix_function.h"
#include "lpv/core/progress.h"
#include "lpv/falsify/floquet.h"
#include "lpv/falsify/schedule.h"
#include "lpv/model/lpv_model.h"

namespace lpv {

/// Options of Falsify (defaults here only).
struct FalsifyOptions {
  /// Rate bound for every parameter (or polytope weight), >= 0; NaN: the
  /// model's bounds.
  double rate = std::numeric_limits<double>::quiet_NaN();
  /// Length of the confirming simulation [s]; schedules whose period
  /// exceeds half of it are not considered. 0: no limit on the period, and
  /// a simulation of 10 periods.
  double horizon = 0.0;
  int max_waypoints = 3;          ///< K = 1..max_waypoints, 1..8 (1 when every coordinate is frozen)
  int random_starts = 8;          ///< per K >= 2
  std::uint64_t seed = 1;
  int evaluations_per_start = 300;
  /// found when the CVODE-confirmed growth rate exceeds this [1/s].
  double growth_tolerance = 1e-6;
  CvodeOptions cvode{1e-10, 1e-12, 1000000, 5, 0.0};
  /// Destabilising schedules found at rates no higher than this search's
  /// (a falsification at a lower rate bound): each stays admissible here
  /// (it moves no faster than it did), so it is evaluated as it is, and,
  /// time-scaled to the rates allowed here, it starts a local search. With
  /// them a rate above a falsified one is falsified too (issue 24 item 8).
  /// Each must have waypoints of this space.
  std::vector<PeriodicSchedule> seeds;
  /// Receives a line per number of waypoints searched; empty: silent.
  ProgressSink progress;
  /// Throws InputError for values outside the documented ranges.
  void Check() const;
};

struct FalsifyReport {
  bool found = false;
  double growth_rate = 0.0;            ///< Floquet growth rate by CVODE [1/s]
  double growth_rate_magnus = 0.0;     ///< the optimiser's (midpoint rule) value
  /// ln(|z(t_end)| / |z(0)|) / t_end of the simulation of the dominant
  /// Floquet mode z (complex: its real and imaginary parts integrated, so no
  /// transient and no beat), t_end the last whole period of the horizon.
  double simulated_growth_rate = 0.0;
  PeriodicSchedule schedule;
  Eigen::VectorXcd multipliers;
  ScheduleSpace space;
  double horizon = 0.0;                ///< simulated length [s]
  /// [t, rho...] at every corner of the schedule over the horizon (linear
  /// between rows).
  Eigen::MatrixXd trajectory;
  /// [t, |x|, x...] of the confirming simulation at the same times (x the
  /// real part of the dominant mode, a real solution).
  Eigen::MatrixXd states;
  long evaluations = 0;                ///< growth-rate evaluations of the search
  int starts = 0;
  double seconds = 0.0;
  std::string summary;
};

/// Falsifies x' = A(rho) x over `space` (A over space.dims() coordinates).
FalsifyReport Falsify(const MatrixFunction& A, const ScheduleSpace& space, const FalsifyOptions& options);
/// The model's A over its parameter box, or over its polytope's weights.
FalsifyReport FalsifyModel(const LpvModel& model, const FalsifyOptions& options);

}  // namespace lpv

#endif  // LPV_FALSIFY_FALSIFIER_H_
