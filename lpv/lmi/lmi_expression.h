// Affine matrix expressions in the decision variables of an LmiProblem,
// kept in structured form so that backends can exploit it:
//   F(x) = C + sum_t  P_t ( L_t X_t R_t )  +  sum_s  P_s ( t_s M_s )
// where X_t is a decision matrix (or its transpose), t_s a scalar variable,
// L, R, M constant matrices and P places the term at a (row, col) offset of
// F (so that block matrices need no copies of the coefficients).
// Built with the arithmetic below, e.g. the Lyapunov inequality term
//   A'P + PA  ==  A.transpose() * P + P * A   (P = problem.Var(p)).
// Expressions are values; sizes are checked on every operation (InputError).
#ifndef LPV_LMI_LMI_EXPRESSION_H_
#define LPV_LMI_LMI_EXPRESSION_H_

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace lpv {

/// Handle to a decision variable (index into LmiProblem::variables()).
struct VariableId {
  int index = -1;
};

/// L * X * R placed at (row, col); X = variable (transposed if `transposed`).
struct MatrixTerm {
  int variable = -1;
  bool transposed = false;
  Eigen::MatrixXd left;   ///< rows x var_rows (after transposition)
  Eigen::MatrixXd right;  ///< var_cols x cols
  Eigen::Index row = 0;
  Eigen::Index col = 0;
};

/// t * M placed at (row, col) for a scalar variable t.
struct ScaledTerm {
  int variable = -1;
  Eigen::MatrixXd matrix;
  Eigen::Index row = 0;
  Eigen::Index col = 0;
};

/// An affine matrix function of the scalars of one LmiProblem (or a constant),
/// in the structured form above. A value type; every operation checks sizes
/// and that at most one problem's variables appear (InputError otherwise).
class LmiExpression {
 public:
  /// The 0 x 0 empty expression.
  LmiExpression() = default;
  /// The rows x cols zero matrix.
  LmiExpression(Eigen::Index rows, Eigen::Index cols);
  /// A constant matrix (no problem attached).
  static LmiExpression Constant(const Eigen::MatrixXd& M);

  Eigen::Index rows() const { return rows_; }
  Eigen::Index cols() const { return cols_; }
  const Eigen::MatrixXd& constant() const { return constant_; }
  const std::vector<MatrixTerm>& matrix_terms() const { return matrix_terms_; }
  const std::vector<ScaledTerm>& scaled_terms() const { return scaled_terms_; }
  /// Id of the problem whose variables appear (0: constant expression).
  std::uint64_t problem_id() const { return problem_id_; }

  /// Sums and differences of equal-size expressions of the same problem
  /// (InputError otherwise).
  LmiExpression& operator+=(const LmiExpression& other);
  LmiExpression& operator-=(const LmiExpression& other);
  LmiExpression& operator*=(double s);
  LmiExpression Transposed() const;
  /// E + E'.
  LmiExpression Symmetrized() const;

  /// Block matrix [[E00, E01, ...], ...]; every row of blocks has the same
  /// number of blocks; heights agree along a block row and widths along a
  /// block column; an empty (0 x 0) expression stands for a zero block of the
  /// size its row and column imply. InputError otherwise.
  static LmiExpression Block(const std::vector<std::vector<LmiExpression>>& blocks);

  /// Internal constructors used by LmiProblem (variables with their shapes):
  /// X itself (one MatrixTerm with identity factors), and t * M.
  static LmiExpression FromVariable(std::uint64_t problem_id, int variable, int var_rows,
                                    int var_cols);
  static LmiExpression FromScaled(std::uint64_t problem_id, int variable,
                                  const Eigen::MatrixXd& M);

  friend LmiExpression operator*(const Eigen::MatrixXd& L, const LmiExpression& e);
  friend LmiExpression operator*(const LmiExpression& e, const Eigen::MatrixXd& R);

 private:
  Eigen::Index rows_ = 0;
  Eigen::Index cols_ = 0;
  Eigen::MatrixXd constant_;
  std::vector<MatrixTerm> matrix_terms_;
  std::vector<ScaledTerm> scaled_terms_;
  std::uint64_t problem_id_ = 0;
};

/// a + b and a - b (equal sizes, same problem; InputError otherwise).
LmiExpression operator+(LmiExpression a, const LmiExpression& b);
LmiExpression operator-(LmiExpression a, const LmiExpression& b);
/// -a.
LmiExpression operator-(LmiExpression a);
/// s * e and e * s: every term and the constant scaled.
LmiExpression operator*(double s, LmiExpression e);
LmiExpression operator*(LmiExpression e, double s);
/// L * e (L has e.rows() columns) and e * R (R has e.cols() rows).
LmiExpression operator*(const Eigen::MatrixXd& L, const LmiExpression& e);
LmiExpression operator*(const LmiExpression& e, const Eigen::MatrixXd& R);

}  // namespace lpv

#endif  // LPV_LMI_LMI_EXPRESSION_H_
