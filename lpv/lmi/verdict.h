// Solver-independent verdicts on LMI problems (docs/design.md, "Verdict rules").
//
// A solver's status is never a verdict. This module decides from the
// numbers a solver returned, with checks that depend only on the LmiProblem:
//
//  - feasible:   the returned x passes CheckFeasible: every LMI satisfies
//                F_i(x) - m_i I > 0 strictly (smallest eigenvalue above a
//                rounding allowance, and a Cholesky factorisation of the
//                shifted matrix succeeds), and the equalities hold to a
//                scaled tolerance. F_i(x) is computed from the structured
//                terms (LmiProblem::Evaluate), not from the affine data a
//                backend uses.
//  - infeasible: the returned LMI duals pass CheckInfeasibilityCertificate:
//                after projection onto the PSD cone and normalisation they
//                form a theorem-of-alternatives certificate that excludes
//                every x of norm below a stated (large) radius.
//  - unknown:    neither check passed.
//
// Bad input (a wrong size of x, a malformed certificate, invalid options)
// throws InputError from the check functions; numerical outcomes (NaN in x,
// an indefinite matrix) are results, never exceptions. Verify() does not
// throw for malformed solver output; it reports kUnknown with the reason.
#ifndef LPV_LMI_VERDICT_H_
#define LPV_LMI_VERDICT_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "lpv/lmi/lmi_problem.h"
#include "lpv/lmi/lmi_solver.h"

namespace lpv {

/// The outcome of the independent checks (not the solver's word).
enum class Verdict { kFeasible, kInfeasible, kUnknown };

/// "feasible", "infeasible" or "unknown".
const char* VerdictName(Verdict verdict);

/// Tolerances of the checks. The rounding allowances of the eigenvalue and
/// certificate checks are bounds of the rounding errors (see CheckFeasible
/// and CheckInfeasibilityCertificate); the options below are the
/// product-level choices.
struct VerdictOptions {
  /// An infeasibility certificate passes only when it excludes every x with
  /// ||x||_2 < min_certified_radius (in the units of the decision scalars).
  /// Must be > 0 (may be +inf: then only certificates with r = 0 exactly
  /// pass); InputError otherwise. Stability certification uses 1e10 (its
  /// resolution, lpv/analysis/certify.h: StabilityVerdictOptions).
  double min_certified_radius = 1e6;
  /// The equalities A x + b = 0 pass when
  /// max|A x + b| <= equality_tolerance * max(1, |b|_inf, |A|_inf |x|_inf)
  /// (|A|_inf: largest absolute row sum). Must be finite and >= 0.
  double equality_tolerance = 1e-9;
};

/// Result of the eigenvalue check of one LMI F(x) >= margin I.
struct LmiFeasibility {
  std::string name;  ///< the LMI's name
  int size = 0;      ///< rows of F
  /// lambda_min(F(x)) - margin: > 0 strictly inside (for reports; the test
  /// uses scaled_slack). -inf when F(x) has a NaN or inf entry; +inf for a
  /// 0 x 0 LMI.
  double slack = 0.0;
  /// lambda_min(Delta S Delta), S = F(x) - margin I and Delta the diagonal
  /// powers of two nearest to S_ii^-1/2 (Jacobi scaling, exact); the
  /// smallest diagonal entry of S when that is not positive.
  double scaled_slack = 0.0;
  /// Allowance delta of the scaled test: 10 n eps ||Delta S Delta||_2 (the
  /// eigensolver) plus gamma ||Delta |F|_mag Delta||_F (the rounding of F(x)
  /// itself, LmiProblem::EvaluateBound).
  double rounding_allowance = 0.0;
  /// The Cholesky factorisation of Delta S Delta - delta I succeeded.
  bool cholesky_ok = false;
  bool passed = false;  ///< scaled_slack > rounding_allowance and cholesky_ok
};

/// Result of CheckFeasible.
struct FeasibilityCheck {
  bool passed = false;               ///< every LMI and the equalities passed
  std::vector<LmiFeasibility> lmis;  ///< one per problem.lmis(), same order
  /// Smallest slack over the LMIs (+inf when there is none).
  double worst_slack = 0.0;
  int worst_lmi = -1;  ///< index into problem.lmis() of the smallest slack; -1: no LMI
  /// max |A x + b| over the rows of problem.EqualityRows() (0 when none).
  double equality_residual = 0.0;
  /// equality_tolerance * max(1, |b|_inf, |A|_inf |x|_inf).
  double equality_allowance = 0.0;
  bool equalities_passed = false;
  std::string reason;  ///< why it did not pass (empty when passed)
};

/// Result of CheckInfeasibilityCertificate. All quantities refer to the
/// projected, normalised certificate (sum_i tr Z_i = 1).
struct CertificateCheck {
  bool passed = false;
  /// c = sum_i <Z_i, F_i0 - m_i I> + e'y: must be < -rounding_allowance.
  double constant = 0.0;
  /// tau: the rounding allowance of c (see CheckInfeasibilityCertificate).
  double rounding_allowance = 0.0;
  /// ||r||_2, r_k = sum_i <Z_i, F_ik> + (E'y)_k, as computed.
  double residual_norm = 0.0;
  /// delta: bound on the rounding error of the computed r (2-norm of
  /// gamma_T sum |products| per entry, T the products summed into it).
  double residual_allowance = 0.0;
  /// rho = -c / (||r||_2 + delta) (+inf when both are 0; 0 when c >= 0): no
  /// feasible x has ||x||_2 < rho.
  double certified_radius = 0.0;
  /// max(0, -(most negative eigenvalue of the given Z_i)) divided by the
  /// largest |eigenvalue| over all Z_i (0 when all were PSD or all zero): how
  /// far the input was from the PSD cone before projection (information
  /// only; the check uses the projected matrices).
  double psd_violation = 0.0;
  /// sum_i tr Z_i after projection, before normalisation.
  double trace = 0.0;
  Eigen::VectorXd residual;              ///< r (num_scalars() entries)
  Eigen::VectorXd equality_multipliers;  ///< y (one per equality row)
  std::string reason;                    ///< why it did not pass (empty when passed)
};

/// Eigenvalue check of a candidate point x (num_scalars() entries).
///
/// For every LMI: F = problem.Evaluate(lmi.F, x), symmetrised, S = F - m I,
/// H = Delta S Delta its Jacobi scaling by powers of two; it passes when S
/// has a positive diagonal, lambda_min(H) > delta and the Cholesky
/// factorisation of H - delta I succeeds, with delta the rounding allowance
/// of LmiFeasibility (eigensolver and the rounding of F(x), both bounded
/// rigorously, so that the test depends neither on the units of the data
/// nor on an absolute threshold). Points on the boundary (slack 0) do not
/// pass: only strictly interior points do. The equalities
/// are checked as described at VerdictOptions::equality_tolerance.
/// Throws InputError for a wrong size of x or invalid options; NaN/inf in x
/// is not an error (the affected LMIs fail).
FeasibilityCheck CheckFeasible(const LmiProblem& problem, const Eigen::VectorXd& x,
                               const VerdictOptions& options = {});

/// Check of an infeasibility certificate Z (one symmetric matrix per LMI,
/// Z[i] of the size of problem.lmis()[i]; the LMI duals of a solver).
///
/// Theorem of alternatives: if Z_i >= 0, y and
///   r_k = sum_i <Z_i, F_ik> + (E'y)_k,   c = sum_i <Z_i, F_i0 - m_i I> + e'y
/// (F_i(x) = F_i0 + sum_k x_k F_ik from problem.Coefficients(), E x + e = 0
/// the rows of problem.EqualityRows()), then every feasible x satisfies
/// 0 <= sum_i <Z_i, F_i(x) - m_i I> + y'(E x + e) = c + r'x <= c + ||r|| ||x||,
/// so c < 0 excludes every x with ||x||_2 < -c / ||r||_2.
///
/// Procedure: symmetrise the Z_i, project them onto the PSD cone (negative
/// eigenvalues clipped to 0), normalise to sum_i tr Z_i = 1, choose y as the
/// minimum-norm least-squares minimiser of ||r|| (rank-revealing), then
/// compute r, c, the rounding bound delta of r and rho. Passes when c < -tau and rho >=
/// options.min_certified_radius, tau = 1e3 * eps * (sum_i ||Z_i||_F
/// (||F_i0 - m_i I||_F + sum_k ||F_ik||_F) + sum_j |e_j| |y_j|).
/// Throws InputError for a wrong number of matrices, a matrix of the wrong
/// size, a NaN/inf entry, or invalid options.
CertificateCheck CheckInfeasibilityCertificate(const LmiProblem& problem,
                                               const std::vector<Eigen::MatrixXd>& Z,
                                               const VerdictOptions& options = {});

/// The verdict on a solver's result, with the details of both checks.
struct VerdictReport {
  Verdict verdict = Verdict::kUnknown;
  /// Copied from the solution for information only; never used to decide.
  SolverStatus solver_status = SolverStatus::kNotSet;
  std::string solver;  ///< copied from the solution
  /// CheckFeasible ran (solution.x had num_scalars() entries).
  bool feasibility_checked = false;
  FeasibilityCheck feasibility;
  /// CheckInfeasibilityCertificate ran (solution.lmi_duals non-empty and well
  /// formed).
  bool certificate_checked = false;
  CertificateCheck certificate;
  /// One line: "feasible: worst LMI slack 3.2e-01 (lmi 'vertex 2')",
  /// "infeasible: certificate c = -1.2e-01, excludes every x with
  /// ||x|| < 4.5e+12", "unknown: <reasons>".
  std::string summary;
};

/// kFeasible when solution.x has num_scalars() entries and passes
/// CheckFeasible; otherwise kInfeasible when solution.lmi_duals is non-empty
/// and passes CheckInfeasibilityCertificate; otherwise kUnknown. Both checks
/// run whenever their data are present. solution.status is never consulted.
/// A wrongly sized x or malformed duals give kUnknown (with the reason), not
/// an exception; InputError only for invalid options.
VerdictReport Verify(const LmiProblem& problem, const LmiSolution& solution,
                     const VerdictOptions& options = {});

}  // namespace lpv

#endif  // LPV_LMI_VERDICT_H_
