// Certification of dx/dt = A(rho) x over the whole parameter set at the
// parameters' rate bounds (§6, §9.1): the driver behind `lpv certify`.
//
//  1. Frozen check on a dense grid (frozen_analysis.h): necessary.
//  2. The Lyapunov LMI of the chosen class at sample points and rate
//     vertices (lyapunov_lmi.h), solved by an LmiSolver, its answer
//     verified independently (lpv/lmi/verdict.h): the margin form first;
//     when its margin is not positive, the homogeneous feasibility form,
//     whose verified infeasibility certificate proves that no Lyapunov
//     function of the class exists.
//  3. The whole-set check of the returned P (whole_set_check.h): cell
//     refinement with rigorous Lipschitz bounds. Points where it fails are
//     added to the samples and the LMI is solved again (constraint
//     generation between grid points), up to max_rounds times.
//
// Every path first puts the problem in its scale-free form
// (problem_scaling.h: states balanced by a diagonal D, time scaled by
// sigma, both powers of two, so that the scaled problem is exactly the
// original one in other units) and solves and checks there; the report
// gives P in the original coordinates and every rate in 1/s.
//
// Verdicts: feasible only when a P passed step 3 over the whole box (or,
// for a constant P and an A that is affine on a polytope or multi-affine on
// the box, at every vertex, which covers the set by convexity); infeasible
// only with a verified certificate at the samples (which are part of the
// set, so no function of the class exists up to the certificate's radius:
// none whose scale ratio ||P|| / min(lambda_min(P), lambda_min(-Vdot)) is
// below the radius, at least 1e6, reported as infeasibility_radius; see
// lyapunov_lmi.h); unknown otherwise. Each report names the kind of
// guarantee.
//
// A constant A (an LTI loop) is decided first by the Lyapunov equation
// (lyapunov_equation.h, O(n^3)): when A + alpha I is Hurwitz its solution is
// verified like any P and the verdict is feasible; otherwise the LMIs
// decide.
//
// Resolution: an infeasibility certificate excludes only the Lyapunov
// functions whose condition ratio (||P|| / min(lambda_min(P),
// lambda_min(-Vdot)) in the scaled problem, see CertifyReport) is below
// R = verdict.min_certified_radius (kStabilityResolution, 1e10), so a
// verified P whose ratio is
// above R is not reported as feasible either: the verdict is then unknown
// with `marginal` set (a Lyapunov function exists, but stability holds by
// a relative margin below 1 / R, at the resolution of double precision).
// So two backends can never give contradicting verified verdicts: a
// feasible P has a ratio below R and every accepted certificate excludes
// all such P.
#ifndef LPV_ANALYSIS_CERTIFY_H_
#define LPV_ANALYSIS_CERTIFY_H_

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lpv/analysis/frozen_analysis.h"
#include "lpv/analysis/lyapunov_basis.h"
#include "lpv/analysis/matrix_function.h"
#include "lpv/analysis/problem_scaling.h"
#include "lpv/analysis/whole_set_check.h"
#include "lpv/lmi/lmi_solver.h"
#include "lpv/lmi/verdict.h"
#include "lpv/model/lpv_model.h"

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
/// Measured on the report's 6-state polytopes (Ipopt): 5 vertices, 30 rate
/// vertices, 1.9 s enumerated against 0.45 s with the slack bound (decay
/// rate 0.7183 against 0.7121); 6 vertices, 20 rate vertices, 8.4 s
/// against 0.6 s.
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
  /// per iteration grows like their cube (measured: 820 scalars, n = 40 with
  /// a constant P, 8 s; 1830, n = 60, 70 s and 850 MB). A larger problem is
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

/// The rate term of a parameter-dependent P on a polytope bounded by slack
/// matrices instead of enumerated at the rate vertices (simplex_lyapunov.h):
/// with Q(alpha), Z(alpha) and X_j(alpha) homogeneous of degree g - 1
/// (exponents of HomogeneousExponents(N, g - 1)), X_j >= +-(dP/dalpha_j - Q)
/// and Z >= sum_j X_j on the simplex give dP/dt <= nu Z for every
/// admissible rate.
struct SimplexRateSlack {
  double nu = 0.0;                           ///< the bound on |alpha_i'| [1/s]
  std::vector<Eigen::MatrixXd> Q;            ///< one per exponent
  std::vector<Eigen::MatrixXd> Z;            ///< one per exponent
  std::vector<std::vector<Eigen::MatrixXd>> X;  ///< X[j][m], j over the N vertices
};

/// What a feasible verdict covers.
enum class CertificateGuarantee {
  kWholeSetRefinement,  ///< every point of the box: cell refinement closed
  kWholeSetConvexity,   ///< every point: vertex conditions and convexity
  kWholeSetPolya,       ///< every point of the simplex: Polya coefficient conditions
  kWholeSetBoxPolya,    ///< every point of the box: Bernstein (Polya) coefficient conditions
  kSamplesOnly,         ///< only the sample points (the verdict is then unknown)
  kNone,                ///< no certificate
};
/// "whole-set (cell refinement)", "whole-set (vertex convexity)",
/// "whole-set (Polya coefficients)", "whole-set (Bernstein coefficients on
/// the box)", "sample points only", "none".
const char* CertificateGuaranteeName(CertificateGuarantee g);

/// The outcome of Certify.
struct CertifyReport {
  Verdict verdict = Verdict::kUnknown;
  CertificateGuarantee guarantee = CertificateGuarantee::kNone;
  /// Feasible: alpha + margin / (2 p_max), a certified exponential decay
  /// rate of |x| in the metric of P [1/s] (coordinate-free: the figure to
  /// compare between classes and backends). 0 otherwise.
  double certified_decay_rate = 0.0;
  /// Feasible: certified_decay_rate / scaling.reference_rate, the decay
  /// rate in units of A's own rate: the same for A and cA. 0 otherwise.
  double scale_free_margin = 0.0;
  /// Feasible: certified lower bound of lambda_min(-(A'P + PA + 2 alpha P +
  /// dP/dt)) over the set and the rates [1/s], with p_min I <= P <= p_max I
  /// over the set, both in the scaled state coordinates z = D^{-1} x (P
  /// normalised by P <= I at the samples when the margin form found it, by
  /// P >= I when the feasibility form did). 0 otherwise.
  double margin = 0.0;
  double p_min = 0.0, p_max = 0.0;
  /// A verified P (feasible or marginal): ||x_P||_2 / min(p_min, margin /
  /// sigma), x_P the P_k's entries (upper triangles) in the scaled problem:
  /// the norm of the point that P gives in the feasibility form (P >= I,
  /// -Vdot >= I), which an infeasibility certificate of radius R excludes
  /// when it is below R. NaN otherwise.
  double condition_ratio = 0.0;
  /// A P passed the whole-set check but its condition_ratio is at least
  /// verdict.min_certified_radius: the verdict is unknown (see the file
  /// comment), margin and certified_decay_rate are 0, and these keep the
  /// figures of that P.
  bool marginal = false;
  double marginal_decay_rate = 0.0;
  /// The margin-form optimum t* of the last solve [1/s] (NaN when not
  /// solved).
  double lmi_margin = 0.0;
  /// The scale-free form the problem was solved and checked in.
  ProblemScaling scaling;
  /// A is constant and Hurwitz: P solves the Lyapunov equation (no LMI was
  /// solved; lyapunov_equation.h). The verdict is then exact (Lyapunov's
  /// theorem), so the resolution rule does not apply.
  bool lyapunov_equation = false;
  /// What was certified, for the summary: "affine P", "affine homogeneous P
  /// on the simplex, Polya order 0", ...
  std::string method;
  /// Unknown or infeasible: what the verdict rests on (one phrase; may be
  /// empty).
  std::string note;
  /// Infeasible: the verified certificate, one matrix per LMI of the
  /// feasibility form at `samples` (BuildLyapunovLmi kFeasibility, in the
  /// scaled problem), so that an evidence package can be re-checked.
  std::vector<Eigen::MatrixXd> infeasibility_certificate;
  FrozenAnalysis frozen;
  LyapunovClass lyapunov;
  LyapunovBasis basis;
  /// The certificate's P_k (feasible or marginal), in the original state
  /// coordinates: V = x' P(rho) x.
  std::vector<Eigen::MatrixXd> P;
  /// Part of a polytope certificate whose rate term was bounded by slack
  /// matrices (has_rate_slack; the matrices in the original coordinates,
  /// like P).
  bool has_rate_slack = false;
  SimplexRateSlack rate_slack;
  std::vector<Eigen::VectorXd> samples;
  std::vector<Eigen::VectorXd> rate_vertices;
  std::vector<std::string> parameter_names;
  /// The initial sample axes (per parameter; the whole-set check's first
  /// partition); empty for a polytope.
  std::vector<std::vector<double>> axes;
  /// Box Polya conditions: the number of Bernstein coefficient LMIs (P's
  /// and the derivative condition's over all rate vertices); 0 otherwise.
  std::size_t bernstein_coefficients = 0;
  int rounds = 0;  ///< LMI rounds (sample sets)
  int solves = 0;  ///< LMI solver calls
  double solve_seconds = 0.0;
  WholeSetCheck whole_set;        ///< last whole-set check (when run)
  /// The margin form's solution of the last round (a warm start for the
  /// next certification of a problem with the same decision variables, as
  /// in a bisection; null when not solved).
  std::shared_ptr<const LmiSolution> margin_solution;
  VerdictReport lmi_verdict;      ///< verification of the last solve
  SolverStatus solver_status = SolverStatus::kNotSet;
  std::string solver;
  std::string summary;  ///< one line
};

/// The class whose functions a class contains, one step down
/// (poly:G -> poly:G-1 (G > 2), poly:2 -> affine, affine, poly:1 and basis
/// -> constant); none for the constant class.
std::optional<LyapunovClass> PoorerClass(const LyapunovClass& c);

/// `certify` for options' class and, with options.nested_classes, for the
/// poorer classes (recursively): the report with the highest certified decay
/// rate, named as the requested class (its basis and method say which P it
/// is). Solve counts and times add up.
CertifyReport CertifyNested(const std::function<CertifyReport(const CertifyOptions&)>& certify,
                            const CertifyOptions& options);

/// Certifies A over the box of `parameters` (A.dims() == parameters.size()),
/// with rates from `parameters`. `vertex_convexity`: the caller asserts that
/// A is multi-affine in rho (then a constant P needs only the box corners).
/// Throws InputError for invalid options or a size mismatch.
CertifyReport Certify(const MatrixFunction& A, const ParameterSet& parameters, LmiSolver& solver,
                      const CertifyOptions& options, bool vertex_convexity = false);

/// Certifies a model's A: a polytope (constant class by vertex convexity;
/// affine and poly:G by the Polya relaxation of simplex_lyapunov.h), a
/// constant A, or a polynomial/gridded A over the model's parameters (with
/// options.box_conditions kPolya: by box_polya.h, which throws InputError
/// for a model or class it does not take).
CertifyReport CertifyModel(const LpvModel& model, LmiSolver& solver, const CertifyOptions& options);

/// The vertex check of a constant P (vertex convexity): P > 0 and
/// -(A'P + PA + 2 decay P) > 0 at every vertex, each proven by
/// PositiveDefiniteBound (symmetric_eigen.h) with the rounding of forming
/// the matrix, gamma_(2n+3) (|A'||P| + |P||A| + 2 decay |P|), as its error;
/// margin = the smallest rigorous lower bound of lambda_min over the
/// vertices, p_min = P's, p_max = P's largest eigenvalue.
struct VertexCheck {
  bool passed = false;
  double margin = 0.0;
  double p_min = 0.0;
  double p_max = 0.0;
};
VertexCheck CheckAtVertices(const MatrixFunction& A, const std::vector<Eigen::VectorXd>& vertices,
                            const Eigen::MatrixXd& P, double decay);

/// True for a constant matrix, or a polynomial of degree <= 1 in each
/// parameter separately (cross terms allowed): then A'P + PA with a constant
/// P is multi-affine, and its smallest eigenvalue is smallest at a corner.
bool IsMultiAffine(const ParameterMatrix& a);

}  // namespace lpv

#endif  // LPV_ANALYSIS_CERTIFY_H_
