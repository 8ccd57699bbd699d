// Admissible parameter trajectories for falsification (issue 5): the set a
// schedule must stay in and the rates it may move at, and closed periodic
// schedules through waypoints traversed at the largest admissible speed.
//
// A periodic schedule visits waypoints w_0, ..., w_{K-1} cyclically, dwells
// tau_k >= 0 at w_k, then moves in a straight line to w_{k+1} in the
// shortest time the rate bounds allow, L_k = max_j (the time coordinate j
// needs at its bound in that direction); so the binding coordinate moves at
// its rate bound (rate-saturated, "bang-bang" in the rate) and the others
// arrive at the same time. An unbounded rate makes the move instantaneous (a
// switch). With two waypoints at the ends of a range and no dwell this is
// the triangle wave at the rate bound; with unbounded rates and dwells it is
// a switching sequence between frozen systems.
#ifndef LPV_FALSIFY_SCHEDULE_H_
#define LPV_FALSIFY_SCHEDULE_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "lpv/model/lpv_model.h"

namespace lpv {

/// Where a schedule may go: a box (the model's parameters) or the simplex of
/// a polytopic model's vertex weights.
struct ScheduleSpace {
  enum class Kind { kBox, kSimplex };
  Kind kind = Kind::kBox;
  /// Coordinate names (parameters, or alpha1..alphaN).
  std::vector<std::string> names;
  /// Box bounds (simplex: 0 and 1).
  Eigen::VectorXd lo, hi;
  /// Rate bounds per coordinate, rate_lo <= d/dt <= rate_hi (units of the
  /// coordinate per second); -inf / +inf when unbounded, 0 / 0 when frozen.
  /// Simplex: the model's simplex_rate interval for every weight (the
  /// weights' rates also sum to 0).
  Eigen::VectorXd rate_lo, rate_hi;

  std::size_t dims() const { return names.size(); }
  /// Whether coordinate j cannot move (rate 0, or lo == hi).
  bool Frozen(std::size_t j) const;

  /// The space of `model`. `rate` overrides every rate bound when finite
  /// (>= 0; |rate| <= `rate` for each parameter, or for each weight of a
  /// polytope); NaN keeps the model's. Throws InputError for a negative or
  /// infinite override.
  static ScheduleSpace FromModel(const LpvModel& model, double rate);
  /// The box of a parameter set, with the same `rate` rule.
  static ScheduleSpace FromParameters(const ParameterSet& parameters, double rate);
};

/// A closed periodic schedule (see the file comment).
struct PeriodicSchedule {
  std::vector<Eigen::VectorXd> waypoints;  ///< K >= 1 points of the space
  std::vector<double> dwells;              ///< K dwell times [s], >= 0
  std::vector<double> legs;                ///< K move times [s] (leg k: w_k -> w_{k+1 mod K})
  double period = 0.0;                     ///< sum of dwells and legs [s]

  /// Builds the schedule, computing legs and period. Throws InputError for
  /// no waypoints, sizes that differ from the space, a waypoint outside the
  /// space (1e-12 slack), a negative dwell, or a leg that needs a frozen
  /// coordinate to move.
  static PeriodicSchedule Make(const ScheduleSpace& space, std::vector<Eigen::VectorXd> waypoints,
                               std::vector<double> dwells);
  /// The same with given leg times, each at least the shortest the space's
  /// rate bounds allow (a leg may be slower than the bounds, never faster):
  /// a schedule found at a lower rate bound, kept as it is at a higher one.
  /// Throws InputError as Make, and for a leg shorter than allowed or a
  /// count other than one per waypoint.
  static PeriodicSchedule MakeWithLegs(const ScheduleSpace& space, std::vector<Eigen::VectorXd> waypoints,
                                       std::vector<double> dwells, const std::vector<double>& legs);
  /// rho(t) for any t >= 0 (periodic).
  Eigen::VectorXd Evaluate(double t) const;

  /// One piece of a period: rho moves linearly from `from` to `to` over
  /// [start, start + duration] (from == to for a dwell).
  struct Segment {
    double start = 0.0;
    double duration = 0.0;
    Eigen::VectorXd from, to;
  };
  /// The pieces of one period, in order, without those shorter than 1e-12
  /// of the period.
  std::vector<Segment> Segments() const;
  /// The pieces over [0, horizon] in absolute time (the last one cut at the
  /// horizon).
  std::vector<Segment> SegmentsUntil(double horizon) const;
  /// The corners of rho(t) on [0, horizon]: [t, rho...] rows, rho linear
  /// between consecutive rows; a switch (a move at an unbounded rate)
  /// appears as two rows with the same t. First row t = 0.
  Eigen::MatrixXd Corners(double horizon) const;
};

/// The time a straight move from a to b takes at the rate bounds
/// (0 when every moving coordinate is unbounded; +inf when a frozen
/// coordinate would have to move).
double LegDuration(const ScheduleSpace& space, const Eigen::VectorXd& a, const Eigen::VectorXd& b);

}  // namespace lpv

#endif  // LPV_FALSIFY_SCHEDULE_H_
