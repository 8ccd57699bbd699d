// Unconstrained coordinates z of the periodic schedules with K waypoints
// (schedule.h), for derivative-free optimisation over them (the falsifiers'
// Nelder-Mead searches, falsifier.h and nonlinear_falsifier.h).
//
// Box coordinates that can move get one value per waypoint, mid + half
// sin(z) (clamped to the box); frozen ones with lo < hi one value shared by
// all waypoints; polytope weights q^2 / |q|^2 per waypoint (one shared set
// when the weights cannot move); dwell k = time_scale z^2 [s]. Every z gives
// an admissible schedule, so the optimiser needs no constraints.
#ifndef LPV_FALSIFY_SCHEDULE_PARAMETRISATION_H_
#define LPV_FALSIFY_SCHEDULE_PARAMETRISATION_H_

#include <Eigen/Core>
#include <random>
#include <vector>

#include "lpv/falsify/schedule.h"

namespace lpv {

class ScheduleParametrisation {
 public:
  /// K >= 1 waypoints in `space` (held by reference: it must outlive this);
  /// time_scale > 0 [s] sets the dwell unit.
  ScheduleParametrisation(const ScheduleSpace& space, int K, double time_scale);

  /// The length of z.
  int size() const { return size_; }
  /// The schedule of z (z has size() entries). Throws InputError as
  /// PeriodicSchedule::Make does for a leg that a frozen coordinate forbids.
  PeriodicSchedule Decode(const Eigen::VectorXd& z) const;
  /// z for K waypoints inside the space and K dwells >= 0 (the inverse of
  /// Decode where sin and the square are invertible).
  Eigen::VectorXd Encode(const std::vector<Eigen::VectorXd>& waypoints, const std::vector<double>& dwells) const;
  /// A random z: angles uniform in [-pi/2, pi/2] (weights in [0, 1]) and
  /// dwell coordinates in [0, 3].
  Eigen::VectorXd Random(std::mt19937_64& rng) const;

 private:
  double Clamp(double v, Eigen::Index j) const;

  const ScheduleSpace& space_;
  int K_;
  double time_scale_;
  bool moving_simplex_ = false;
  std::vector<std::size_t> free_, shared_;
  int size_ = 0;
};

}  // namespace lpv

#endif  // LPV_FALSIFY_SCHEDULE_PARAMETRISATION_H_
