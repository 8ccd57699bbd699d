#include "lpv/falsify/falsifier.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>

#include "lpv/core/error.h"
#include "lpv/falsify/nelder_mead.h"
#include "lpv/falsify/schedule_parametrisation.h"
#include "lpv/sim/ode_solver.h"

namespace lpv {

namespace {

// The corners of the box over its movable coordinates (frozen ones at the
// middle), or the polytope's vertices.
std::vector<Eigen::VectorXd> Extremes(const ScheduleSpace& space) {
  const auto d = static_cast<Eigen::Index>(space.dims());
  std::vector<Eigen::VectorXd> out;
  if (space.kind == ScheduleSpace::Kind::kSimplex) {
    for (Eigen::Index i = 0; i < d; ++i) out.push_back(Eigen::VectorXd::Unit(d, i));
    return out;
  }
  out.push_back(0.5 * (space.lo + space.hi));
  for (Eigen::Index j = 0; j < d && out.size() < 256; ++j) {
    if (space.Frozen(static_cast<std::size_t>(j))) continue;
    std::vector<Eigen::VectorXd> next;
    for (const Eigen::VectorXd& c : out) {
      Eigen::VectorXd a = c, b = c;
      a(j) = space.lo(j);
      b(j) = space.hi(j);
      next.push_back(a);
      next.push_back(b);
    }
    out = std::move(next);
  }
  return out;
}

double SpectralNorm(const Eigen::MatrixXd& m) { return Eigen::JacobiSVD<Eigen::MatrixXd>(m).singularValues()(0); }

}  // namespace

void FalsifyOptions::Check() const {
  const char* source = "falsify options";
  if (!std::isnan(rate) && !(rate >= 0.0 && std::isfinite(rate))) {
    ThrowInputError(source, "rate", "must be a finite number >= 0", FormatNumber(rate));
  }
  if (!(horizon >= 0.0) || !std::isfinite(horizon)) ThrowInputError(source, "horizon", "must be >= 0", FormatNumber(horizon));
  if (max_waypoints < 1 || max_waypoints > 8) ThrowInputError(source, "waypoints", "must be in 1..8", std::to_string(max_waypoints));
  if (random_starts < 0 || random_starts > 10000) ThrowInputError(source, "starts", "must be in 0..10000", std::to_string(random_starts));
  if (evaluations_per_start < 10) ThrowInputError(source, "evaluations", "must be >= 10", std::to_string(evaluations_per_start));
  if (!(growth_tolerance >= 0.0)) ThrowInputError(source, "growth_tolerance", "must be >= 0", FormatNumber(growth_tolerance));
  std::string error;
  if (!cvode.IsValid(&error)) throw InputError(error);
}

FalsifyReport Falsify(const MatrixFunction& A, const ScheduleSpace& space, const FalsifyOptions& options) {
  options.Check();
  if (A.dims() != space.dims() || A.rows() != A.cols()) {
    ThrowInputError("falsify", "A", "must be square over the schedule space's coordinates");
  }
  const auto start = std::chrono::steady_clock::now();
  FalsifyReport report;
  report.space = space;
  const std::vector<Eigen::VectorXd> extremes = Extremes(space);
  double norm = 0.0;
  for (const Eigen::VectorXd& e : extremes) norm = std::max(norm, SpectralNorm(A.Evaluate(e)));
  const double time_scale = 1.0 / std::max(norm, 1e-9);
  const double max_step = 0.05 * time_scale;
  const double min_period = 1e-6 * time_scale;

  // -(growth rate) of the schedule z stands for (midpoint rule), +inf for
  // schedules outside the search: a period of (almost) 0 with several
  // waypoints, or longer than half the horizon.
  auto growth_objective = [&](const ScheduleParametrisation& p, bool needs_period) {
    return [&, needs_period](const Eigen::VectorXd& z) {
      PeriodicSchedule s;
      try {
        s = p.Decode(z);
      } catch (const InputError&) {
        // A schedule the space does not admit (a one-sided rate bound
        // forbids the way back): not a candidate.
        return std::numeric_limits<double>::infinity();
      }
      if (needs_period && s.period < min_period) return std::numeric_limits<double>::infinity();
      if (options.horizon > 0.0 && s.period > 0.5 * options.horizon) return std::numeric_limits<double>::infinity();
      const FloquetResult f = FloquetMagnus(A, s, max_step);
      ++report.evaluations;
      return f.ok ? -f.growth_rate : std::numeric_limits<double>::infinity();
    };
  };
  std::mt19937_64 rng(options.seed);
  double best_growth = -std::numeric_limits<double>::infinity();
  PeriodicSchedule best;
  bool have = false;
  // Schedules found at lower rate bounds: admissible here as they are (no
  // leg faster than it was), so their growth is a candidate whatever the
  // search below finds; the best of them wins ties, so that the confirmed
  // growth at this rate is at least theirs.
  std::vector<PeriodicSchedule> kept;
  for (const PeriodicSchedule& seed : options.seeds) {
    PeriodicSchedule here;
    try {
      here = PeriodicSchedule::MakeWithLegs(space, seed.waypoints, seed.dwells, seed.legs);
    } catch (const InputError&) {
      continue;  // not of this space, or faster than its bounds
    }
    if (options.horizon > 0.0 && here.period > 0.5 * options.horizon) continue;
    const FloquetResult f = FloquetMagnus(A, here, max_step);
    ++report.evaluations;
    if (f.ok && f.growth_rate > best_growth) {
      best_growth = f.growth_rate;
      best = here;
      have = true;
    }
    kept.push_back(here);
  }

  // Every coordinate frozen (rate 0): each admissible schedule is constant,
  // so one waypoint is the whole search (the frozen growth, max Re lambda).
  bool all_frozen = true;
  for (std::size_t j = 0; j < space.dims(); ++j) all_frozen = all_frozen && space.Frozen(j);
  const int max_waypoints = all_frozen ? 1 : options.max_waypoints;
  for (int K = 1; K <= max_waypoints; ++K) {
    const ScheduleParametrisation param(space, K, time_scale);
    const auto objective = growth_objective(param, K > 1);
    std::vector<Eigen::VectorXd> starts;
    if (K == 1) {
      for (const Eigen::VectorXd& e : extremes) starts.push_back(param.Encode({e}, {time_scale}));
    } else {
      std::vector<std::pair<std::size_t, std::size_t>> pairs;
      for (std::size_t a = 0; a < extremes.size(); ++a) {
        for (std::size_t b = a + 1; b < extremes.size(); ++b) pairs.emplace_back(a, b);
      }
      std::shuffle(pairs.begin(), pairs.end(), rng);
      if (pairs.size() > 64) pairs.resize(64);
      // Dwell times at three scales: growth is often flat (the frozen
      // decay) for short dwells, where a simplex search cannot move.
      for (const auto& [a, b] : pairs) {
        std::vector<Eigen::VectorXd> w;
        for (int k = 0; k < K; ++k) w.push_back(k % 2 == 0 ? extremes[a] : extremes[b]);
        for (double scale : {0.5, 2.0, 8.0}) {
          starts.push_back(param.Encode(w, std::vector<double>(static_cast<std::size_t>(K), scale * time_scale)));
        }
      }
      for (int r = 0; r < options.random_starts; ++r) starts.push_back(param.Random(rng));
    }
    // The seeds of K waypoints, time-scaled to the rates allowed here (the
    // same waypoints, dwells shortened in proportion to the legs): local
    // searches from what destabilised the loop at a lower rate.
    for (const PeriodicSchedule& seed : kept) {
      if (static_cast<int>(seed.waypoints.size()) != K) continue;
      const PeriodicSchedule fast = PeriodicSchedule::Make(space, seed.waypoints, seed.dwells);
      double slow = 0.0, quick = 0.0;
      for (std::size_t k = 0; k < seed.legs.size(); ++k) {
        slow += seed.legs[k];
        quick += fast.legs[k];
      }
      const double factor = slow > 0.0 ? quick / slow : 1.0;
      std::vector<double> dwells = seed.dwells;
      for (double& tau : dwells) tau = std::max(tau * factor, 1e-3 * time_scale);
      starts.push_back(param.Encode(seed.waypoints, dwells));
    }
    if (K == max_waypoints && !all_frozen && extremes.size() > 2) {
      // Cycles through the extremes in order and in reverse (the
      // polytope's vertices, or the box's corners in Gray-code order),
      // with K = their number up to 8: discrete rotations, which is how the
      // classical counterexamples (Markus-Yamabe, Vinograd) destabilise.
      std::vector<Eigen::VectorXd> cycle = extremes;
      if (space.kind == ScheduleSpace::Kind::kBox) {
        cycle.clear();
        for (std::size_t g = 0; g < extremes.size(); ++g) cycle.push_back(extremes[g ^ (g >> 1)]);
      }
      if (cycle.size() <= 8) {
        const ScheduleParametrisation ring(space, static_cast<int>(cycle.size()), time_scale);
        const auto ring_objective = growth_objective(ring, true);
        for (int direction = 0; direction < 2; ++direction) {
          for (double scale : {0.25, 1.0, 4.0}) {
            ++report.starts;
            const Eigen::VectorXd z0 = ring.Encode(cycle, std::vector<double>(cycle.size(), scale * time_scale));
            const NelderMeadResult r = NelderMead(ring_objective, z0, 0.3, 4 * options.evaluations_per_start, 1e-9);
            if (std::isfinite(r.value) && -r.value > best_growth) {
              best_growth = -r.value;
              best = ring.Decode(r.x);
              have = true;
            }
          }
          std::reverse(cycle.begin(), cycle.end());
        }
      }
    }
    for (const Eigen::VectorXd& z0 : starts) {
      ++report.starts;
      const NelderMeadResult r = NelderMead(objective, z0, 0.3, options.evaluations_per_start, 1e-9);
      if (std::isfinite(r.value) && -r.value > best_growth) {
        best_growth = -r.value;
        best = param.Decode(r.x);
        have = true;
      }
    }
    if (options.progress) {
      std::ostringstream line;
      line << "falsify: " << K << " waypoint" << (K == 1 ? "" : "s") << " done, " << report.starts << " starts, "
           << report.evaluations << " evaluations, best growth "
           << (have ? FormatNumber(best_growth) : std::string("none")) << " 1/s";
      options.progress(line.str());
    }
  }

  report.growth_rate_magnus = best_growth;
  if (!have) {
    report.summary = "no admissible schedule was evaluated";
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  }
  // Confirmation with CVODE: the monodromy matrix, then x(t) over the horizon.
  IntegrationStatus sim_status = IntegrationStatus::kSuccess;
  auto confirm = [&](const PeriodicSchedule& candidate, FloquetResult* confirmed, double* t_end_out) {
    *confirmed = FloquetCvode(A, candidate, options.cvode);
    report.schedule = candidate;
    report.multipliers = confirmed->multipliers;
    report.growth_rate = confirmed->ok ? confirmed->growth_rate : std::numeric_limits<double>::quiet_NaN();
    const Eigen::Index n = A.rows();
    report.horizon = options.horizon > 0.0 ? options.horizon : 10.0 * (candidate.period > 0.0 ? candidate.period : time_scale);
    report.trajectory = candidate.Corners(report.horizon);
    // The dominant Floquet mode z0 = v (v the monodromy's top eigenvector),
    // simulated as its real and imaginary parts: |z(kT)| = |lambda|^k |z0|
    // exactly, so the simulated growth is the mode's, with neither the
    // transient of a generic start nor the beat of a real start in a complex
    // mode (which over a short horizon can show growth when the mode
    // decays, issue 24 item 9).
    Eigen::VectorXcd z0 = Eigen::VectorXcd::Ones(n);
    if (confirmed->ok) {
      Eigen::EigenSolver<Eigen::MatrixXd> eig(confirmed->monodromy);
      Eigen::Index top = 0;
      eig.eigenvalues().cwiseAbs().maxCoeff(&top);
      z0 = eig.eigenvectors().col(top);
    }
    z0.normalize();
    // Integrated as w = exp(-gamma t) z, w' = (A - gamma I) w with gamma the
    // Floquet growth: |w| stays near 1, so CVODE's absolute tolerance never
    // dominates a state that has decayed (or grown) by e^40 over the horizon.
    const double gamma = std::isfinite(report.growth_rate) ? report.growth_rate : 0.0;
    Eigen::VectorXd x0(2 * n);
    x0 << z0.real(), z0.imag();
    const std::vector<PeriodicSchedule::Segment> pieces = candidate.SegmentsUntil(report.horizon);
    std::vector<double> times{0.0};
    for (const PeriodicSchedule::Segment& s : pieces) times.push_back(s.start + s.duration);
    OdeSystem system;
    system.size = static_cast<std::size_t>(2 * n);
    std::size_t current = 0;
    system.begin_interval = [&](std::size_t k) { current = k; };
    system.rhs = [&](double t, const double* x, double* xdot) {
      Eigen::MatrixXd a = A.Evaluate(SegmentPoint(pieces[current], t));
      a.diagonal().array() -= gamma;
      Eigen::Map<const Eigen::MatrixXd> xs(x, n, 2);
      Eigen::Map<Eigen::MatrixXd>(xdot, n, 2).noalias() = a * xs;
    };
    system.jacobian = [&](double t, const double*, double* jac) {
      Eigen::Map<Eigen::MatrixXd> j(jac, 2 * n, 2 * n);
      j.setZero();
      Eigen::MatrixXd a = A.Evaluate(SegmentPoint(pieces[current], t));
      a.diagonal().array() -= gamma;
      j.topLeftCorner(n, n) = a;
      j.bottomRightCorner(n, n) = a;
    };
    const OdeResult sim = SolveOde(system, x0, times, options.cvode);
    // [t, |x|, x...] of the real part (a real solution of x' = A x).
    const Eigen::MatrixXd both = sim.Table(times);
    report.states.resize(both.rows(), n + 2);
    for (Eigen::Index k = 0; k < both.rows(); ++k) {
      const double scale = std::exp(gamma * both(k, 0));
      report.states(k, 0) = both(k, 0);
      report.states.row(k).tail(n) = scale * both.row(k).segment(2, n);
      report.states(k, 1) = report.states.row(k).tail(n).norm();
    }
    // Over whole periods (|Re z| oscillates within one; |z| need not be
    // monotone within one either).
    double t_end = times[sim.states.size() - 1];
    std::size_t k_end = sim.states.size() - 1;
    if (candidate.period > 0.0) {
      const double whole = std::floor(t_end / candidate.period + 1e-9) * candidate.period;
      for (std::size_t k = 0; k < sim.states.size(); ++k) {
        if (std::abs(times[k] - whole) <= 1e-9 * std::max(1.0, whole)) k_end = k;
      }
      t_end = times[k_end];
    }
    report.simulated_growth_rate = t_end > 0.0 ? gamma + std::log(sim.states[k_end].norm()) / t_end : 0.0;
    // Floquet growth from a monodromy computed to rtol is only resolved to
    // about rtol / period: below that a "positive" growth is rounding.
    const double resolution = candidate.period > 0.0 ? 100.0 * options.cvode.rtol / candidate.period : 0.0;
    report.found = confirmed->ok && sim.status == IntegrationStatus::kSuccess &&
                   report.growth_rate > options.growth_tolerance + resolution && report.simulated_growth_rate > 0.0;

    *t_end_out = t_end;
    sim_status = sim.status;
  };
  FloquetResult confirmed;
  double t_end = 0.0;
  confirm(best, &confirmed, &t_end);
  // A seed found at a lower rate is a destabilising schedule here too: when
  // the search's best (by the optimiser's estimate) is not confirmed, the
  // best seed is (its confirmation is the one that succeeded there).
  if (!report.found && !kept.empty()) {
    const PeriodicSchedule* top = nullptr;
    double top_growth = -std::numeric_limits<double>::infinity();
    for (const PeriodicSchedule& k : kept) {
      const FloquetResult f = FloquetMagnus(A, k, max_step);
      if (f.ok && f.growth_rate > top_growth) {
        top_growth = f.growth_rate;
        top = &k;
      }
    }
    if (top != nullptr) {
      const FalsifyReport unconfirmed = report;
      const FloquetResult unconfirmed_floquet = confirmed;
      const double unconfirmed_t_end = t_end;
      const IntegrationStatus unconfirmed_status = sim_status;
      confirm(*top, &confirmed, &t_end);
      if (!report.found) {
        // Neither: report the search's own best.
        report = unconfirmed;
        confirmed = unconfirmed_floquet;
        t_end = unconfirmed_t_end;
        sim_status = unconfirmed_status;
      }
    }
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ostringstream s;
  s << (report.found ? "destabilising schedule found" : "no destabilising schedule found") << ": growth rate "
    << FormatNumber(report.growth_rate) << " 1/s (Floquet, CVODE; optimiser " << FormatNumber(report.growth_rate_magnus)
    << "; simulation " << FormatNumber(report.simulated_growth_rate) << " over " << FormatNumber(t_end) << " s), "
    << report.schedule.waypoints.size() << " waypoint" << (report.schedule.waypoints.size() == 1 ? "" : "s") << ", period "
    << FormatNumber(report.schedule.period) << " s; " << report.evaluations << " evaluations from " << report.starts << " starts";
  if (!confirmed.ok) s << "; confirmation failed: " << confirmed.error;
  if (sim_status != IntegrationStatus::kSuccess) s << "; simulation failed: " << ToString(sim_status);
  if (space.dims() == 0) {
    s << "; the model has no parameters (A is constant), so every schedule is constant";
  } else if (all_frozen) {
    s << "; every coordinate frozen (rate 0), so every admissible schedule is constant";
  }
  if (confirmed.ok && sim_status == IntegrationStatus::kSuccess &&
      (report.simulated_growth_rate > 0.0) != (report.growth_rate > 0.0) &&
      std::abs(report.simulated_growth_rate - report.growth_rate) > 1e-6 * std::max(1.0, std::abs(report.growth_rate))) {
    s << "; the simulated and Floquet growth differ in sign (integration error: tighten the CVODE tolerances)";
  }
  report.summary = s.str();
  return report;
}

FalsifyReport FalsifyModel(const LpvModel& model, const FalsifyOptions& options) {
  const ScheduleSpace space = ScheduleSpace::FromModel(model, options.rate);
  const MatrixFunctionPtr A = model.scheduling() == LpvModel::Scheduling::kSimplex
                                  ? WeightFunction(model.a(), model.n_vertices())
                                  : MakeFunction(model.a(), model.parameters().size());
  return Falsify(*A, space, options);
}

}  // namespace lpv
