// The options of a certification (CertifyOptions) and the limits and
// resolution every certification strategy shares: the dispatcher
// (certify.h) and the strategies it chooses (box_polya.h,
// simplex_lyapunov.h, certify_scaling.h) include this header, never each
// other's.
#ifndef LPV_ANALYSIS_CERTIFY_OPTIONS_H_
#define LPV_ANALYSIS_CERTIFY_OPTIONS_H_

#include <string>

#include "lpv/analysis/frozen_analysis.h"
#include "lpv/analysis/lyapunov_basis.h"
#include "lpv/analysis/whole_set_check.h"
#include "lpv/lmi/lmi_solver.h"
#include "lpv/lmi/verdict.h"

namespace lpv {

/// The resolution of stability verdicts: in the scale-free form of a
/// certification, a Lyapunov function whose condition ratio is below it is
/// what "feasible" means, and an infeasibility certificate must exclude all
/// of them (file comment).
constexpr double kStabilityResolution = 1e10;

/// VerdictOptions with min_certified_radius = kStabilityResolution.
VerdictOptions StabilityVerdictOptions();

/// Default of CertifyOptions::max_lmi_scalars (n = 50 states with a constant
/// P: 1275 scalars).
constexpr long kDefaultMaxLmiScalars = 1300;

/// Throws InputError (source "certify") when an LMI of `scalars` decision
/// scalars (`what`: "constant P of 60 states") exceeds options'
/// max_lmi_scalars, with the estimate and what to do instead.
void CheckLmiSize(double scalars, const std::string& what, long max_scalars);

/// Largest number of sampled LMI blocks (samples x rate vertices) of a box
/// certification: beyond it the problem is refused before it is built.
constexpr double kMaxLmiBlocks = 100000;

/// Largest number of enumerated rate vertices of a polytope (kAuto): 8, so
/// that N <= 4 vertices (2, 6 and 6 rate vertices) are enumerated exactly.
/// (The timings behind 8: docs/benchmarks.md, "Figures behind defaults".)
constexpr double kMaxEnumeratedRateVertices = 8;
/// Largest number of Polya coefficient conditions of a polytope
/// certification: beyond it the problem is refused (InputError) with the
/// reason and the alternatives.
constexpr double kMaxPolyaConditions = 20000;

/// Options of Certify (defaults here only).
struct CertifyOptions {
  LyapunovClass lyapunov;       ///< default constant
  double decay_rate = 0.0;      ///< alpha >= 0 [1/s]
  double condition_bound = 1e4; ///< kappa > 1 of the margin form
  /// Least number of sample points per axis when a parameter has no grid
  /// (equally spaced over its range; a given grid is used as it is).
  int min_axis_samples = 5;
  /// LMI solves with added samples before giving up (>= 1).
  int max_rounds = 12;
  /// Largest number of decision scalars of one LMI (the P_k's entries and
  /// any slack): the solver's Newton systems are dense in them, so the time
  /// per iteration grows like their cube (docs/benchmarks.md, "Figures
  /// behind defaults in the code"). A larger problem is
  /// refused before it is built (InputError naming the size and the
  /// alternatives); a constant A of any size is decided by the Lyapunov
  /// equation instead.
  long max_lmi_scalars = kDefaultMaxLmiScalars;
  /// Certify and CertifyModel also certify the next poorer class
  /// (PoorerClass: poly:G -> poly:G-1 -> affine -> constant, basis ->
  /// constant), recursively, and report its certificate when it certifies a
  /// higher decay rate (or where the class's own does not): its P is one of
  /// this class too, so a richer class never reports a worse certified
  /// figure than a poorer one. Off: the class alone (for comparisons).
  bool nested_classes = true;
  /// Polya order d >= 0: of a parameter-dependent P on a polytope
  /// (simplex_lyapunov.h), or the degree elevation of the box conditions
  /// (box_polya.h) when box_conditions is kPolya; otherwise unused.
  int polya_order = 0;
  /// How a box model is certified over the whole set: kRefinement (sample
  /// points, then the cell refinement of whole_set_check.h; any A), or
  /// kPolya (Bernstein coefficient conditions of box_polya.h; polynomial A
  /// and the constant, affine and poly:G classes only, no sampling).
  enum class BoxConditions { kRefinement, kPolya };
  BoxConditions box_conditions = BoxConditions::kRefinement;
  /// How the rate term of a parameter-dependent P on a polytope enters:
  /// kVertices enumerates the rate vertices (exact, but their number grows
  /// like N 2^N / sqrt(N)), kSlack bounds it by slack matrices (2N
  /// conditions, sufficient), kAuto uses the vertices up to
  /// kMaxEnumeratedRateVertices of them and the slack above.
  enum class SimplexRateTerm { kAuto, kVertices, kSlack };
  SimplexRateTerm simplex_rate_term = SimplexRateTerm::kAuto;
  /// Solver options. solve.warm_start, when set and of the size of the
  /// margin form's decision vector, starts the first margin solve there (it
  /// is never passed to the feasibility form).
  LmiSolveOptions solve;
  /// Verdict tolerances; min_certified_radius is the resolution (file
  /// comment).
  VerdictOptions verdict = StabilityVerdictOptions();
  WholeSetCheckOptions whole_set;
  FrozenAnalysisOptions frozen;
  /// Throws InputError (source "certify options") for invalid values.
  void Check() const;
};

}  // namespace lpv

#endif  // LPV_ANALYSIS_CERTIFY_OPTIONS_H_
