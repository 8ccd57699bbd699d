#include "lpv/falsify/nonlinear_falsifier.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "lpv/core/error.h"
#include "lpv/falsify/floquet.h"
#include "lpv/falsify/nelder_mead.h"
#include "lpv/falsify/schedule_parametrisation.h"
#include "lpv/sim/ode_solver.h"

namespace lpv {

namespace {

constexpr const char* kSource = "nonlinear falsify";

Eigen::VectorXd Rhs(const NonlinearLoop& loop, const Eigen::VectorXd& rho, const Eigen::VectorXd& x) {
  Eigen::VectorXd xdot(x.size());
  loop.rhs(rho, x.data(), xdot.data());
  return xdot;
}

// Central difference quotients of f at x = 0, step h per column.
Eigen::MatrixXd DifferenceJacobian(const NonlinearLoop& loop, const Eigen::VectorXd& rho, double h) {
  const auto n = static_cast<Eigen::Index>(loop.states);
  Eigen::MatrixXd J(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    e(j) = h;
    J.col(j) = (Rhs(loop, rho, e) - Rhs(loop, rho, -e)) / (2.0 * h);
  }
  return J;
}

// The nonlinear loop from x(0) = a v along `schedule` over [0, horizon]:
// growth over whole periods, divergence, and (when states != nullptr) the
// [t, |x|, x...] table at the schedule's corners.
NonlinearRun SimulateRun(const NonlinearLoop& loop, const PeriodicSchedule& schedule, double horizon, double a,
                         const Eigen::VectorXd& v, const CvodeOptions& cvode_options, Eigen::MatrixXd* states) {
  const auto n = static_cast<Eigen::Index>(loop.states);
  const std::vector<PeriodicSchedule::Segment> pieces = schedule.SegmentsUntil(horizon);
  std::vector<double> times{0.0};
  for (const PeriodicSchedule::Segment& p : pieces) times.push_back(p.start + p.duration);
  OdeSystem system;
  system.size = loop.states;
  std::size_t current = 0;
  system.begin_interval = [&](std::size_t k) { current = k; };
  // The largest |x| the integrator evaluated f at: on a failure (a
  // finite-time blow-up stalls CVODE between two corners), whether the
  // state had run away.
  double peak = 0.0;
  system.rhs = [&](double t, const double* x, double* xdot) {
    peak = std::max(peak, Eigen::Map<const Eigen::VectorXd>(x, n).norm());
    loop.rhs(SegmentPoint(pieces[current], t), x, xdot);
  };
  NonlinearRun run;
  run.amplitude = a;
  run.schedule = schedule;
  // The absolute tolerance scales with the amplitude, so that a run from
  // 1e-9 is resolved as well as one from 1.
  CvodeOptions cvode = cvode_options;
  cvode.atol *= a;
  const OdeResult sim = SolveOde(system, a * v, times, cvode);
  // The last state reached, over whole periods when possible.
  std::size_t k_end = sim.states.size() - 1;
  if (schedule.period > 0.0) {
    const double whole = std::floor(times[k_end] / schedule.period + 1e-9) * schedule.period;
    for (std::size_t k = 0; k < sim.states.size(); ++k) {
      if (std::abs(times[k] - whole) <= 1e-9 * std::max(1.0, whole) && whole > 0.0) k_end = k;
    }
  }
  run.duration = times[k_end];
  run.final_norm = sim.states[k_end].norm();
  const double last_norm = sim.states.back().norm();
  if (sim.status == IntegrationStatus::kSuccess) {
    run.ok = true;
    run.growth_rate = run.duration > 0.0 ? std::log(run.final_norm / a) / run.duration : 0.0;
  } else if (!std::isfinite(last_norm) || !std::isfinite(peak) || std::max(last_norm, peak) > 1e3 * a ||
             sim.status == IntegrationStatus::kNonFiniteState) {
    run.ok = true;
    run.diverged = true;
    run.growth_rate = std::numeric_limits<double>::infinity();
    run.message = sim.message;
  } else {
    run.message = sim.message.empty() ? ToString(sim.status) : sim.message;
  }
  run.linearised_schedule_growth = run.growth_rate;
  if (states != nullptr) *states = sim.Table(times);
  return run;
}

// Nelder-Mead over the schedules with the same number of waypoints as
// `start` (start's run given), maximising the nonlinear growth from `a`.
// Returns the better run (refined set when it is the new one).
NonlinearRun RefineRun(const NonlinearLoop& loop, const ScheduleSpace& space, const NonlinearRun& start,
                       double horizon, const Eigen::VectorXd& v, const NonlinearFalsifyOptions& options) {
  if (start.diverged || options.refine_evaluations < 1) return start;
  const PeriodicSchedule& s0 = start.schedule;
  const int K = static_cast<int>(s0.waypoints.size());
  // Dwell unit: a leg's share of the period (any positive unit works; this
  // one makes the simplex's first step a tenth of a leg).
  const double time_scale = std::max(s0.period / K, 1e-9 * std::max(1.0, horizon));
  const ScheduleParametrisation param(space, K, time_scale);
  NonlinearRun best = start;
  int evaluations = 0;
  bool diverged = false;
  auto objective = [&](const Eigen::VectorXd& z) {
    if (diverged) return 0.0;  // done: the budget runs out without simulating
    ++evaluations;
    PeriodicSchedule s;
    NonlinearRun r;
    try {
      s = param.Decode(z);
      // One waypoint: a frozen schedule whatever its dwell (one piece).
      if (K == 1) s = PeriodicSchedule::Make(space, s.waypoints, {0.5 * horizon});
      // Periods within half the horizon (as the linearised search), and at
      // least 1e-4 of it: a simulation restarts at every corner, so a period
      // near 0 would cost without bound.
      if (!(s.period <= 0.5 * horizon) || !(s.period >= 1e-4 * horizon)) {
        return std::numeric_limits<double>::infinity();
      }
      r = SimulateRun(loop, s, horizon, start.amplitude, v, options.search.cvode, nullptr);
    } catch (const InputError&) {
      return std::numeric_limits<double>::infinity();
    }
    if (!r.ok) return std::numeric_limits<double>::infinity();
    if (!best.ok || r.growth_rate > best.growth_rate) {
      best = r;
      best.refined = true;
    }
    if (r.diverged) {
      diverged = true;
      return -1e300;
    }
    return -r.growth_rate;
  };
  const Eigen::VectorXd z0 = param.Encode(s0.waypoints, s0.dwells);
  NelderMead(objective, z0, 0.3, options.refine_evaluations, 1e-9);
  best.linearised_schedule_growth = start.growth_rate;
  best.evaluations = evaluations;
  return best;
}

}  // namespace

void NonlinearFalsifyOptions::Check() const {
  search.Check();
  if (amplitudes.empty() || amplitudes.size() > 16) {
    ThrowInputError("nonlinear falsify options", "amplitudes", "need 1 to 16 amplitudes", std::to_string(amplitudes.size()));
  }
  for (double a : amplitudes) {
    if (!(a > 0.0) || !std::isfinite(a)) {
      ThrowInputError("nonlinear falsify options", "amplitudes", "each must be finite and > 0", FormatNumber(a));
    }
  }
  if (refine_evaluations < 0 || refine_evaluations > 100000) {
    ThrowInputError("nonlinear falsify options", "refine_evaluations", "must be in 0..100000",
                    std::to_string(refine_evaluations));
  }
}

NonlinearFalsifyReport FalsifyNonlinear(const NonlinearLoop& loop, const ScheduleSpace& space,
                                        const NonlinearFalsifyOptions& options) {
  options.Check();
  const auto start = std::chrono::steady_clock::now();
  if (loop.states == 0 || !loop.rhs || !loop.linearisation) {
    ThrowInputError(kSource, "loop", "needs states >= 1, a right-hand side and its linearisation");
  }
  const auto n = static_cast<Eigen::Index>(loop.states);
  const MatrixFunction& A = *loop.linearisation;
  if (A.rows() != n || A.cols() != n || A.dims() != space.dims()) {
    ThrowInputError(kSource, "linearisation", "must be states x states over the schedule space's coordinates");
  }
  NonlinearFalsifyReport report;
  report.linearised = Falsify(A, space, options.search);
  const FalsifyReport& lin = report.linearised;
  const PeriodicSchedule& schedule = lin.schedule;
  if (schedule.waypoints.empty()) {
    report.summary = "no admissible schedule was evaluated";
    return report;
  }
  // The loop must be in deviation coordinates with the linearisation given.
  for (const Eigen::VectorXd& rho : schedule.waypoints) {
    const Eigen::MatrixXd a = A.Evaluate(rho);
    const double scale = std::max(1.0, a.norm());
    const Eigen::VectorXd f0 = Rhs(loop, rho, Eigen::VectorXd::Zero(n));
    if (!f0.allFinite() || f0.norm() > 1e-12 * scale) {
      ThrowInputError(kSource, "rhs", "f(0, rho) must be 0 (deviation coordinates): |f(0)| = " + FormatNumber(f0.norm()));
    }
    const Eigen::MatrixXd J = DifferenceJacobian(loop, rho, 1e-6);
    const double error = (J - a).norm() / scale;
    report.linearisation_error = std::max(report.linearisation_error, error);
    if (!(error <= 1e-5)) {
      ThrowInputError(kSource, "linearisation",
                      "differs from df/dx(0, rho) by " + FormatNumber(error) + " (relative; allowed 1e-5)");
    }
  }
  // x(0) along the dominant Floquet direction of the linearisation: the
  // first row of the linear confirmation's states (normalised there).
  Eigen::VectorXd v = Eigen::VectorXd::Ones(n).normalized();
  if (lin.states.rows() > 0) v = lin.states.row(0).tail(n).transpose();
  if (!(v.norm() > 0.0) || !v.allFinite()) v = Eigen::VectorXd::Ones(n);
  v.normalize();

  const double horizon = lin.horizon;
  double best = -std::numeric_limits<double>::infinity();
  for (double a : options.amplitudes) {
    NonlinearRun run = SimulateRun(loop, schedule, horizon, a, v, options.search.cvode, nullptr);
    run = RefineRun(loop, space, run, horizon, v, options);
    if (run.ok && run.growth_rate > best) {
      best = run.growth_rate;
      report.amplitude = a;
      report.schedule = run.schedule;
    }
    report.runs.push_back(run);
  }
  // The best run's table (simulated again: the refinement keeps schedules,
  // not tables).
  if (std::isfinite(report.amplitude)) {
    SimulateRun(loop, report.schedule, horizon, report.amplitude, v, options.search.cvode, &report.states);
    report.trajectory = report.schedule.Corners(horizon);
  }
  report.growth_rate = best;
  report.found = best > options.search.growth_tolerance;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ostringstream s;
  s << (report.found ? "the nonlinear loop grows" : "no growth of the nonlinear loop found") << " along the schedule of its "
    << "linearisation (linearised Floquet growth " << FormatNumber(lin.growth_rate) << " 1/s, period "
    << FormatNumber(schedule.period) << " s)"
    << (options.refine_evaluations > 0 ? " or one optimised on the nonlinear loop" : "") << "; growth by amplitude:";
  for (const NonlinearRun& r : report.runs) {
    s << " " << FormatNumber(r.amplitude) << ": "
      << (r.diverged ? std::string("diverged") : r.ok ? FormatNumber(r.growth_rate) + " 1/s" : "failed (" + r.message + ")");
    if (r.refined) s << " (optimised schedule, period " << FormatNumber(r.schedule.period) << " s; linearisation's "
                     << FormatNumber(r.linearised_schedule_growth) << ")";
    s << ";";
  }
  s << " over " << FormatNumber(horizon) << " s";
  report.summary = s.str();
  return report;
}

}  // namespace lpv
