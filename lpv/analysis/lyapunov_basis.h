// Parameter-dependent Lyapunov matrices P(rho) = sum_k phi_k(rho) P_k (§6.2):
// the classes users choose (`constant`, `affine`, `poly:G`, `basis:f1,f2,...`),
// the basis phi_k they stand for, and the rate vertices at which the term
// sum_j dP/drho_j * rho_j' must be checked.
//
// `basis:f1,...,fm` is the LPVTools style (Balas, Hjartarson, Packard &
// Seiler, "LPVTools: a toolbox for modeling, analysis and synthesis of
// parameter varying control systems"; its `basis` objects): P(rho) = P_0 +
// sum_k f_k(rho) P_k with user functions f_k of the physical parameters
// (1/rho, sqrt(rho), rho^2, sin(rho), ...; lpv/core/expression.h), whose
// partial derivatives are formed symbolically here rather than supplied by
// hand. Each f_k, its gradient and its Hessian must be defined and bounded
// over the whole parameter box (checked by interval arithmetic when the
// basis is made), so that the rate term and the whole-set refinement bounds
// exist.
//
// The basis is in normalised coordinates theta_j = (rho_j - c_j) / h_j, with
// c_j the middle and h_j the half-width of parameter j's range, so theta is
// in [-1, 1] and the matrices P_k are of comparable size.
//
// P may depend only on parameters whose rate is bounded (a number, an
// interval, or 0 for time-invariant parameters): the rate term of a parameter
// that moves arbitrarily fast is unbounded unless dP/drho_j = 0. Parameters
// with an unbounded rate are therefore left out of the basis (P is constant
// in them), which is the standard treatment (Wu, Yang, Packard & Becker,
// "Induced L2-norm control for LPV systems with bounded parameter variation
// rates", Int. J. Robust Nonlinear Control 6, 1996).
#ifndef LPV_ANALYSIS_LYAPUNOV_BASIS_H_
#define LPV_ANALYSIS_LYAPUNOV_BASIS_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "lpv/analysis/matrix_function.h"
#include "lpv/core/expression.h"
#include "lpv/model/parameter.h"

namespace lpv {

/// A class of Lyapunov functions V = x' P(rho) x.
struct LyapunovClass {
  enum class Kind {
    kConstant,    ///< P constant: quadratic stability, any rate (§6.1).
    kAffine,      ///< P_0 + sum_j theta_j P_j.
    kPolynomial,  ///< all monomials in theta of total degree <= degree.
    kBasis,       ///< P_0 + sum_k f_k(rho) P_k, user functions f_k.
  };
  Kind kind = Kind::kConstant;
  int degree = 0;  ///< 0 (constant or basis), 1 (affine) or G >= 1 (poly:G)
  /// kBasis: the functions' texts (parsed against the parameter names when
  /// the basis is made).
  std::vector<std::string> functions;

  /// Parses "constant", "affine", "poly:G" (G an integer, 1 <= G <= 8) or
  /// "basis:f1,f2,..." (1 to 16 non-empty expressions separated by commas
  /// outside parentheses). Throws InputError (source `source`, field
  /// "lyapunov") otherwise.
  static LyapunovClass Parse(const std::string& text, const std::string& source = "lyapunov class");
  /// "constant", "affine", "poly:G" or "basis:f1,f2,...".
  std::string ToString() const;
};

/// A user basis function of the physical parameters with its derivatives.
struct BasisFunction {
  std::string text;                             ///< as the user wrote it
  Expression value;                             ///< f
  std::vector<Expression> gradient;             ///< df/drho_j
  std::vector<std::vector<Expression>> hessian;  ///< hessian[j][i] = d2f/drho_j drho_i
};

/// Parses `text` over the parameters' names and checks it: it must depend on
/// at least one parameter, only on parameters with a bounded rate, and be
/// defined and bounded with its first and second derivatives over the whole
/// box (interval enclosures on up to 4096 sub-boxes). Throws InputError
/// (source `source`, field "lyapunov") naming the function and the rule.
BasisFunction MakeBasisFunction(const std::string& text, const ParameterSet& parameters,
                                const std::string& source = "lyapunov class");

/// The basis of a class over a parameter set.
struct LyapunovBasis {
  /// theta_j = (rho_j - offset_j) / scale_j (one entry per parameter).
  Eigen::VectorXd offset;
  Eigen::VectorXd scale;
  /// Exponent vectors of the monomials phi_k (one entry per parameter each);
  /// the first is the constant term (all zero). Graded order: by total
  /// degree, then lexicographically with the first parameter highest.
  std::vector<std::vector<int>> exponents;
  /// User functions, after the monomials (physical coordinates rho).
  std::vector<BasisFunction> functions;
  /// Conditioning of the user functions: term exponents.size() + k is
  /// phi_k = sum_i mix(k, i) f_i(rho) + shift(k). Empty (the default) means
  /// phi_k = f_k; ConditionUserFunctions sets them.
  Eigen::MatrixXd mix;
  Eigen::VectorXd shift;
  /// Per parameter: P depends on it (its rate is bounded).
  std::vector<bool> depends;

  /// Number of terms: the monomials, then the user functions.
  std::size_t size() const { return exponents.size() + functions.size(); }
  std::size_t dims() const { return static_cast<std::size_t>(offset.size()); }
  /// phi_k(rho) for every k (size() entries). rho has dims() entries
  /// (std::invalid_argument otherwise).
  Eigen::VectorXd Values(const Eigen::VectorXd& rho) const;
  /// d phi_k / d rho_j at rho (size() entries).
  Eigen::VectorXd Derivatives(const Eigen::VectorXd& rho, std::size_t j) const;
  /// d phi_k / dt = sum_j v_j d phi_k / d rho_j at rho for the parameter
  /// rates v (dims() entries; parameters P does not depend on contribute
  /// nothing): the weights of dP/dt at a rate vertex (size() entries).
  /// std::invalid_argument for a wrong size of rho or v.
  Eigen::VectorXd RateDerivatives(const Eigen::VectorXd& rho, const Eigen::VectorXd& v) const;
  /// P(rho) = sum_k phi_k(rho) P_k as a MatrixFunction (polynomial, plus an
  /// expression function for user functions), from the size() symmetric
  /// n x n matrices P_k (std::invalid_argument for a wrong count or sizes).
  MatrixFunctionPtr Function(const std::vector<Eigen::MatrixXd>& P) const;
  /// The coefficients of the user functions f_i themselves (not of the
  /// conditioned phi_k): P(rho) = monomial terms + sum_k shift_k P_{m+k} +
  /// sum_i f_i(rho) C_i with C_i = sum_k mix(k, i) P_{m+k}; the P_k as given
  /// when there is no conditioning. P must have size() entries (checked by
  /// Function and DerivativeFunction, which call this).
  std::vector<Eigen::MatrixXd> UserCoefficients(const std::vector<Eigen::MatrixXd>& P) const;
  /// P in the user's terms: size() matrices U with P(rho) = sum over the
  /// monomials U_k phi_k + sum_i f_i(rho) U_{m+i}, the conditioning's shift
  /// folded into the constant monomial (the first). P itself without user
  /// functions. std::invalid_argument for a wrong count.
  std::vector<Eigen::MatrixXd> UserForm(const std::vector<Eigen::MatrixXd>& P) const;
  /// dP/drho_j as a MatrixFunction (the zero function when P does not depend
  /// on parameter j).
  MatrixFunctionPtr DerivativeFunction(const std::vector<Eigen::MatrixXd>& P, std::size_t j) const;
};

/// Replaces the user functions' terms by combinations phi = mix f + shift
/// that are centred and orthonormal over `points` (phi's values there have
/// mean 0 and orthonormal columns scaled by sqrt(points.size())), so that
/// the LMI is well conditioned even for nearly collinear functions (over
/// the grid 2:7, the centred values of rho, rho^2, 1/rho and sqrt(rho) have
/// singular values from 38 down to 1.2e-3, and Ipopt failed on them
/// unconditioned). The function space, and so every LMI optimum, is
/// unchanged. MakeLyapunovBasis calls it on a lattice over the box. Throws
/// InputError (source "lyapunov class", field "lyapunov") when the
/// functions and the constant are linearly dependent over the points
/// (a singular value below 1e-9 of the largest, e.g. p and 2*p + 1); no-op
/// for a basis without user functions or no points; std::invalid_argument
/// for points of the wrong size.
void ConditionUserFunctions(LyapunovBasis* basis, const std::vector<Eigen::VectorXd>& points);

/// The basis of `lyapunov` over `parameters` (parameters with an unbounded
/// rate left out; see the file comment). A parameterless set gives the
/// constant basis. Never throws for a constant, affine or polynomial class;
/// a basis class throws InputError as MakeBasisFunction and
/// ConditionUserFunctions do, or for a parameterless set. Its user
/// functions are conditioned over a lattice of the box (33 points per axis
/// the functions depend on, fewer in several dimensions so that there are
/// at most 4096, but never fewer than 3 per axis).
LyapunovBasis MakeLyapunovBasis(const LyapunovClass& lyapunov, const ParameterSet& parameters);

/// The rate vectors rho' at which the rate term must be checked: the
/// Cartesian product, over the parameters P depends on, of their rate-bound
/// vertices (lo, hi; one vertex 0 for a time-invariant parameter); zero for
/// the others (dP/drho_j = 0 there, so their rate does not enter). One
/// vertex (all zeros) when P depends on no parameter. First parameter
/// slowest, lower vertex first.
std::vector<Eigen::VectorXd> RateVertices(const LyapunovBasis& basis, const ParameterSet& parameters);

}  // namespace lpv

#endif  // LPV_ANALYSIS_LYAPUNOV_BASIS_H_
