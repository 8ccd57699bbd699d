// Rate brackets (issue 5 item 2): for each Lyapunov class the largest rate
// bound the certification proves (search.h, `--over rate`), and the
// smallest rate bound at which the falsifier finds a destabilising schedule
// (falsifier.h): the loop's true admissible rate lies between the largest
// certified and the smallest falsified rate. A certified rate at or above a
// falsified one would contradict a certificate (a proof of decay along
// every admissible schedule): `consistent` reports it, and the tests treat
// it as a bug.
//
// The falsifier first runs at the largest certified rate (where it must
// find nothing), or, when no rate is certified, at rate 0: a loop that is
// unstable for some frozen parameter is falsified at 0 and the search ends
// there (without it the halving below would run the falsifier at ever
// slower schedules, whose periods grow like 1/nu). The falsified end is then searched like the certified one: from twice the
// largest certified rate (1 when none), doubling while nothing is found and
// halving (not below the largest certified rate) while something is, then
// bisecting between the largest rate without a counterexample and the
// smallest with one, to `tolerance`. Rates are |rho_j'| <= nu for every
// parameter, or |alpha_i'| <= nu for a polytope's weights, in both searches.
// A rate is never tried twice, and a destabilising schedule found at a rate
// seeds the falsifier at every higher rate (FalsifyOptions::seeds), where it
// is still admissible: so once a rate is falsified, every higher rate tried
// is too, and the bracket never contradicts itself.
#ifndef LPV_FALSIFY_RATE_BRACKETS_H_
#define LPV_FALSIFY_RATE_BRACKETS_H_

#include <string>
#include <vector>

#include "lpv/analysis/search.h"
#include "lpv/falsify/falsifier.h"

namespace lpv {

/// Options of RateBrackets* (defaults here only).
struct RateBracketOptions {
  /// Classes certified (default constant, affine, poly:2).
  std::vector<LyapunovClass> classes;
  /// The certification searches (their target is set to "rate").
  SearchOptions search;
  /// The falsifier (its rate is set per evaluation).
  FalsifyOptions falsify;
  /// Falsified-rate search: stop when found - not_found <= tolerance * found.
  double tolerance = 0.02;
  double upper_limit = 1e4;
  int max_evaluations = 30;
  /// Receives a line per certification and per falsifier run; empty:
  /// silent.
  ProgressSink progress;
  /// Throws InputError for values outside their ranges.
  void Check() const;
};

/// One falsifier run of the falsified-rate search.
struct FalsifyEvaluation {
  double rate = 0.0;
  bool found = false;
  double growth_rate = 0.0;
  double seconds = 0.0;
};

struct RateBracketReport {
  std::vector<SearchResult> certified;  ///< one per class, in order
  /// The smallest rate at which a destabilising schedule was found.
  bool has_falsified = false;
  double falsified = 0.0;
  /// The largest rate tried below it without one (or the largest tried).
  bool has_not_falsified = false;
  double not_falsified = 0.0;
  std::vector<FalsifyEvaluation> falsify_history;
  FalsifyReport falsified_report;  ///< at `falsified` (when found)
  /// No certified rate at or above a falsified one.
  bool consistent = true;
  std::string summary;
};

/// Brackets for x' = A(rho) x over `parameters` (A as in Search).
RateBracketReport RateBrackets(const MatrixFunction& A, const ParameterSet& parameters, LmiSolver& solver,
                               const RateBracketOptions& options, bool vertex_convexity = false);
/// Brackets for a model (box or polytope).
RateBracketReport RateBracketsModel(const LpvModel& model, LmiSolver& solver, const RateBracketOptions& options);

}  // namespace lpv

#endif  // LPV_FALSIFY_RATE_BRACKETS_H_
