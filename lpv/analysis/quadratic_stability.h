// Quadratic stability of dx/dt = A(rho) x: one constant Lyapunov matrix P for
// the whole parameter set (§6.1), which then holds for arbitrarily fast
// parameter variation.
//
// Two steps, kept apart so that other condition builders can reuse either:
//  1. ConstantLyapunovPoints: the finite set of frozen points at which
//     A'P + PA < 0 must be checked. For a constant P the left-hand side is
//     affine in A, so the condition at finitely many points covers the whole
//     set when A depends affinely (polytope) or multi-affinely (polynomial of
//     degree <= 1 in each parameter) on the scheduling variables; for a
//     gridded A the points are the grid points and nothing is claimed in
//     between (PointGuarantee::kGridPointsOnly).
//  2. BuildQuadraticStabilityLmi: the LMI problem with a capped margin t,
//     solved by any LmiSolver backend and exported by sdpa_export.h.
#ifndef LPV_ANALYSIS_QUADRATIC_STABILITY_H_
#define LPV_ANALYSIS_QUADRATIC_STABILITY_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "lpv/lmi/lmi_problem.h"
#include "lpv/model/lpv_model.h"

namespace lpv {

/// The state matrix frozen at one point of the scheduling set.
struct FrozenPoint {
  /// "constant", "vertex 2" (1-based), "corner (th1=-1, th3=2)",
  /// "grid (airspeed=40, altitude=3000)": parameter names with values in
  /// shortest round-trip form (FormatNumber).
  std::string name;
  /// The point: parameter values in the model's parameter order, in the
  /// parameters' units (size parameters().size(); empty for a parameterless
  /// model); for a polytope vertex i, the simplex weights alpha = e_i (size
  /// n_vertices()).
  Eigen::VectorXd rho;
  /// A at the point (n x n).
  Eigen::MatrixXd A;
};

/// What a condition that holds at the points proves.
enum class PointGuarantee {
  /// The points are the extreme points of an affine/multi-affine dependence:
  /// a constant P with A_i'P + PA_i < 0 at every point gives the same
  /// inequality at every point of the parameter set (or of the simplex).
  kWholeSet,
  /// Gridded A: the condition holds at the grid points only. Between grid
  /// points A is a multilinear interpolation of the grid values, and nothing
  /// here bounds the LMI there (a constant P that works at the nodes may fail
  /// inside a cell). Not a whole-set certificate.
  kGridPointsOnly,
};

/// The points of ConstantLyapunovPoints with what a condition at them proves.
struct FrozenPointSet {
  std::vector<FrozenPoint> points;  ///< at least one
  PointGuarantee guarantee = PointGuarantee::kWholeSet;
};

/// Lower-case name of a guarantee: "whole-set" or "grid-points-only".
const char* PointGuaranteeName(PointGuarantee guarantee);

/// Largest number of parameters a multi-affine A may depend on in
/// ConstantLyapunovPoints (2^20 corners, about a million LMIs).
inline constexpr int kMaxCornerParameters = 20;

/// The finite set of frozen points at which the constant-P condition
/// A'P + PA < 0 is checked, by the form of the model's A (other matrices are
/// ignored):
///  - constant A: one point "constant" (rho = the nominal values; empty
///    without parameters); kWholeSet;
///  - polytopic A (N vertices): the vertices "vertex 1" .. "vertex N", rho =
///    e_i (simplex weights); kWholeSet, since A'P + PA is affine in alpha;
///  - polynomial A of degree <= 1 in each parameter separately (multi-affine,
///    cross terms such as th1*th3 allowed): the corners of the parameter box
///    [min_j, max_j] over the parameters A depends on (terms with an all-zero
///    coefficient do not count), the other parameters held at their nominal
///    values and left out of the name; 2^k points for k such parameters,
///    first parameter slowest, min before max. kWholeSet: A'P + PA is then
///    affine in each rho_j with the others fixed, so its largest eigenvalue
///    is convex in each rho_j separately and is largest at a corner. A
///    polynomial that depends on no parameter gives one point "constant";
///  - gridded A: every grid point "grid (name=value, ...)", row-major, first
///    parameter slowest (docs/formats.md); kGridPointsOnly (see PointGuarantee).
/// Throws InputError (source `source`, or "LPV model '<name>'" when empty;
/// field "A.affine") when a polynomial A has degree >= 2 in some parameter
/// (the message names the monomial and the parameter: a whole-set condition
/// then needs the Bernstein conditions of box_polya.h or the cell refinement
/// of certify.h, which this vertex LMI does not form), or
/// when it depends on more than kMaxCornerParameters parameters.
FrozenPointSet ConstantLyapunovPoints(const LpvModel& model, const std::string& source = "");

/// Options of BuildQuadraticStabilityLmi (defaults here only).
struct QuadraticStabilityOptions {
  /// alpha >= 0, finite, in 1/s: the exponential decay rate certified when
  /// t* > 0: A'P + PA + 2 alpha P < 0 gives dV/dt <= -2 alpha V for
  /// V = x'Px, hence |x(t)| <= sqrt(kappa) exp(-alpha t) |x(0)|.
  double decay_rate = 0.0;
  /// kappa > 1, finite: bound on the condition number of P (I <= P <= kappa I).
  double condition_bound = 1e4;
  /// True when the options are valid; otherwise false with a message in
  /// *error (when error is not null).
  bool IsValid(std::string* error) const;
};

/// The quadratic-stability LMI problem and the handles of its variables.
struct QuadraticStabilityLmi {
  LmiProblem problem;
  VariableId P;  ///< symmetric n x n, scalars 0 .. n(n+1)/2 - 1
  VariableId t;  ///< scalar margin, the last scalar n(n+1)/2
  /// The point names, in the order of the "lyapunov at <name>" LMIs.
  std::vector<std::string> point_names;
};

/// Builds, for points A_1 .. A_N (N >= 1, all n x n, n >= 1):
///   variables P (symmetric n x n, added first) and t (scalar);
///   LMIs in this order, one block each:
///     "P >= I":             P - I >= 0                          (n x n)
///     "P <= kappa I":       kappa I - P >= 0                    (n x n)
///     "lyapunov at <name>": -(A_i'P + P A_i + 2 alpha P) - t I >= 0,
///                           one per point, in the given order   (n x n)
///     "t <= 1":             1 - t >= 0                          (1 x 1)
///   objective: minimise -t (no constant).
/// The system is quadratically stable at the points with decay rate alpha,
/// with a P of condition number <= kappa, iff the optimum t* > 0 (then every
/// optimal P satisfies A_i'P + PA_i + 2 alpha P <= -t* I < 0). The constraints
/// are homogeneous in (P, t) except for P >= I, P <= kappa I and the cap:
/// t* = min(1, max over I <= P <= kappa I of min_i lambda_min(-(A_i'P + PA_i
/// + 2 alpha P))), so t* saturates at 1 when the condition-bounded problem is
/// comfortably feasible, and t* <= 0 means that no P with condition number
/// <= kappa works (not that none exists with a larger one). The problem is
/// always feasible (P = I with t small enough), so a solver reports t*
/// rather than infeasibility. Accuracy: the constant kappa I sets the scale
/// of the data, so a solver stopping at relative tolerance eps returns t to
/// about eps (1 + kappa sqrt(n)) absolute (CSDP at 1e-8 with kappa = 1e4,
/// n = 2: t = 1 + 2.9e-5 measured); use a smaller kappa where t must be
/// accurate to 1e-6. A benchmark and the Ipopt backend rely on exactly this
/// form.
/// Throws InputError (source "quadratic stability LMI") for no points, a
/// non-square or empty A_i, sizes that differ, a NaN/inf entry, names.size()
/// != A.size(), two equal names, or invalid options (see
/// QuadraticStabilityOptions::IsValid).
QuadraticStabilityLmi BuildQuadraticStabilityLmi(const std::vector<Eigen::MatrixXd>& A,
                                                 const std::vector<std::string>& names,
                                                 const QuadraticStabilityOptions& options = {});

/// BuildQuadraticStabilityLmi over the points of a FrozenPointSet (their A
/// and names).
QuadraticStabilityLmi BuildQuadraticStabilityLmi(const FrozenPointSet& points,
                                                 const QuadraticStabilityOptions& options = {});

}  // namespace lpv

#endif  // LPV_ANALYSIS_QUADRATIC_STABILITY_H_
