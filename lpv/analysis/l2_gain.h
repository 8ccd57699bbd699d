// Induced L2 gain bound of dx/dt = A(rho) x + B(rho) w, z = C(rho) x + D(rho) w
// over the whole parameter set at the parameters' rate bounds (bounded real
// lemma with a parameter-dependent P, Wu, Yang, Packard & Becker 1996):
// if P(rho) > 0 and, at every rho and rate vertex v,
//   N(rho, v) = [ A'P + PA + sum_j v_j dP/drho_j   PB      C'  ]
//               [ B'P                              -gamma I D'  ]  < 0,
//               [ C                                D   -gamma I ]
// then ||z||_2 <= gamma ||w||_2 from x(0) = 0, for every admissible
// parameter trajectory. The driver behind `lpv gain`.
//
//  1. min gamma at the sample points (LMI; its optimum gamma_lmi is the
//     best this class can certify there). An infeasible problem has a
//     verified certificate with a radius R (>= 1e6): no (P, gamma) of the
//     class with |(P, gamma)| below R exists, so no gamma below R works
//     with this class (the loop is not certified stable).
//  2. gamma_c = gamma_lmi (1 + slack): max t with t I <= P <= cap I (cap =
//     100 times the largest P of step 1), -N(gamma_c) >= t I at the samples:
//     a strictly feasible P, verified by eigenvalues.
//  3. The whole-set check (whole_set_check.h) of P and -N(., v, gamma_c) on
//     the box (at the vertices when N is affine in the parameters). When it
//     fails, its violating points become samples (as in Certify) and the
//     slack grows tenfold (up to 1), since a bound that is tight at the
//     samples is usually tight just beside them.
//  4. Once a slack certifies, the slack is bisected (in log) down towards
//     the last failed one, or kMinL2Slack, until the certified and the
//     failed gamma differ by less than gamma_tolerance (relative): the
//     smallest gamma the guarantee certifies, not the first slack that
//     worked (the ROLMIP mass-spring: gamma_lmi 2.84294 was reported as
//     2.8713, slack 1 %; now 2.842944). Each step costs a solve and a
//     whole-set check; with the cell refinement, whose checks near the
//     smallest closing slack need ever more cells, at most
//     refinement_tighten_steps (default 3: 20 steps took 13.7 min on the
//     mass-spring with an affine P, 3 take 29 s).
// The reported gamma is the last certified gamma_c: a verified upper bound
// over the whole set.
//
// A polytope whose weights' rates are unbounded takes a P constant in them,
// whatever the class asked (as a box parameter with an unbounded rate does):
// the report's method says so.
#ifndef LPV_ANALYSIS_L2_GAIN_H_
#define LPV_ANALYSIS_L2_GAIN_H_

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "lpv/analysis/certify.h"
#include "lpv/analysis/matrix_function.h"
#include "lpv/analysis/whole_set_check.h"

namespace lpv {

/// The smallest slack the bisection of L2Gain tries: below the solvers'
/// tolerance (about 1e-8 relative) a smaller gamma cannot be told apart.
constexpr double kMinL2Slack = 1e-9;

/// Options of L2Gain (defaults here only).
struct L2GainOptions {
  LyapunovClass lyapunov;
  /// gamma_c = gamma_lmi (1 + slack) + 1e-12 (> 0): the room that makes the
  /// certificate strict (first round; multiplied by 10 after each round
  /// whose whole-set check fails, up to 1).
  double slack = 1e-2;
  /// After a whole-set certificate, at most this many bisection steps
  /// (geometric, between the last failed slack, or kMinL2Slack, and the
  /// certified one, same samples) look for a smaller certified gamma (>= 0;
  /// each costs a solve and a whole-set check).
  int tighten_steps = 20;
  /// The same when the guarantee is the cell refinement, whose checks near
  /// the smallest closing slack need ever more cells (0..40; 20 steps took
  /// 13.7 min on the ROLMIP mass-spring with an affine P, 3 take 29 s):
  /// raise it (lpv gain --refinement-steps N) to bisect to gamma_tolerance.
  int refinement_tighten_steps = 3;
  /// The bisection stops once the certified gamma and the last failed one
  /// differ by at most this, relative to the certified gamma (> 0).
  double gamma_tolerance = 1e-6;
  int min_axis_samples = 5;
  int max_rounds = 12;
  /// Polya order d of a parameter-dependent P on a polytope (>= 0).
  int polya_order = 0;
  LmiSolveOptions solve;
  VerdictOptions verdict;
  WholeSetCheckOptions whole_set;
  FrozenAnalysisOptions frozen;
  /// Throws InputError (source "L2 gain options") for invalid values.
  void Check() const;
};

/// The outcome of L2Gain.
struct L2GainReport {
  Verdict verdict = Verdict::kUnknown;  ///< feasible: gamma is certified
  CertificateGuarantee guarantee = CertificateGuarantee::kNone;
  /// The certified bound gamma_c (feasible); +inf otherwise.
  double gamma = std::numeric_limits<double>::infinity();
  /// The LMI optimum at the samples of the last round (NaN when not solved).
  double gamma_lmi = std::numeric_limits<double>::quiet_NaN();
  FrozenAnalysis frozen;
  LyapunovClass lyapunov;
  LyapunovBasis basis;
  std::vector<Eigen::MatrixXd> P;
  std::vector<Eigen::VectorXd> samples;
  std::vector<Eigen::VectorXd> rate_vertices;
  int rounds = 0;
  int solves = 0;
  double solve_seconds = 0.0;
  PositiveDefiniteCheck whole_set;
  VerdictReport lmi_verdict;
  std::string solver;
  SolverStatus solver_status = SolverStatus::kNotSet;  ///< of the last solve
  std::string summary;
};

/// The bound for functions over `parameters` (A n x n, B n x m, C p x n,
/// D p x m). `multi_affine`: the caller asserts that all four are
/// multi-affine in rho (then a constant P needs only the box corners:
/// N is then multi-affine too). Throws InputError for sizes or options.
L2GainReport L2Gain(const MatrixFunction& A, const MatrixFunction& B, const MatrixFunction& C,
                    const MatrixFunction& D, const ParameterSet& parameters, LmiSolver& solver,
                    const L2GainOptions& options, bool multi_affine = false);

/// The bound w -> z of a model (needs B and C; D = 0 when absent). A
/// polytopic model with the constant class: N is affine in the weights, the
/// vertices suffice. With affine / poly:G on a polytope: P(alpha)
/// homogeneous of degree g, every block of N made homogeneous of degree
/// g + 1 and multiplied by (sum alpha)^d (Polya), each Bernstein-scaled
/// coefficient required negative definite, as in simplex_lyapunov.h; the
/// model's simplex_rate bounds |alpha_i'| (InputError when unbounded).
/// InputError for missing B/C or invalid options.
L2GainReport L2GainModel(const LpvModel& model, LmiSolver& solver, const L2GainOptions& options);

}  // namespace lpv

#endif  // LPV_ANALYSIS_L2_GAIN_H_
