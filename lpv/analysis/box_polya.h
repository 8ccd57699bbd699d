// Whole-box sufficient conditions for a polynomial A(rho) and a polynomial
// Lyapunov matrix P(rho) (classes constant, affine, poly:G) over a parameter
// box, by Bernstein coefficients: the box analogue of simplex_lyapunov.h's
// Polya conditions, with no sampling and no cell refinement.
//
// Each parameter is mapped to u_j in [0, 1] by rho_j = lo_j + (hi_j - lo_j)
// u_j, so the box is the product of the 2-simplices (1 - u_j, u_j). A matrix
// polynomial F(u) of degree at most D_j in u_j is, on the box,
//   F(u) = sum_m B_m prod_j C(D_j, m_j) u_j^m_j (1 - u_j)^(D_j - m_j),
// a convex combination of its Bernstein coefficients B_m (0 <= m_j <= D_j;
// the weights are >= 0 and sum to 1). Hence lambda_min(F(u)) >= min_m
// lambda_min(B_m) at every point of the box. Raising every D_j by d (the
// Polya order; degree elevation is the multiplication by prod_j ((1 - u_j) +
// u_j)^d of Polya's theorem on the multi-simplex) brings the B_m closer to
// F's values: a strictly positive definite F passes for d large enough
// (Oliveira, Bliman & Peres, "Robust LMIs with parameters in multi-simplex:
// existence of solutions and applications", CDC 2008; the ROLMIP parser
// builds the same coefficients for "bounded parameters").
//
// The conditions, for every rate vertex v (the derivative term is affine in
// the rates, so its vertices suffice) and every Bernstein index m:
//   B_m[P] >= I / kappa (>= I in the feasibility form), B_m[P] <= I (margin form),
//   -B_m[A'P + PA + 2 a P + sum_j v_j dP/drho_j] >= t I.
// They are linear in the P_k, and the same coefficients recomputed from the
// P_k (CheckBoxPolyaCertificate, no solver involved) are the independent
// verification. Sufficient only: a failed relaxation proves nothing about
// the class (the verdict is then unknown).
#ifndef LPV_ANALYSIS_BOX_POLYA_H_
#define LPV_ANALYSIS_BOX_POLYA_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "lpv/analysis/certify_options.h"
#include "lpv/analysis/certify_report.h"
#include "lpv/analysis/lyapunov_basis.h"
#include "lpv/model/lpv_model.h"
#include "lpv/model/parameter_matrix.h"

namespace lpv {

/// The data of the box conditions: the Bernstein coefficients of every term,
/// so that a condition's coefficient is a linear combination of the P_k.
struct BoxPolyaData {
  int n = 0;                         ///< states
  std::vector<int> p_degrees;        ///< per-axis degree of P's expansion (with the Polya order)
  std::vector<int> m_degrees;        ///< per-axis degree of the derivative condition's expansion
  /// positivity[m][k]: the coefficient of P_k in B_m[P] (scalars).
  std::vector<std::vector<double>> positivity;
  /// derivative_a[m][k] (n x n) and derivative_s[r][m][k] (scalar) for rate
  /// vertex r and index m: B_m[A'P + PA + 2 a P + dP/dt] = sum_k (a_k' P_k +
  /// P_k a_k + s_k P_k) with a_k = derivative_a[m][k], s_k =
  /// derivative_s[r][m][k].
  std::vector<std::vector<Eigen::MatrixXd>> derivative_a;
  std::vector<std::vector<std::vector<double>>> derivative_s;
  /// Rounding of the coefficients themselves: each is a sum of products
  /// formed in floating point, so its error is at most `rounding` times the
  /// same sum formed from absolute values, which these hold (the matrix
  /// ones by the Frobenius norms of A's terms): positivity_bound[m][k],
  /// derivative_a_bound[m][k], derivative_s_bound[r][m][k]. `rounding` is
  /// gamma_K = K eps / (1 - K eps) with K above twice the longest chain of
  /// operations (Higham, "Accuracy and Stability of Numerical Algorithms",
  /// 2nd ed., Lemma 3.1).
  std::vector<std::vector<double>> positivity_bound;
  std::vector<std::vector<double>> derivative_a_bound;
  std::vector<std::vector<std::vector<double>>> derivative_s_bound;
  double rounding = 0.0;
};

/// Most Bernstein coefficients (indices times rate vertices) the conditions
/// may have; more is an InputError naming the degrees.
constexpr std::size_t kMaxBoxPolyaCoefficients = 20000;

/// Builds the coefficients for A(rho) = sum_t C_t rho^{e_t} (`terms`, square
/// n x n, over the parameters' box), the monomial basis `basis` (no user
/// functions; theta = (rho - offset) / scale), the Polya order d (0..12),
/// the decay rate and the rate vertices (basis.dims() entries each). Throws
/// InputError (source "box Polya conditions") for user functions in the
/// basis, a degenerate range, mismatched sizes or too many coefficients.
BoxPolyaData BuildBoxPolyaData(const std::vector<PolynomialTerm>& terms, const ParameterSet& parameters,
                               const LyapunovBasis& basis, int polya, double decay,
                               const std::vector<Eigen::VectorXd>& rate_vertices);

/// The coefficient check of a box certificate from the P_k (basis order):
/// passed when every B_m[P] and every -B_m[derivative] is positive definite
/// above its rounding allowance; margin = the least lambda_min less its
/// allowance over the derivative coefficients (a lower bound of
/// lambda_min(-(A'P + PA + 2 a P + dP/dt)) over the box and the rates);
/// p_min / p_max bound P's eigenvalues over the box. std::invalid_argument
/// for a wrong count or size of P.
struct BoxPolyaCheck {
  bool passed = false;
  double margin = 0.0;
  double p_min = 0.0;
  double p_max = 0.0;
  std::size_t coefficients = 0;
};
BoxPolyaCheck CheckBoxPolyaCertificate(const BoxPolyaData& data, const std::vector<Eigen::MatrixXd>& P);

/// True when the box conditions apply to the model: A polynomial (or
/// constant) over a parameter box.
bool BoxPolyaApplies(const LpvModel& model);

/// A's terms for the box conditions: the polynomial's terms, or one constant
/// term over `dims` parameters. Throws InputError for other forms.
std::vector<PolynomialTerm> BoxPolynomialTerms(const ParameterMatrix& a, std::size_t dims);

/// Certifies A(rho) = sum_t C_t rho^{e_t} over the box of `parameters` (with
/// their rates) by the box conditions for the class options.lyapunov
/// (constant, affine or poly:G) and Polya order options.polya_order: the
/// margin form, then the feasibility form; a feasible verdict carries the
/// guarantee kWholeSetBoxPolya. When the relaxation fails, the class's
/// feasibility form at sample points (necessary conditions) may prove the
/// class empty (infeasible, with its verified certificate); else unknown.
/// Throws InputError (source `source`) for a basis class, no parameters,
/// or invalid options, as BuildBoxPolyaData does.
CertifyReport CertifyBoxPolynomial(const std::vector<PolynomialTerm>& terms, const ParameterSet& parameters,
                                   LmiSolver& solver, const CertifyOptions& options,
                                   const std::string& source = "box Polya conditions");

/// CertifyBoxPolynomial for a model: throws InputError for a model the
/// conditions do not apply to (BoxPolyaApplies false).
CertifyReport CertifyBoxPolya(const LpvModel& model, LmiSolver& solver, const CertifyOptions& options);

}  // namespace lpv

#endif  // LPV_ANALYSIS_BOX_POLYA_H_
