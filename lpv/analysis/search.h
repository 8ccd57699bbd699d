// Searches over certification (§6.2, docs/design.md "Exploring admissible
// scheduling rates"): the largest rate bound, the largest range scaling of a
// parameter about its nominal value, or the largest decay rate for which
// Certify gives `feasible`, reported as a bracket [certified, not certified].
//
// The certified end is proven (a whole-set certificate at that value); the
// other end is only "not certified" (infeasible or unknown for the class at
// that value), not a proof that the loop fails there: `lpv falsify` gives
// that side (issue 5).
//
// Procedure: evaluate a start value; double it while certified (or halve it
// while not), then bisect until the bracket is within `tolerance`
// (relative to its upper end) or the evaluation budget is spent.
// Certification is monotone in each of these values for a fixed class and
// sample set (a certificate for a larger rate box, range or decay works for
// a smaller one), which is what makes bisection valid.
#ifndef LPV_ANALYSIS_SEARCH_H_
#define LPV_ANALYSIS_SEARCH_H_

#include <functional>
#include <string>
#include <vector>

#include "lpv/analysis/certify.h"
#include "lpv/analysis/matrix_function.h"
#include "lpv/core/progress.h"
#include "lpv/model/lpv_model.h"

namespace lpv {

/// What is searched.
struct SearchTarget {
  enum class Kind {
    kRate,       ///< nu with |rho_j'| <= nu for every parameter
    kRateOf,     ///< nu with |rho_NAME'| <= nu, the others as given
    kRangeOf,    ///< s: NAME in [nom - s (nom - min), nom + s (max - nom)]
    kDecay,      ///< the decay rate alpha [1/s]
  };
  Kind kind = Kind::kRate;
  std::string parameter;  ///< NAME for kRateOf / kRangeOf

  /// Parses "rate", "rate:NAME", "range:NAME" or "decay". Throws InputError
  /// (source `source`, field "over") otherwise.
  static SearchTarget Parse(const std::string& text, const std::string& source = "search");
  std::string ToString() const;
};

/// Options of SearchModel (defaults here only).
struct SearchOptions {
  CertifyOptions certify;
  /// Stop when upper - lower <= tolerance * upper (0 < tolerance < 1).
  double tolerance = 1e-3;
  /// Largest number of Certify calls.
  int max_evaluations = 40;
  /// Largest value tried when growing (rates and range scalings; the decay
  /// rate is bounded by the slowest frozen mode instead).
  double upper_limit = 1e4;
  /// Start each certification's margin solve at the previous one's solution
  /// (same decision variables; the Ipopt backend uses it, CSDP ignores it).
  /// Used for rate and decay searches, whose samples stay put; not for range
  /// searches (their samples move with the range).
  bool warm_start = true;
  /// Receives a line per certification ("search rate: 3 evaluations, 0.5
  /// feasible, bracket [0.5, 1]"); empty: silent.
  ProgressSink progress;
  /// Throws InputError (source "search options") for invalid values.
  void Check() const;
};

/// One Certify call of a search.
struct SearchEvaluation {
  double value = 0.0;
  Verdict verdict = Verdict::kUnknown;
  double margin = 0.0;
  double seconds = 0.0;
  int solves = 0;  ///< LMI solver calls of this certification
};

/// The outcome of a search.
struct SearchResult {
  SearchTarget target;
  /// Largest certified value (the bracket's lower end); has_certified false
  /// when no value tried was certified.
  bool has_certified = false;
  double certified = 0.0;
  /// Smallest value tried that was not certified (the bracket's upper end);
  /// has_not_certified false when every value tried up to the limit was.
  bool has_not_certified = false;
  double not_certified = 0.0;
  int evaluations = 0;  ///< certifications (values tried)
  int solves = 0;       ///< LMI solver calls over all evaluations
  /// A rate search with a constant P: the verdict is the same at every rate
  /// (one evaluation); when certified, `certified` is upper_limit and every
  /// rate is certified; when not, the bracket is [none, 0].
  bool rate_independent = false;
  std::vector<SearchEvaluation> history;  ///< in evaluation order
  /// The report at the largest certified value (verdict feasible), or at
  /// the last evaluation when none was certified.
  CertifyReport best;
  std::string summary;  ///< one line
};

/// The generic bracket-and-bisect over a monotone predicate: `certify(v)`
/// for v in [lower_limit, upper_limit], starting at `start` (in the range).
/// `lower_limit` is tried exactly when halving reaches it. Throws
/// InputError for an invalid range or options.
SearchResult BracketSearch(const std::function<CertifyReport(double)>& certify, double start,
                           double lower_limit, double upper_limit, const SearchOptions& options);

/// Searches `target` for a model (parameters model: every kind; polytope:
/// kRate, the bound on every |alpha_i'| (simplex_rate), and kDecay;
/// InputError otherwise). Rates start at the parameter's own
/// bound (1 when it has none) and range scalings at 1; a gridded A has no
/// data outside its grid, so its range scaling is capped at 1. Throws
/// InputError for an unknown parameter name or invalid options.
SearchResult SearchModel(const LpvModel& model, LmiSolver& solver, const SearchTarget& target,
                         const SearchOptions& options);

/// The same over a MatrixFunction A and a parameter set (as Certify).
SearchResult Search(const MatrixFunction& A, const ParameterSet& parameters, LmiSolver& solver,
                    const SearchTarget& target, const SearchOptions& options,
                    bool vertex_convexity = false);

}  // namespace lpv

#endif  // LPV_ANALYSIS_SEARCH_H_
