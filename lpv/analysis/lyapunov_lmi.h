// The LMI problem of a parameter-dependent Lyapunov function with rate
// bounds (§6.2), posed at finitely many sample points rho_s of the parameter
// set and at every rate vertex v:
//
//   P(rho_s) = sum_k phi_k(rho_s) P_k,
//   M_s,v(P) = -( A_s' P(rho_s) + P(rho_s) A_s + 2 alpha P(rho_s)
//                 + sum_j v_j dP/drho_j(rho_s) ),
//
// with A_s = A(rho_s). V = x'P(rho)x decreases along every trajectory whose
// parameter stays in the set with rates in the rate box when P(rho) > 0 and
// M(rho, v) > 0 at *every* rho and every vertex v (the bracket is affine in
// rho', so the vertices cover the box). At sample points this is necessary;
// lpv/analysis/whole_set_check.h closes the gap between them.
//
// Two forms:
//  - kMargin: max t s.t. I / kappa <= P(rho_s) <= I, M_s,v >= t I,
//    t <= cap = 2 max_s ||A_s||_F + 2 alpha + 1 (always feasible: t* is the
//    margin; with ||P|| <= 1 it is a lower bound on the decay rate of V,
//    dV/dt <= -t* |x|^2 <= -t* V, at the samples; kappa bounds P's condition
//    number there; the cap is inactive for a constant P and only keeps the
//    problem bounded otherwise);
//  - kFeasibility: P(rho_s) >= I and M_s,v >= I, no t, no upper bound. The
//    conditions are homogeneous in P, so this problem is infeasible exactly
//    when no P of the class satisfies P(rho_s) > 0 and M_s,v > 0 at the
//    samples, whatever its scale. A numerical infeasibility certificate
//    (theorem of alternatives, lpv/lmi/verdict.h) with radius R excludes
//    every P of the class whose coefficients, scaled so that P >= I and
//    M >= I at the samples, have norm below R: that is, every P whose ratio
//    ||P|| / min(lambda_min(P), lambda_min(M)) is below about R (a system
//    with decay margin 1e-7 needs a ratio of 1e7). The verdict layer accepts
//    R >= 1e10 in stability certification (certify.h: StabilityVerdictOptions);
//    reports give R.
//  - kCheck: P(rho_s) > 0 and M_s,v > 0 with margin 0, no t: the
//    homogeneous conditions themselves, against which a candidate P from
//    the margin form is verified (CheckFeasible's strict test), so that the
//    verdict depends on what stability needs and not on the margin form's
//    normalisation I / kappa <= P <= I, which a solver meets only to its
//    tolerance.
#ifndef LPV_ANALYSIS_LYAPUNOV_LMI_H_
#define LPV_ANALYSIS_LYAPUNOV_LMI_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "lpv/analysis/lyapunov_basis.h"
#include "lpv/analysis/matrix_function.h"
#include "lpv/lmi/lmi_problem.h"
#include "lpv/lmi/lmi_solver.h"
#include "lpv/lmi/verdict.h"

namespace lpv {

/// Options of BuildLyapunovLmi (defaults here only).
struct LyapunovLmiOptions {
  enum class Form { kMargin, kFeasibility, kCheck };
  Form form = Form::kMargin;
  /// alpha >= 0 [1/s]: certified decay rate of |x| (dV/dt <= -2 alpha V).
  double decay_rate = 0.0;
  /// kappa > 1: P(rho_s) >= I / kappa in the kMargin form.
  double condition_bound = 1e4;
  /// Parameter names for the LMI names (empty: rho0, rho1, ...).
  std::vector<std::string> parameter_names;
  /// One label per sample for the LMI names (empty: the point's
  /// coordinates, PointLabel), e.g. "vertex 17" for a polytope's vertex.
  std::vector<std::string> sample_labels;
};

/// The problem and the handles of its variables.
struct LyapunovLmi {
  LmiProblem problem;
  std::vector<VariableId> P;  ///< one symmetric n x n per basis term, in basis order
  VariableId t;               ///< the margin (kMargin only; index -1 otherwise)
  /// Values of the P_k at a solution x.
  std::vector<Eigen::MatrixXd> Matrices(const Eigen::VectorXd& x) const;
};

/// The P_k (one per basis term, in order) as a point of `check`, a kCheck
/// form: its decision vector holds the P_k only. std::invalid_argument for
/// a wrong count.
Eigen::VectorXd CheckFormPoint(const LyapunovLmi& check, const std::vector<Eigen::MatrixXd>& P);

/// Builds the problem for A (n x n, over the basis' parameters) at the
/// samples (each with basis.dims() entries) and rate vertices (each with
/// basis.dims() entries; at least one). LMIs, in this order:
///   per sample s: kMargin "P >= I/kappa at <s>" and "P <= I at <s>";
///                 kFeasibility "P >= I at <s>"; kCheck "P > 0 at <s>";
///   per sample s and vertex v: "lyapunov at <s>, rate <v>" (margin 1 in
///                 the kFeasibility form, 0 in the others);
///   (kMargin) "t <= cap".
/// With a constant basis the P bounds are one required pair ("P >= I/kappa",
/// "P <= I"; or "P >= I"), since P(rho_s) is the same everywhere; otherwise they,
/// and every lyapunov LMI, are LmiRole::kSampled (a solver may generate
/// them lazily). The names give rho and v as "rho=0.5" / "rate=(-0.9)", or
/// the sample's entry of options.sample_labels when given ("vertex 17").
/// kMargin minimises -t; kFeasibility has no objective.
/// Throws InputError (source "Lyapunov LMI") for no samples or no
/// vertices, a size mismatch, a non-square or non-finite A(rho_s), a
/// non-finite sample, or invalid options.
LyapunovLmi BuildLyapunovLmi(const MatrixFunction& A, const LyapunovBasis& basis,
                             const std::vector<Eigen::VectorXd>& samples,
                             const std::vector<Eigen::VectorXd>& rate_vertices,
                             const LyapunovLmiOptions& options = {});

/// Pulls a margin-form solution x strictly inside bounds
/// I / kappa <= P(rho) <= I before it is verified: the k-th variable in
/// `constant` (symmetric, square) becomes (1 - s) X + s m w_k I and every one
/// in `scaled` becomes (1 - s) X, with m = (1 + 1/kappa) / 2, s = 1e-6 and
/// w_k = weights[k] (1 when `weights` is empty). The weights are the
/// coefficients of the identity in the parametrisation, so that
/// P(rho) -> (1 - s) P(rho) + s m I everywhere: {1} for the constant term of
/// a Lyapunov basis (`constant` = {P_0}, the other terms `scaled`), all 1 for
/// nodal matrices combined convexly, the multinomial coefficients for a
/// homogeneous P(alpha) on the simplex. An interior-point solver returns an
/// active bound violated by its tolerance (~1e-8 for CSDP); the pull
/// removes that at the cost of moving the other LMIs by ~1e-6 of their
/// coefficients. The caller verifies the pulled point itself, so the pull
/// can make verification fail but never pass wrongly.
/// std::invalid_argument for a non-square constant variable, kappa <= 1 or
/// a weight count other than 0 or constant.size().
void PullInsideUnitBounds(const LmiProblem& problem, const std::vector<VariableId>& constant,
                          const std::vector<VariableId>& scaled, double kappa, Eigen::VectorXd* x,
                          const std::vector<double>& weights = {});

struct CertifyReport;

/// One solve of a coefficient-condition form (the Polya conditions on a
/// simplex or a box): the warm start of `options` is used only for the
/// margin form and only when it fits the problem. Records the solve in
/// `report` (solves, solver, solver_status; for the margin form also
/// margin_solution and lmi_margin = t*). Returns false when the solver gave
/// no point of the problem's size or, in the margin form, t* <= 0; the
/// caller then goes on to the next form.
bool SolveCoefficientForm(const LmiProblem& problem, bool margin, VariableId t, LmiSolver& solver,
                          const LmiSolveOptions& options, CertifyReport* report, LmiSolution* solution);

/// The verdict on a margin-form solution of a coefficient-condition form
/// when the check of its coefficients recomputed from the P_k is the
/// verification: feasible when `passed`, unknown otherwise, with a summary
/// naming the count and kind of coefficients ("Polya", "Bernstein").
VerdictReport CoefficientCheckVerdict(bool passed, std::size_t coefficients, const std::string& kind,
                                      const LmiSolution& solution);

/// "rate=(-0.9, 2)": a rate vertex for LMI names.
std::string RateLabel(const Eigen::VectorXd& v);

/// The margin form's cap and objective: adds "t <= cap" and sets the
/// objective to maximise the scalar t (minimise -t).
void AddMarginObjective(LmiProblem& problem, VariableId t, double cap);

/// Sets the objective to minimise the scalar v (a bound such as gamma).
void MinimiseScalar(LmiProblem& problem, VariableId v);

/// "rho=0.5" / "(airspeed=40, altitude=3000)": names and values of a point
/// for LMI names and reports (shortest round-trip numbers).
std::string PointLabel(const std::vector<std::string>& names, const Eigen::VectorXd& rho);

}  // namespace lpv

#endif  // LPV_ANALYSIS_LYAPUNOV_LMI_H_
