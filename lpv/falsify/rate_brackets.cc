#include "lpv/falsify/rate_brackets.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <sstream>

#include "lpv/core/error.h"

namespace lpv {

namespace {

std::vector<LyapunovClass> DefaultClasses() {
  return {LyapunovClass::Parse("constant"), LyapunovClass::Parse("affine"), LyapunovClass::Parse("poly:2")};
}

using FalsifyAt = std::function<FalsifyReport(double, const std::vector<PeriodicSchedule>&)>;

// The falsified-rate search over `falsify(nu, seeds)` (see the header).
void SearchFalsified(const FalsifyAt& falsify, double floor, const RateBracketOptions& o, RateBracketReport* report) {
  // Destabilising schedules and the rates they were found at: each stays
  // admissible at every higher rate, where it seeds the falsifier, so that
  // the falsified side of the bracket is monotone.
  std::vector<std::pair<double, PeriodicSchedule>> found_at;
  auto run = [&](double nu) {
    // A rate already tried is not tried again.
    for (const FalsifyEvaluation& e : report->falsify_history) {
      if (e.rate == nu) return e.found;
    }
    std::vector<PeriodicSchedule> seeds;
    for (const auto& [rate, schedule] : found_at) {
      if (rate <= nu) seeds.push_back(schedule);
    }
    const auto start = std::chrono::steady_clock::now();
    FalsifyReport r = falsify(nu, seeds);
    if (r.found) found_at.emplace_back(nu, r.schedule);
    report->falsify_history.push_back(
        {nu, r.found, r.growth_rate, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
    if (o.progress) {
      o.progress("falsifier at " + FormatNumber(nu) + ": " +
                 (r.found ? "destabilising schedule, growth " + FormatNumber(r.growth_rate) + " 1/s"
                          : std::string("none found")) +
                 " (" + FormatNumber(report->falsify_history.back().seconds) + " s; " +
                 std::to_string(report->falsify_history.size()) + " falsifier runs)");
    }
    if (r.found && (!report->has_falsified || nu < report->falsified)) {
      report->has_falsified = true;
      report->falsified = nu;
      report->falsified_report = std::move(r);
    } else if (!r.found && (!report->has_not_falsified || nu > report->not_falsified)) {
      report->has_not_falsified = true;
      report->not_falsified = nu;
    }
    return report->falsify_history.back().found;
  };
  const int budget = o.max_evaluations;
  // At the largest certified rate itself: a counterexample there would
  // contradict a certificate (the consistency check below).
  if (floor > 0.0) {
    run(floor);
  } else if (run(0.0)) {
    return;  // frozen unstable: falsified at rate 0
  }
  double nu = floor > 0.0 ? std::min(2.0 * floor, o.upper_limit) : std::min(1.0, o.upper_limit);
  bool found = run(nu);
  // Grow while nothing is found; shrink (not below the certified floor)
  // while something is.
  while (!found && nu < o.upper_limit && static_cast<int>(report->falsify_history.size()) < budget) {
    nu = std::min(2.0 * nu, o.upper_limit);
    found = run(nu);
  }
  while (found && static_cast<int>(report->falsify_history.size()) < budget) {
    const double next = 0.5 * nu;
    if (next <= floor || next < 1e-9) break;
    nu = next;
    found = run(nu);
  }
  if (!report->has_falsified) return;
  double lo = report->has_not_falsified && report->not_falsified < report->falsified ? report->not_falsified : floor;
  while (static_cast<int>(report->falsify_history.size()) < budget &&
         report->falsified - lo > o.tolerance * report->falsified) {
    const double mid = 0.5 * (lo + report->falsified);
    if (!run(mid)) lo = std::max(lo, mid);
  }
  // The largest rate without a counterexample below the falsified one.
  report->has_not_falsified = false;
  for (const FalsifyEvaluation& e : report->falsify_history) {
    if (!e.found && e.rate < report->falsified && (!report->has_not_falsified || e.rate > report->not_falsified)) {
      report->has_not_falsified = true;
      report->not_falsified = e.rate;
    }
  }
}

RateBracketReport Run(const std::function<SearchResult(const SearchOptions&)>& certify, const FalsifyAt& falsify,
                      const RateBracketOptions& options) {
  options.Check();
  RateBracketReport report;
  double floor = 0.0;
  for (const LyapunovClass& c : options.classes.empty() ? DefaultClasses() : options.classes) {
    SearchOptions s = options.search;
    s.certify.lyapunov = c;
    if (options.progress && !s.progress) {
      s.progress = [&options, c](const std::string& line) { options.progress(c.ToString() + ": " + line); };
    }
    report.certified.push_back(certify(s));
    const SearchResult& r = report.certified.back();
    // A class certified at every rate (constant P) says nothing about where
    // falsification starts.
    if (r.has_certified && !(r.rate_independent && r.certified >= s.upper_limit)) floor = std::max(floor, r.certified);
  }
  bool any_rate = false;
  for (const SearchResult& r : report.certified) any_rate = any_rate || (r.rate_independent && r.has_certified);
  if (!any_rate) SearchFalsified(falsify, floor, options, &report);
  std::ostringstream s;
  for (const SearchResult& r : report.certified) {
    s << r.best.lyapunov.ToString() << ": certified "
      << (r.has_certified ? (r.rate_independent ? std::string("any rate") : FormatNumber(r.certified)) : std::string("none"))
      << "; ";
    if (report.has_falsified && r.has_certified && r.certified >= report.falsified) report.consistent = false;
  }
  if (any_rate) {
    s << "falsification skipped (certified at every rate)";
  } else if (report.has_falsified) {
    s << "falsified at " << FormatNumber(report.falsified) << " (growth " << FormatNumber(report.falsified_report.growth_rate)
      << " 1/s)";
    // Falsified at the lowest rate tried: no rate below it was tried.
    if (report.has_not_falsified) s << ", none found at " << FormatNumber(report.not_falsified);
  } else {
    s << "no destabilising schedule found up to " << FormatNumber(report.has_not_falsified ? report.not_falsified : 0.0);
  }
  if (!report.consistent) s << "; INCONSISTENT: a certified rate is at or above a falsified one";
  report.summary = s.str();
  return report;
}

}  // namespace

void RateBracketOptions::Check() const {
  const char* source = "rate bracket options";
  if (!(tolerance > 0.0 && tolerance < 1.0)) ThrowInputError(source, "tolerance", "must be in (0, 1)", FormatNumber(tolerance));
  if (!(upper_limit > 0.0) || !std::isfinite(upper_limit)) {
    ThrowInputError(source, "upper_limit", "must be finite and > 0", FormatNumber(upper_limit));
  }
  if (max_evaluations < 1) ThrowInputError(source, "max_evaluations", "must be >= 1", std::to_string(max_evaluations));
  search.Check();
  falsify.Check();
}

RateBracketReport RateBrackets(const MatrixFunction& A, const ParameterSet& parameters, LmiSolver& solver,
                               const RateBracketOptions& options, bool vertex_convexity) {
  const SearchTarget rate = SearchTarget::Parse("rate");
  return Run([&](const SearchOptions& s) { return Search(A, parameters, solver, rate, s, vertex_convexity); },
             [&](double nu, const std::vector<PeriodicSchedule>& seeds) {
               FalsifyOptions f = options.falsify;
               f.rate = nu;
               f.seeds = seeds;
               return Falsify(A, ScheduleSpace::FromParameters(parameters, nu), f);
             },
             options);
}

RateBracketReport RateBracketsModel(const LpvModel& model, LmiSolver& solver, const RateBracketOptions& options) {
  const SearchTarget rate = SearchTarget::Parse("rate");
  return Run([&](const SearchOptions& s) { return SearchModel(model, solver, rate, s); },
             [&](double nu, const std::vector<PeriodicSchedule>& seeds) {
               FalsifyOptions f = options.falsify;
               f.rate = nu;
               f.seeds = seeds;
               return FalsifyModel(model, f);
             },
             options);
}

}  // namespace lpv
