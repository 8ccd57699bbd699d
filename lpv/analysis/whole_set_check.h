// Whole-set check of a parameter-dependent Lyapunov function (§6.2) over a
// parameter box, independent of the solver that produced it: cell
// refinement with rigorous Lipschitz bounds, in the spirit of the lesson's
// §15 Problem 5 (bounding what happens between grid points from bounds on
// derivatives).
//
// For a cell with centre c and half-widths r, and a rate vertex v,
//   M(rho, v) = -(A'P + PA + 2 alpha P + sum_j v_j dP/drho_j)
// satisfies, by Weyl's inequality and the mean-value theorem,
//   lambda_min(M(rho, v)) >= lambda_min(M(c, v)) - sum_i r_i L_i(v)
// for every rho in the cell, with
//   L_i(v) = 2 (S(dA_i) S(P) + S(A) S(dP_i)) + 2 alpha S(dP_i)
//            + sum_j |v_j| S(d2P_ij)
// and S(F) >= sup over the cell of ||F||_2 (MatrixFunction::Bound). The same
// bound with L_i = S(dP_i) covers lambda_min(P).
//
// Second order, for a cell the first-order bound does not certify: with
// D_i = dM/drho_i at the centre and K_ij >= sup ||d2M/drho_i drho_j||_2
// over the cell (MatrixFunction::Bound's curvature),
//   lambda_min(M(rho, v)) >= min over the cell's corners s of
//     lambda_min(M(c, v) + sum_i s_i r_i D_i) - 1/2 sum_ij r_i r_j K_ij,
// since lambda_min of the linear model is concave in rho - c (least at a
// corner) and the Taylor remainder is bounded by the curvature. The linear
// part is exact, so terms that cancel in M (A'P + PA) are not paid for as
// products of norms, and the remainder shrinks with the square of the cell
// size. Measured: the LPVTools catalog loop's rate-bounded bounded real
// lemma (problems/catalog/lpvtools_tan_hang_chai.json, basis:p,p^2,1/p,
// sqrt(p)) was inconclusive after 200000 cells (0 certified) with first
// order only and is certified with 4097 cells with both. A cell whose lower bounds
// are positive (above the rounding allowance of the eigenvalue computation)
// is certified; otherwise it is split, until every cell is certified, a
// centre is found where M or P is not positive definite (a violation: the
// function fails there, and that point is worth adding to the LMI's
// samples), or the cell budget runs out (inconclusive).
//
// Since M is affine in the rate, the rate vertices cover every admissible
// rate; so a certified outcome proves dV/dt <= -2 alpha V - margin |x|^2 for
// every trajectory in the box with rates in the rate box, with V = x'P x and
// P(rho) >= p_min I.
#ifndef LPV_ANALYSIS_WHOLE_SET_CHECK_H_
#define LPV_ANALYSIS_WHOLE_SET_CHECK_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "lpv/analysis/lyapunov_basis.h"
#include "lpv/analysis/matrix_function.h"

namespace lpv {

/// Options of CheckWholeSet (defaults here only).
struct WholeSetCheckOptions {
  /// Largest number of cells examined (each costs one symmetric eigenvalue
  /// problem per rate vertex, plus bounds) before giving up.
  long max_cells = 200000;
  /// Largest number of violating points returned.
  int max_violations = 16;
  /// A cell counts as certified when its lower bounds are positive and at
  /// least this fraction (in [0, 1)) of the values at its centre; so the
  /// reported margin is at least this fraction of the smallest centre value
  /// (0: stop refining as soon as the bound is positive, which proves the
  /// verdict with the fewest cells but reports a margin near 0).
  double margin_fraction = 0.5;
  /// When the first-order bound does not certify a cell, also try the
  /// second-order one (file comment; functions without curvature bounds
  /// skip it). Off: first order only (for comparisons).
  bool second_order = true;
};

/// Outcome of CheckWholeSet.
struct WholeSetCheck {
  enum class Outcome {
    kCertified,     ///< every cell certified
    kViolated,      ///< P or M not positive definite at some point (listed)
    kInconclusive,  ///< the cell budget ran out first
  };
  Outcome outcome = Outcome::kInconclusive;
  /// Certified: lambda_min(M(rho, v)) >= margin for every rho in the box and
  /// every admissible rate (the smallest cell lower bound).
  double margin = 0.0;
  /// Certified: lambda_min(P(rho)) >= p_min over the box.
  double p_min = 0.0;
  /// An upper bound on ||P(rho)||_2 over the box (largest cell bound).
  double p_max = 0.0;
  long cells = 0;        ///< cells examined
  long certified_cells = 0;
  /// Violations: points (and the rate vertex) where lambda_min(M) or
  /// lambda_min(P) was not above the rounding allowance, worst first.
  std::vector<Eigen::VectorXd> violation_points;
  std::vector<Eigen::VectorXd> violation_rates;  ///< empty vector for a P violation
  std::vector<double> violation_values;          ///< the smallest eigenvalue there
  /// The smallest lambda_min(M) found at a cell centre, and where.
  double smallest_centre_value = 0.0;
  Eigen::VectorXd smallest_centre_point;
  std::string summary;  ///< one line
};

/// Outcome of CheckPositiveDefinite: every function F_f(rho) > 0 on the box.
struct PositiveDefiniteCheck {
  WholeSetCheck::Outcome outcome = WholeSetCheck::Outcome::kInconclusive;
  /// Certified: lambda_min(F_f(rho)) >= lower_bound[f] on the whole box.
  std::vector<double> lower_bound;
  /// An upper bound on ||F_f(rho)||_2 over the box (largest cell bound).
  std::vector<double> upper_norm;
  long cells = 0;
  long certified_cells = 0;
  /// Where some F_f was not positive definite (worst first).
  std::vector<Eigen::VectorXd> violation_points;
  std::vector<int> violation_functions;  ///< f of each violation
  std::vector<double> violation_values;
  double smallest_centre_value = 0.0;  ///< over all functions and cells
  Eigen::VectorXd smallest_centre_point;
  int smallest_centre_function = -1;
  std::string summary;
};

/// The refinement of the file comment for any symmetric-valued functions
/// F_f over the box lo <= rho <= hi (dims lo.size()), with
///   lambda_min(F_f(rho)) >= lambda_min(F_f(c)) - sum_i r_i S(dF_f/drho_i)
/// on a cell. The first cells are the partition by `axis_points` (and the
/// functions' breakpoints). std::invalid_argument for inconsistent sizes
/// or a non-square function.
PositiveDefiniteCheck CheckPositiveDefinite(const std::vector<MatrixFunctionPtr>& functions,
                                            const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                                            const std::vector<std::vector<double>>& axis_points,
                                            const WholeSetCheckOptions& options = {});

/// Checks P(rho) = basis.Function(P) over the box lo <= rho <= hi (lo_i <=
/// hi_i; lo_i == hi_i for a parameter held fixed) for A (n x n), at the
/// rate vertices (RateVertices), with decay rate alpha >= 0. The first cells
/// are those of the partition by `axis_points` (per axis, increasing points
/// inside [lo_i, hi_i], e.g. the LMI's sample grid; the box ends are added),
/// refined further by A's breakpoints (cells never straddle one).
/// Throws std::invalid_argument for inconsistent sizes.
WholeSetCheck CheckWholeSet(const MatrixFunction& A, const LyapunovBasis& basis,
                            const std::vector<Eigen::MatrixXd>& P,
                            const std::vector<Eigen::VectorXd>& rate_vertices, double alpha,
                            const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                            const std::vector<std::vector<double>>& axis_points,
                            const WholeSetCheckOptions& options = {});

/// "certified", "violated" or "inconclusive".
const char* WholeSetOutcomeName(WholeSetCheck::Outcome outcome);

}  // namespace lpv

#endif  // LPV_ANALYSIS_WHOLE_SET_CHECK_H_
