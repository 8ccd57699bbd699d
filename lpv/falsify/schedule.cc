#include "lpv/falsify/schedule.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lpv/core/error.h"

namespace lpv {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kSource = "schedule";

}  // namespace

bool ScheduleSpace::Frozen(std::size_t j) const {
  const auto jj = static_cast<Eigen::Index>(j);
  return !(hi(jj) > lo(jj)) || (rate_lo(jj) == 0.0 && rate_hi(jj) == 0.0);
}

ScheduleSpace ScheduleSpace::FromModel(const LpvModel& model, double rate) {
  if (!std::isnan(rate) && !(rate >= 0.0 && std::isfinite(rate))) {
    ThrowInputError("LPV model '" + model.name() + "'", "--rate", "must be a finite number >= 0", FormatNumber(rate));
  }
  ScheduleSpace s;
  if (model.scheduling() == LpvModel::Scheduling::kSimplex) {
    s.kind = Kind::kSimplex;
    const std::size_t nv = model.n_vertices();
    const auto n = static_cast<Eigen::Index>(nv);
    for (std::size_t i = 0; i < nv; ++i) s.names.push_back("alpha" + std::to_string(i + 1));
    s.lo = Eigen::VectorXd::Zero(n);
    s.hi = Eigen::VectorXd::Ones(n);
    double lo = -kInf, hi = kInf;
    if (!std::isnan(rate)) {
      lo = -rate;
      hi = rate;
    } else if (model.simplex_rate().bounded()) {
      lo = model.simplex_rate().lower();
      hi = model.simplex_rate().upper();
    }
    s.rate_lo = Eigen::VectorXd::Constant(n, lo);
    s.rate_hi = Eigen::VectorXd::Constant(n, hi);
    return s;
  }
  return FromParameters(model.parameters(), rate);
}

ScheduleSpace ScheduleSpace::FromParameters(const ParameterSet& p, double rate) {
  if (!std::isnan(rate) && !(rate >= 0.0 && std::isfinite(rate))) {
    ThrowInputError("parameter set", "--rate", "must be a finite number >= 0", FormatNumber(rate));
  }
  ScheduleSpace s;
  const auto d = static_cast<Eigen::Index>(p.size());
  s.lo.resize(d);
  s.hi.resize(d);
  s.rate_lo.resize(d);
  s.rate_hi.resize(d);
  for (std::size_t j = 0; j < p.size(); ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    s.names.push_back(p[j].name());
    s.lo(jj) = p[j].min();
    s.hi(jj) = p[j].max();
    if (!std::isnan(rate)) {
      s.rate_lo(jj) = -rate;
      s.rate_hi(jj) = rate;
    } else if (p[j].rate().bounded()) {
      s.rate_lo(jj) = p[j].rate().lower();
      s.rate_hi(jj) = p[j].rate().upper();
    } else {
      s.rate_lo(jj) = -kInf;
      s.rate_hi(jj) = kInf;
    }
  }
  return s;
}

double LegDuration(const ScheduleSpace& space, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double t = 0.0;
  for (std::size_t j = 0; j < space.dims(); ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    const double delta = b(jj) - a(jj);
    if (delta == 0.0) continue;
    const double bound = delta > 0.0 ? space.rate_hi(jj) : -space.rate_lo(jj);
    if (!(bound > 0.0)) return kInf;
    if (std::isinf(bound)) continue;
    t = std::max(t, std::abs(delta) / bound);
  }
  return t;
}

PeriodicSchedule PeriodicSchedule::Make(const ScheduleSpace& space, std::vector<Eigen::VectorXd> waypoints,
                                        std::vector<double> dwells) {
  if (waypoints.empty()) ThrowInputError(kSource, "waypoints", "a schedule needs at least one waypoint");
  if (dwells.size() != waypoints.size()) ThrowInputError(kSource, "dwells", "one dwell time per waypoint is required");
  const auto d = static_cast<Eigen::Index>(space.dims());
  for (std::size_t k = 0; k < waypoints.size(); ++k) {
    const Eigen::VectorXd& w = waypoints[k];
    if (w.size() != d || !w.allFinite()) ThrowInputError(kSource, "waypoints", "a waypoint has the wrong size or is not finite");
    for (Eigen::Index j = 0; j < d; ++j) {
      if (w(j) < space.lo(j) - 1e-12 || w(j) > space.hi(j) + 1e-12) {
        ThrowInputError(kSource, "waypoints", "waypoint " + std::to_string(k) + " leaves the parameter set");
      }
    }
    if (space.kind == ScheduleSpace::Kind::kSimplex && std::abs(w.sum() - 1.0) > 1e-9) {
      ThrowInputError(kSource, "waypoints", "polytope weights must sum to 1");
    }
    if (!(dwells[k] >= 0.0) || !std::isfinite(dwells[k])) {
      ThrowInputError(kSource, "dwells", "dwell times must be finite and >= 0", FormatNumber(dwells[k]));
    }
  }
  PeriodicSchedule s;
  s.waypoints = std::move(waypoints);
  s.dwells = std::move(dwells);
  const std::size_t K = s.waypoints.size();
  for (std::size_t k = 0; k < K; ++k) {
    const double leg = LegDuration(space, s.waypoints[k], s.waypoints[(k + 1) % K]);
    if (std::isinf(leg)) ThrowInputError(kSource, "waypoints", "a leg moves a coordinate whose rate is 0");
    s.legs.push_back(leg);
    s.period += s.dwells[k] + leg;
  }
  return s;
}

PeriodicSchedule PeriodicSchedule::MakeWithLegs(const ScheduleSpace& space, std::vector<Eigen::VectorXd> waypoints,
                                                std::vector<double> dwells, const std::vector<double>& legs) {
  PeriodicSchedule s = Make(space, std::move(waypoints), std::move(dwells));
  if (legs.size() != s.legs.size()) ThrowInputError(kSource, "legs", "one leg time per waypoint is required");
  s.period = 0.0;
  for (std::size_t k = 0; k < legs.size(); ++k) {
    if (!(legs[k] >= s.legs[k] * (1.0 - 1e-12)) || !std::isfinite(legs[k])) {
      ThrowInputError(kSource, "legs", "leg " + std::to_string(k) + " is faster than the rate bounds allow",
                      FormatNumber(legs[k]) + " s < " + FormatNumber(s.legs[k]) + " s");
    }
    s.legs[k] = std::max(legs[k], s.legs[k]);
    s.period += s.dwells[k] + s.legs[k];
  }
  return s;
}

std::vector<PeriodicSchedule::Segment> PeriodicSchedule::Segments() const {
  std::vector<Segment> out;
  double t = 0.0;
  const std::size_t K = waypoints.size();
  // Pieces shorter than 1e-12 of the period are left out (their effect is
  // below rounding, and they would make the pieces' end times coincide).
  const double negligible = 1e-12 * period;
  for (std::size_t k = 0; k < K; ++k) {
    if (dwells[k] > negligible) {
      out.push_back({t, dwells[k], waypoints[k], waypoints[k]});
    }
    t += dwells[k];
    if (legs[k] > negligible) {
      out.push_back({t, legs[k], waypoints[k], waypoints[(k + 1) % K]});
    }
    t += legs[k];
  }
  return out;
}

Eigen::VectorXd PeriodicSchedule::Evaluate(double t) const {
  if (!(period > 0.0)) return waypoints.front();
  double tau = std::fmod(std::max(t, 0.0), period);
  const std::size_t K = waypoints.size();
  for (std::size_t k = 0; k < K; ++k) {
    if (tau < dwells[k]) return waypoints[k];
    tau -= dwells[k];
    if (tau < legs[k]) {
      const double s = tau / legs[k];
      return (1.0 - s) * waypoints[k] + s * waypoints[(k + 1) % K];
    }
    tau -= legs[k];
  }
  return waypoints.front();
}

std::vector<PeriodicSchedule::Segment> PeriodicSchedule::SegmentsUntil(double horizon) const {
  std::vector<Segment> out;
  const std::vector<Segment> one = Segments();
  if (one.empty() || !(period > 0.0)) {
    if (horizon > 0.0) out.push_back({0.0, horizon, waypoints.front(), waypoints.front()});
    return out;
  }
  // Pieces that would start within rounding of the horizon are left out.
  const double end = horizon * (1.0 - 1e-12);
  for (std::size_t cycle = 0;; ++cycle) {
    const double base = static_cast<double>(cycle) * period;
    if (base >= end) return out;
    for (const Segment& s : one) {
      const double start = base + s.start;
      if (start >= end) return out;
      Segment a = s;
      a.start = start;
      if (start + s.duration > horizon) {
        a.duration = horizon - start;
        a.to = s.from + (s.to - s.from) * (a.duration / s.duration);
        out.push_back(a);
        return out;
      }
      out.push_back(a);
    }
  }
  return out;
}

Eigen::MatrixXd PeriodicSchedule::Corners(double horizon) const {
  const auto d = waypoints.front().size();
  std::vector<Eigen::VectorXd> rows;
  auto add = [&](double t, const Eigen::VectorXd& rho) {
    Eigen::VectorXd r(d + 1);
    r(0) = t;
    r.tail(d) = rho;
    rows.push_back(r);
  };
  for (const Segment& s : SegmentsUntil(horizon)) {
    if (rows.empty() || rows.back().tail(d) != s.from) add(s.start, s.from);
    add(s.start + s.duration, s.to);
  }
  if (rows.empty()) add(0.0, waypoints.front());
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), d + 1);
  for (std::size_t r = 0; r < rows.size(); ++r) m.row(static_cast<Eigen::Index>(r)) = rows[r].transpose();
  return m;
}

}  // namespace lpv
