// Linear matrix inequality problems as values, independent of any solver.
//
// Decision variables are scalars and matrices (symmetric or full); their
// entries form one vector x of num_scalars() scalars:
//   symmetric n x n: n(n+1)/2 scalars, the upper triangle row by row
//                    (X(0,0), X(0,1), ..., X(0,n-1), X(1,1), ...);
//   full r x c:      r*c scalars, row-major;
//   scalar:          a symmetric 1 x 1.
// An LmiExpression is an affine matrix function of x; an LMI constraint is
// F(x) >= margin * I (margin = 0: positive semidefinite; margin > 0: an
// explicit strictness margin); an equality constraint is F(x) = 0 entrywise;
// the objective is c'x (minimised). The constraint list is the block
// structure: a backend may treat every LMI as one block of a block-diagonal
// SDP.
#ifndef LPV_LMI_LMI_PROBLEM_H_
#define LPV_LMI_LMI_PROBLEM_H_

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "lpv/lmi/lmi_expression.h"

namespace lpv {

/// Shape of a decision variable.
enum class VariableStructure { kSymmetric, kFull };

/// A decision variable of an LmiProblem.
struct DecisionVariable {
  std::string name;
  VariableStructure structure = VariableStructure::kSymmetric;
  int rows = 0;
  int cols = 0;
  int offset = 0;       ///< index of its first scalar in x
  int num_scalars = 0;  ///< n(n+1)/2 (symmetric) or rows*cols (full)
};

/// How a solver may treat an LMI.
enum class LmiRole {
  /// Always part of every subproblem a solver forms.
  kRequired,
  /// One of many conditions of the same kind at sample points (grid points,
  /// vertices, rate vertices): a solver may handle these lazily (constraint
  /// generation: solve on an active subset, check the others by eigenvalues,
  /// add the violated ones), provided the answer is the one of the whole set.
  kSampled,
};

/// F(x) >= margin * I, F square and symmetric.
struct LmiConstraint {
  std::string name;
  LmiExpression F;
  double margin = 0.0;  ///< >= 0
  LmiRole role = LmiRole::kRequired;
};

/// F(x) = 0 entrywise (only the upper triangle counts when F is symmetric).
struct EqualityConstraint {
  std::string name;
  LmiExpression F;
  /// Set by AddEquality: F is square and its constant and every coefficient
  /// matrix are symmetric (to 1e-12 relative), so that only the upper
  /// triangle gives scalar equations (see LmiProblem::EqualityRows()).
  bool symmetric = false;
};

/// All scalar equations of the equality constraints: A x + b = 0, one row per
/// scalar equation, constraints in the order of equalities(); within one
/// constraint the entries (i, j) row by row, only i <= j when the constraint
/// is `symmetric`.
struct LinearEqualities {
  Eigen::SparseMatrix<double, Eigen::RowMajor> A;  ///< rows x num_scalars()
  Eigen::VectorXd b;
  std::vector<int> constraint;  ///< index into equalities() of each row
  std::vector<int> entry_row;   ///< (i, j) of F that each row equates to 0
  std::vector<int> entry_col;
};

/// Affine data of one constraint: F(x) = F0 + sum_k x_k F_k, with the F_k as
/// sparse matrices (only the k with F_k != 0 are listed, increasing k).
struct AffineCoefficients {
  Eigen::MatrixXd constant;
  std::vector<int> scalars;                       ///< the k of each F_k
  std::vector<Eigen::SparseMatrix<double>> terms;  ///< F_k, same order
};

class LmiProblem {
 public:
  LmiProblem();

  /// Adds a decision variable. Throw InputError for an empty or duplicate
  /// name or a non-positive size.
  VariableId AddSymmetric(const std::string& name, int n);
  VariableId AddFull(const std::string& name, int rows, int cols);
  VariableId AddScalar(const std::string& name);

  /// The expression X of a variable (for building constraints).
  LmiExpression Var(VariableId v) const;
  /// t * M for a scalar variable t and a constant matrix M.
  LmiExpression Scaled(VariableId scalar, const Eigen::MatrixXd& M) const;

  /// Adds F(x) >= margin I. Throws InputError (naming the constraint) when F
  /// is not square, not symmetric (to 1e-12 relative in every coefficient),
  /// has a NaN/inf entry, belongs to another problem, or margin < 0 / NaN.
  void AddLmi(const std::string& name, const LmiExpression& F, double margin = 0.0,
              LmiRole role = LmiRole::kRequired);
  /// Adds F(x) = 0. Same checks except symmetry and square shape.
  void AddEquality(const std::string& name, const LmiExpression& F);

  /// Objective: minimise c'x (+ constant). c has num_scalars() entries;
  /// throws InputError on a size mismatch or NaN/inf. Default: 0
  /// (feasibility). Variables added after SetObjective get coefficient 0 (the
  /// objective vector is extended with zeros).
  void SetObjective(const Eigen::VectorXd& c, double constant = 0.0);
  /// Coefficient vector (num_scalars() entries, zero outside X) of the linear
  /// functional tr(W X) for a variable X, for building objectives:
  /// c += TraceFunctional(X, W). W is cols x rows of X (X's shape when X is
  /// square); InputError otherwise or for NaN/inf in W.
  Eigen::VectorXd TraceFunctional(VariableId v, const Eigen::MatrixXd& W) const;

  int num_scalars() const { return num_scalars_; }
  const std::vector<DecisionVariable>& variables() const { return variables_; }
  const DecisionVariable& variable(VariableId v) const;
  const std::vector<LmiConstraint>& lmis() const { return lmis_; }
  const std::vector<EqualityConstraint>& equalities() const { return equalities_; }
  const Eigen::VectorXd& objective() const { return objective_; }
  double objective_constant() const { return objective_constant_; }

  /// Matrix value of variable v at x.
  Eigen::MatrixXd VariableValue(VariableId v, const Eigen::VectorXd& x) const;
  /// The inverse: writes X into v's scalars of *x (a symmetric variable
  /// takes X's upper triangle). InputError for a wrong size of x or X.
  void SetVariableValue(VariableId v, const Eigen::MatrixXd& X, Eigen::VectorXd* x) const;
  /// Affine data of an expression of this problem (see AffineCoefficients).
  /// For a symmetric variable the scalar X(i,j), i < j, multiplies
  /// L (E_ij + E_ji) R; exact zeros are dropped. InputError for an expression
  /// of another problem.
  AffineCoefficients Coefficients(const LmiExpression& F) const;
  /// F(x) computed from the structured terms (L X R with X = VariableValue),
  /// independently of Coefficients(). InputError for a wrong size of x or an
  /// expression of another problem.
  Eigen::MatrixXd Evaluate(const LmiExpression& F, const Eigen::VectorXd& x) const;
  /// A bound on the rounding error of Evaluate(F, x): every entry of the
  /// computed F differs from the exact F(x) by at most
  /// gamma(chain) * magnitude (entrywise), with gamma(k) = k eps / (1 - k eps)
  /// (Higham, "Accuracy and Stability of Numerical Algorithms", 2nd ed.,
  /// sections 3.1 and 3.5): magnitude = |C| + sum_t |L_t| |X_t| |R_t| + sum_s
  /// |t_s| |M_s| and chain = the number of terms plus the longest inner
  /// dimension of a product L X R, plus 1. Same errors as Evaluate.
  struct EvaluationBound {
    Eigen::MatrixXd magnitude;
    int chain = 0;
  };
  EvaluationBound EvaluateBound(const LmiExpression& F, const Eigen::VectorXd& x) const;
  /// The scalar equations of all equality constraints (see LinearEqualities).
  LinearEqualities EqualityRows() const;
  /// Human-readable name of scalar k of x: "t", "P(0,1)" (for messages).
  std::string ScalarName(int k) const;

  /// The problem with only the LMIs listed (indices into lmis(), in that
  /// order): the same variables, equalities, objective and id (its
  /// expressions are this problem's). For solvers that work on subsets of
  /// the LMIs (constraint_generation.h). InputError for an index out of range.
  LmiProblem WithLmis(const std::vector<int>& lmis) const;

  /// Unique id of this problem; expressions remember the problem they were
  /// built from.
  std::uint64_t id() const { return id_; }

 private:
  VariableId AddVariable(const std::string& name, VariableStructure s, int rows, int cols);
  void CheckExpression(const std::string& what, const LmiExpression& F) const;

  std::uint64_t id_;
  int num_scalars_ = 0;
  std::vector<DecisionVariable> variables_;
  std::vector<LmiConstraint> lmis_;
  std::vector<EqualityConstraint> equalities_;
  Eigen::VectorXd objective_;
  double objective_constant_ = 0.0;
};

}  // namespace lpv

#endif  // LPV_LMI_LMI_PROBLEM_H_
