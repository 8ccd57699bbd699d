// Matrix-valued functions of the scheduling parameters, in the forms of
// docs/formats.md: constant, polynomial ("affine" key; monomials over the
// parameters), polytopic (vertices weighted over the unit simplex, §5, §6.1)
// and gridded (one matrix per grid point, multilinear in between, §5).
#ifndef LPV_MODEL_PARAMETER_MATRIX_H_
#define LPV_MODEL_PARAMETER_MATRIX_H_

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "lpv/model/grid.h"
#include "lpv/model/interpolation.h"

namespace lpv {

/// One term c * prod_j rho_j^{e_j} of a polynomial matrix. `exponents` has
/// one non-negative entry per parameter (all zero: the constant term "1").
struct PolynomialTerm {
  std::vector<int> exponents;
  Eigen::MatrixXd coefficient;
};

/// Text of a monomial: parameter names joined by '*', repeated per power
/// ("rho*rho*th"), or "1" for the constant term. Throws std::invalid_argument
/// when exponents and names differ in length.
std::string MonomialName(const std::vector<int>& exponents, const std::vector<std::string>& names);

/// An immutable rows() x cols() matrix function M(rho) (or M(alpha) for a
/// polytope). Entries are finite; all terms/vertices/grid values have the
/// same size.
///
/// Misuse by the calling code (evaluating a polytope at rho, a wrong-sized
/// argument) throws std::invalid_argument or std::logic_error; malformed data
/// passed to a factory throws InputError (source "parameter matrix").
class ParameterMatrix {
 public:
  enum class Form {
    kConstant,    ///< M(rho) = M0.
    kPolynomial,  ///< M(rho) = sum_k C_k prod_j rho_j^{e_kj} (docs/formats.md "affine").
    kPolytopic,   ///< M(alpha) = sum_i alpha_i M_i, alpha in the unit simplex.
    kGridded,     ///< M_g at grid point g, multilinear between grid points.
  };

  /// An empty (0 x 0) constant.
  ParameterMatrix();
  /// Constant matrix. Throws InputError for a non-finite entry.
  static ParameterMatrix Constant(Eigen::MatrixXd value);
  /// Polynomial over `n_parameters` parameters. Throws InputError for no
  /// terms, an exponent vector not of length n_parameters or with a negative
  /// entry, two terms with the same exponents, coefficients of different
  /// sizes or a non-finite entry.
  static ParameterMatrix Polynomial(std::size_t n_parameters, std::vector<PolynomialTerm> terms);
  /// Polytope with vertices M_1..M_N (N >= 1, all the same size, finite).
  /// Throws InputError otherwise.
  static ParameterMatrix Polytopic(std::vector<Eigen::MatrixXd> vertices);
  /// Gridded: `values` holds grid.size() matrices, row-major over the grid
  /// (first axis slowest), all the same size and finite. Throws InputError
  /// otherwise, or when the grid has more than kMaxScheduleDims axes.
  static ParameterMatrix Gridded(RectilinearGrid grid, std::vector<Eigen::MatrixXd> values);

  Form form() const { return form_; }
  Eigen::Index rows() const { return rows_; }
  Eigen::Index cols() const { return cols_; }
  /// Number of parameters rho the function takes: 0 for constant and
  /// polytopic forms, the exponent length (polynomial) or grid dims (gridded).
  std::size_t n_parameters() const { return n_parameters_; }
  /// Number of vertices N of a polytope (0 for other forms).
  std::size_t n_vertices() const { return form_ == Form::kPolytopic ? matrices_.size() : 0; }
  /// Highest total degree of a polynomial (0 for a constant; 1 when affine).
  int Degree() const;

  /// M(rho). `rho` has n_parameters() entries (any size is accepted by a
  /// constant). Gridded: multilinear interpolation; coordinates outside the
  /// grid are clamped to its box (constant extrapolation). Polynomial:
  /// evaluated everywhere (no range check). Throws std::logic_error for a
  /// polytope (use EvaluateWeights) and std::invalid_argument for a wrong
  /// size.
  Eigen::MatrixXd Evaluate(const Eigen::VectorXd& rho) const;
  /// sum_i alpha_i M_i for a polytope (a constant returns its value). alpha has
  /// n_vertices() entries with alpha_i >= -1e-12 and |sum alpha - 1| <= 1e-9
  /// (rounding slack for weights computed in floating point). Throws
  /// std::invalid_argument otherwise, std::logic_error for other forms.
  Eigen::MatrixXd EvaluateWeights(const Eigen::VectorXd& alpha) const;
  /// dM/drho_j at rho (j < n_parameters()) for the constant (zero) and
  /// polynomial forms. Throws std::logic_error for polytopic and gridded
  /// forms (a gridded function is only piecewise differentiable), and
  /// std::invalid_argument for a wrong size or index.
  Eigen::MatrixXd Derivative(const Eigen::VectorXd& rho, std::size_t j) const;

  /// Polynomial terms (empty for other forms).
  const std::vector<PolynomialTerm>& terms() const { return terms_; }
  /// Polytope vertices or grid values (empty for other forms); for a
  /// constant, one matrix: the value.
  const std::vector<Eigen::MatrixXd>& matrices() const { return matrices_; }
  /// Grid of a gridded function (throws std::logic_error for other forms).
  const RectilinearGrid& grid() const;

 private:
  static void CheckEntries(const Eigen::MatrixXd& m, const std::string& field);
  /// Checks that every matrix of `list` (named `name` in messages) has the
  /// size of the first and finite entries.
  static void CheckMatrixList(const std::vector<Eigen::MatrixXd>& list, const std::string& name);

  Form form_ = Form::kConstant;
  Eigen::Index rows_ = 0;
  Eigen::Index cols_ = 0;
  std::size_t n_parameters_ = 0;
  std::vector<PolynomialTerm> terms_;
  /// Constant value (one matrix), polytope vertices, or grid values.
  std::vector<Eigen::MatrixXd> matrices_;
  /// Shared, immutable interpolator of a gridded function.
  std::shared_ptr<const MultilinearInterpolator> interpolator_;
};

/// Lower-case name of a form: "constant", "polynomial", "polytopic", "gridded".
const char* FormName(ParameterMatrix::Form form);

}  // namespace lpv

#endif  // LPV_MODEL_PARAMETER_MATRIX_H_
