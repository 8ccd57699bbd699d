// Parameter-dependent Lyapunov functions on a polytope (§6.1, §6.2):
// A(alpha) = sum_i alpha_i A_i over the unit simplex, with a homogeneous
// polynomial P(alpha) = sum_{|k| = g} alpha^k P_k of degree g, and a bound
// |alpha_i'| <= nu on the weights' rates (the file's "simplex_rate"; the
// rates also satisfy sum_i alpha_i' = 0).
//
// The conditions are made homogeneous of degree g + 1 with sum_i alpha_i = 1
// and multiplied by (sum_i alpha_i)^d (Polya's theorem; Oliveira & Peres,
// "LMI conditions for robust stability analysis based on polynomially
// parameter-dependent Lyapunov functions", Systems & Control Letters 55,
// 2006):
//   (sum alpha)^d P(alpha)                                         > 0,
//   -(sum alpha)^d [A'P + PA + 2 a P (sum alpha) + P'(alpha') (sum alpha)^2] > 0,
// and each is required coefficient by coefficient in the scaled
// (Bernstein-like) basis: with D the degree and multinomial weights
// c_m = D! / prod m_i!, F(alpha) = sum_{|m| = D} c_m alpha^m B_m on the
// simplex is a convex combination of the B_m (sum_m c_m alpha^m = 1), so
// lambda_min(F(alpha)) >= min_m lambda_min(B_m) everywhere on the simplex.
// That makes the margin t of "B_m >= t I" a whole-simplex lower bound, and
// the check of the B_m recomputed from the P_k (no solver involved) the
// independent verification. The relaxation is sufficient only: its
// infeasibility proves nothing about the class, so the verdict is then
// `unknown`, except when already the vertex conditions (necessary) fail.
#ifndef LPV_ANALYSIS_SIMPLEX_LYAPUNOV_H_
#define LPV_ANALYSIS_SIMPLEX_LYAPUNOV_H_

#include <Eigen/Core>
#include <vector>

#include "lpv/analysis/certify_options.h"
#include "lpv/analysis/certify_report.h"
#include "lpv/model/lpv_model.h"

namespace lpv {

/// The vertices of {r : sum_i r_i = 0, |r_i| <= nu} (N >= 2 entries each;
/// {0} when nu = 0): at each, all entries but one are +-nu. Throws
/// std::invalid_argument for N < 2 or nu < 0.
std::vector<Eigen::VectorXd> SimplexRateVertices(std::size_t n_vertices, double nu);

/// The coefficient check of a Polya certificate, from the vertices A_i,
/// the degree g, the P_k (in the order of HomogeneousExponents(N, g)), the
/// Polya order d, the decay rate and the rate vertices: passed when every
/// scaled coefficient of both conditions is positive definite (above the
/// rounding allowance); margin = the smallest lambda_min over the
/// coefficients of the derivative condition, p_min over those of P.
struct PolyaCheck {
  bool passed = false;
  double margin = 0.0;
  double p_min = 0.0;
  double p_max = 0.0;  ///< largest lambda_max over P's coefficients
  std::size_t coefficients = 0;
};
/// With `slack` the rate term is bounded by it instead (rate_vertices is
/// then unused): the 2N bounds X_j +- (dP/dalpha_j - Q) are checked
/// coefficient by coefficient, and what they miss of positive
/// semidefiniteness (a solver leaves them active) is charged to the margin
/// (nu sum_j eps_j).
PolyaCheck CheckPolyaCertificate(const std::vector<Eigen::MatrixXd>& vertices, int degree,
                                 const std::vector<Eigen::MatrixXd>& P, int polya, double decay,
                                 const std::vector<Eigen::VectorXd>& rate_vertices,
                                 const SimplexRateSlack* slack = nullptr);

/// SimplexRateVertices(N, nu).size() for nu > 0, without enumerating them:
/// N binom(N - 1, (N - 1) / 2) for odd N, binom(N, N / 2) for even N.
double SimplexRateVertexCount(std::size_t n);

/// All exponent vectors of N variables with total degree g, in the order
/// used for the P_k (lexicographic, first variable highest).
std::vector<std::vector<int>> HomogeneousExponents(std::size_t n, int g);

/// The basis of a homogeneous P(alpha) of degree g over N weights as a
/// LyapunovBasis (theta = alpha: offset 0, scale 1; exponents of
/// HomogeneousExponents; it depends on every weight when g >= 1).
LyapunovBasis HomogeneousBasis(std::size_t n, int g);

/// Certifies a polytopic model with P homogeneous of degree g =
/// options.lyapunov.degree (affine: 1; poly:G: G) and Polya order
/// options.polya_order. The guarantee is kWholeSetPolya. The rate term is
/// enumerated or bounded by slack matrices (CertifyOptions::
/// simplex_rate_term; the report's method says which). Throws InputError
/// for a model that is not polytopic, a degree >= 1 with an unbounded
/// simplex_rate (P may not depend on weights that move arbitrarily fast:
/// use the constant class), more than kMaxPolyaConditions coefficient
/// conditions (with the count and the alternatives), or invalid options.
CertifyReport CertifyPolytope(const LpvModel& model, LmiSolver& solver, const CertifyOptions& options);

}  // namespace lpv

#endif  // LPV_ANALYSIS_SIMPLEX_LYAPUNOV_H_
