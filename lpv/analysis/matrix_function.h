// Matrix-valued functions of the scheduling parameters over a box, with
// rigorous bounds on their size and slope over any cell of the box.
//
// The whole-set certificates of lpv/analysis (whole_set_check.h) need, for a
// cell [lo, hi] of the parameter box, upper bounds on sup ||F(rho)||_2,
// sup ||dF/drho_i||_2 and sup ||d2F/drho_i drho_j||_2 over the cell: a
// condition that holds with margin at the cell's centre then holds on the
// whole cell when the margin exceeds the slope bound times the half-widths
// (first order), or when the first-order Taylor model at the centre keeps it
// at the cell's corners by more than the curvature bound's remainder (second
// order). Each function says where it is smooth:
// Breakpoints() lists, per axis, the interior points (grid lines of a
// gridded table) that a cell must not straddle.
//
// Forms: constant, polynomial (in shifted and scaled coordinates
// (rho_j - offset_j) / scale_j, so that a Lyapunov basis over a box is well
// conditioned), gridded (multilinear between grid points, constant outside
// the grid as ParameterMatrix), sums, products, transposes and scalings of
// these, and any function that supplies its own value, derivative and bounds
// (a plant with rational coefficients, e.g. the lesson's g = 1 / (1 + 0.8 rho)).
//
// Misuse by the calling code (a wrong-sized argument, lo > hi, a cell that
// straddles a breakpoint) throws std::invalid_argument; malformed data passed
// to a factory throws InputError (source "matrix function").
#ifndef LPV_ANALYSIS_MATRIX_FUNCTION_H_
#define LPV_ANALYSIS_MATRIX_FUNCTION_H_

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <vector>

#include "lpv/model/parameter_matrix.h"

namespace lpv {

/// Bounds over one cell: value >= sup ||F||_2, slope[i] >= sup ||dF/drho_i||_2
/// (dims() entries), both finite and >= 0; curvature[i * dims() + j] >=
/// sup ||d2F/drho_i drho_j||_2 (dims()^2 entries, symmetric), or empty when
/// the function gives no second-order bound (a composition with such a
/// function has none either; the refinement then uses the slopes only).
struct CellBound {
  double value = 0.0;
  std::vector<double> slope;
  std::vector<double> curvature;
};

/// An immutable rows() x cols() matrix function of rho (dims() entries).
class MatrixFunction {
 public:
  virtual ~MatrixFunction() = default;
  virtual Eigen::Index rows() const = 0;
  virtual Eigen::Index cols() const = 0;
  /// Number of parameters rho the function takes.
  virtual std::size_t dims() const = 0;
  /// F(rho); rho has dims() entries (std::invalid_argument otherwise).
  virtual Eigen::MatrixXd Evaluate(const Eigen::VectorXd& rho) const = 0;
  /// dF/drho_i at rho. At a breakpoint the one-sided derivative from above
  /// (from below at the last point of an axis). std::invalid_argument for a
  /// wrong size or index.
  virtual Eigen::MatrixXd Derivative(const Eigen::VectorXd& rho, std::size_t i) const = 0;
  /// Bounds over the cell lo <= rho <= hi (entrywise; lo_i == hi_i allowed).
  /// std::invalid_argument for wrong sizes, lo_i > hi_i, or a breakpoint of
  /// axis i strictly inside (lo_i, hi_i).
  virtual CellBound Bound(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const = 0;
  /// Per axis (dims() lists), the increasing points where the function may
  /// fail to be smooth; empty lists for a smooth function.
  virtual std::vector<std::vector<double>> Breakpoints() const = 0;
  /// diag(left) F diag(right) as a function of the same kind, whose bounds
  /// are those of the rescaled data (not of F times the scales), or null
  /// when this function cannot be rescaled that way (a function that
  /// supplies its own values). Called through RescaledFunction, which
  /// checks the sizes.
  virtual std::shared_ptr<const MatrixFunction> Rescaled(const Eigen::VectorXd& left,
                                                         const Eigen::VectorXd& right) const {
    (void)left;
    (void)right;
    return nullptr;
  }
};

using MatrixFunctionPtr = std::shared_ptr<const MatrixFunction>;

/// One term c * prod_j ((rho_j - offset_j) / scale_j)^{e_j} of a polynomial.
using PolynomialTerms = std::vector<PolynomialTerm>;

/// Constant matrix over `dims` parameters.
MatrixFunctionPtr MakeConstantFunction(Eigen::MatrixXd value, std::size_t dims);

/// Polynomial sum_k C_k prod_j ((rho_j - offset_j) / scale_j)^{e_kj} over
/// dims = offset.size() parameters. Bounds: the polynomial is re-expanded
/// about the cell's centre c, F(c + d) = sum_b D_b d^b, and sup ||F|| <=
/// sum_b ||D_b||_2 r^b (r the half-widths), which tends to ||F(c)|| as the
/// cell shrinks; likewise for each derivative. Throws InputError for no
/// terms, exponent vectors of the wrong length or with negative entries,
/// coefficients of different sizes, non-finite data, or scale_j <= 0.
MatrixFunctionPtr MakePolynomialFunction(PolynomialTerms terms, Eigen::VectorXd offset,
                                         Eigen::VectorXd scale);

/// A ParameterMatrix of the constant, polynomial or gridded form as a
/// MatrixFunction over `dims` parameters (dims must equal n_parameters() for
/// the polynomial and gridded forms). Gridded bounds are exact over any cell
/// inside one grid cell: a multilinear function's norm is largest at a corner
/// of the cell, and its derivative along i is constant in rho_i and
/// multilinear in the others. Outside the grid's box the function is
/// constant (clamped) along the axes concerned. Throws std::invalid_argument
/// for the polytopic form or a dims mismatch.
MatrixFunctionPtr MakeFunction(const ParameterMatrix& matrix, std::size_t dims);

/// A polytopic ParameterMatrix as the linear function sum_i alpha_i M_i of
/// the simplex weights (n_vertices parameters, each in [0, 1]), evaluated
/// over the non-zero weights only (a vertex costs one copy, however many
/// vertices there are); a constant matrix as a constant over n_vertices
/// parameters. std::invalid_argument for another form or a vertex count that
/// differs.
MatrixFunctionPtr WeightFunction(const ParameterMatrix& matrix, std::size_t n_vertices);
/// sum_i w_i M_i over terms.size() weights (terms of one size, finite;
/// std::invalid_argument / InputError otherwise). Bounds: sum_i max(|lo_i|,
/// |hi_i|) ||M_i||_2, slopes ||M_i||_2, no curvature.
MatrixFunctionPtr WeightedSum(std::vector<Eigen::MatrixXd> terms);

/// a + b (same sizes and dims; std::invalid_argument otherwise).
MatrixFunctionPtr Sum(MatrixFunctionPtr a, MatrixFunctionPtr b);
/// a * b (a.cols() == b.rows(), same dims). Bounds: ||ab|| <= ||a|| ||b||,
/// ||(ab)'|| <= ||a'|| ||b|| + ||a|| ||b'||.
MatrixFunctionPtr Product(MatrixFunctionPtr a, MatrixFunctionPtr b);
/// s * a for a finite scalar s.
MatrixFunctionPtr Scaled(double s, MatrixFunctionPtr a);
/// a' (the same bounds).
MatrixFunctionPtr Transposed(MatrixFunctionPtr a);
/// The block matrix [[F00, F01, ...], ...] (every block row has the same
/// number of blocks; heights agree along a row, widths down a column; all
/// functions over the same parameters; std::invalid_argument otherwise).
/// Bounds: ||[F_ij]||_2 <= sqrt(sum_ij ||F_ij||_2^2), and the same for each
/// derivative.
MatrixFunctionPtr Block(std::vector<std::vector<MatrixFunctionPtr>> blocks);
/// diag(left) f(rho) diag(right) (left: f.rows() entries, right: f.cols();
/// finite; std::invalid_argument otherwise), built from the rescaled data of
/// every constant, polynomial and gridded leaf so that its cell bounds are as
/// tight as f's; exact when the scales are powers of two. Null when a part
/// of f cannot be rescaled (MatrixFunction::Rescaled).
MatrixFunctionPtr RescaledFunction(const MatrixFunction& f, const Eigen::VectorXd& left,
                                   const Eigen::VectorXd& right);
/// A non-owning handle to `f` for building compositions inside a scope
/// where `f` outlives them.
MatrixFunctionPtr Borrowed(const MatrixFunction& f);
/// `f` with its last Evaluate and Bound results remembered (keyed by the
/// exact arguments), so that a leaf shared by several compositions is
/// computed once per cell. Not thread-safe (one cache per instance).
MatrixFunctionPtr Cached(MatrixFunctionPtr f);

/// Union of the breakpoints of several functions, per axis, sorted, without
/// duplicates (all must have the same dims).
std::vector<std::vector<double>> MergedBreakpoints(const std::vector<MatrixFunctionPtr>& functions,
                                                   std::size_t dims);

}  // namespace lpv

#endif  // LPV_ANALYSIS_MATRIX_FUNCTION_H_
