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
#include <optional>
#include <vector>

#include "lpv/analysis/certify_options.h"
#include "lpv/analysis/certify_report.h"
#include "lpv/analysis/matrix_function.h"
#include "lpv/lmi/lmi_solver.h"
#include "lpv/model/lpv_model.h"

namespace lpv {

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
