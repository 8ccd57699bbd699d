#include "lpv/lmi/lmi_problem.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <utility>

#include "lpv/core/error.h"

namespace lpv {
namespace {

constexpr const char* kSource = "LMI problem";
// Relative tolerance of the symmetry check of every coefficient matrix:
// entries built from symmetric data by a few products agree to a few ulps.
constexpr double kSymmetryTolerance = 1e-12;

std::atomic<std::uint64_t> next_problem_id{1};

std::string SizeText(Eigen::Index rows, Eigen::Index cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

// Index in x (relative to the variable's offset) of entry (i, j), i <= j, of
// a symmetric n x n variable: the upper triangle row by row.
int SymmetricIndex(int i, int j, int n) { return i * n - i * (i - 1) / 2 + (j - i); }

// Largest |entry| of a sparse matrix.
double MaxAbs(const Eigen::SparseMatrix<double>& S) {
  double m = 0.0;
  for (int k = 0; k < S.outerSize(); ++k) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(S, k); it; ++it) {
      m = std::max(m, std::fabs(it.value()));
    }
  }
  return m;
}

bool IsSymmetric(const Eigen::SparseMatrix<double>& S) {
  if (S.rows() != S.cols()) return false;
  const Eigen::SparseMatrix<double> St = S.transpose();
  const Eigen::SparseMatrix<double> d = S - St;
  return MaxAbs(d) <= kSymmetryTolerance * MaxAbs(S);
}

bool IsSymmetric(const Eigen::MatrixXd& M) {
  if (M.rows() != M.cols()) return false;
  if (M.size() == 0) return true;
  return (M - M.transpose()).cwiseAbs().maxCoeff() <= kSymmetryTolerance * M.cwiseAbs().maxCoeff();
}

}  // namespace

LmiProblem::LmiProblem() : id_(next_problem_id.fetch_add(1)) {}

VariableId LmiProblem::AddVariable(const std::string& name, VariableStructure s, int rows,
                                   int cols) {
  if (name.empty()) ThrowInputError(kSource, "variable name", "must not be empty");
  for (const DecisionVariable& v : variables_) {
    if (v.name == name) ThrowInputError(kSource, "variable name", "duplicate name", name);
  }
  if (rows <= 0 || cols <= 0) {
    ThrowInputError(kSource, "variable '" + name + "'", "size must be positive",
                    SizeText(rows, cols));
  }
  DecisionVariable v;
  v.name = name;
  v.structure = s;
  v.rows = rows;
  v.cols = cols;
  v.offset = num_scalars_;
  v.num_scalars = s == VariableStructure::kSymmetric ? rows * (rows + 1) / 2 : rows * cols;
  num_scalars_ += v.num_scalars;
  variables_.push_back(v);
  const Eigen::Index old_size = objective_.size();
  objective_.conservativeResize(num_scalars_);
  objective_.tail(num_scalars_ - old_size).setZero();
  return VariableId{static_cast<int>(variables_.size()) - 1};
}

VariableId LmiProblem::AddSymmetric(const std::string& name, int n) {
  return AddVariable(name, VariableStructure::kSymmetric, n, n);
}

VariableId LmiProblem::AddFull(const std::string& name, int rows, int cols) {
  return AddVariable(name, VariableStructure::kFull, rows, cols);
}

VariableId LmiProblem::AddScalar(const std::string& name) {
  return AddVariable(name, VariableStructure::kSymmetric, 1, 1);
}

const DecisionVariable& LmiProblem::variable(VariableId v) const {
  if (v.index < 0 || v.index >= static_cast<int>(variables_.size())) {
    ThrowInputError(kSource, "variable id", "no such variable in this problem",
                    std::to_string(v.index));
  }
  return variables_[v.index];
}

LmiExpression LmiProblem::Var(VariableId v) const {
  const DecisionVariable& d = variable(v);
  if (d.rows == 1 && d.cols == 1) {
    return LmiExpression::FromScaled(id_, v.index, Eigen::MatrixXd::Ones(1, 1));
  }
  return LmiExpression::FromVariable(id_, v.index, d.rows, d.cols);
}

LmiExpression LmiProblem::Scaled(VariableId scalar, const Eigen::MatrixXd& M) const {
  const DecisionVariable& d = variable(scalar);
  if (d.rows != 1 || d.cols != 1) {
    ThrowInputError(kSource, "Scaled: variable '" + d.name + "'", "is not a scalar",
                    SizeText(d.rows, d.cols));
  }
  return LmiExpression::FromScaled(id_, scalar.index, M);
}

std::string LmiProblem::ScalarName(int k) const {
  for (const DecisionVariable& v : variables_) {
    if (k < v.offset || k >= v.offset + v.num_scalars) continue;
    if (v.num_scalars == 1) return v.name;
    const int r = k - v.offset;
    int i = 0;
    int j = 0;
    if (v.structure == VariableStructure::kFull) {
      i = r / v.cols;
      j = r % v.cols;
    } else {
      while (SymmetricIndex(i + 1, i + 1, v.rows) <= r) ++i;
      j = i + (r - SymmetricIndex(i, i, v.rows));
    }
    return v.name + "(" + std::to_string(i) + "," + std::to_string(j) + ")";
  }
  return "x[" + std::to_string(k) + "]";
}

void LmiProblem::CheckExpression(const std::string& what, const LmiExpression& F) const {
  if (F.problem_id() != 0 && F.problem_id() != id_) {
    ThrowInputError(
        kSource, what, "expression belongs to another LMI problem",
        "problem id " + std::to_string(F.problem_id()) + ", this problem " + std::to_string(id_));
  }
  const int num_vars = static_cast<int>(variables_.size());
  for (const MatrixTerm& t : F.matrix_terms()) {
    if (t.variable < 0 || t.variable >= num_vars) {
      ThrowInputError(kSource, what, "term of an unknown variable", std::to_string(t.variable));
    }
    const DecisionVariable& v = variables_[t.variable];
    const int var_rows = t.transposed ? v.cols : v.rows;
    const int var_cols = t.transposed ? v.rows : v.cols;
    if (t.left.cols() != var_rows || t.right.rows() != var_cols ||
        t.row + t.left.rows() > F.rows() || t.col + t.right.cols() > F.cols() || t.row < 0 ||
        t.col < 0) {
      ThrowInputError(
          kSource, what,
          "term of variable '" + v.name + "' does not fit its variable or the expression",
          SizeText(t.left.rows(), t.left.cols()) + " * X * " +
              SizeText(t.right.rows(), t.right.cols()));
    }
    if (!t.left.allFinite() || !t.right.allFinite()) {
      ThrowInputError(kSource, what, "NaN or inf in a coefficient of variable '" + v.name + "'");
    }
  }
  for (const ScaledTerm& t : F.scaled_terms()) {
    if (t.variable < 0 || t.variable >= num_vars) {
      ThrowInputError(kSource, what, "term of an unknown variable", std::to_string(t.variable));
    }
    const DecisionVariable& v = variables_[t.variable];
    if (v.num_scalars != 1 || t.row < 0 || t.col < 0 || t.row + t.matrix.rows() > F.rows() ||
        t.col + t.matrix.cols() > F.cols()) {
      ThrowInputError(kSource, what,
                      "scaled term of variable '" + v.name + "' is not a scalar term that fits",
                      SizeText(t.matrix.rows(), t.matrix.cols()));
    }
    if (!t.matrix.allFinite()) {
      ThrowInputError(kSource, what, "NaN or inf in a coefficient of variable '" + v.name + "'");
    }
  }
  // After the terms: a NaN in a factor L of L * e also reaches the constant
  // (NaN * 0), and the variable's name is the more useful message.
  if (!F.constant().allFinite()) {
    ThrowInputError(kSource, what, "NaN or inf in the constant term");
  }
}

void LmiProblem::AddLmi(const std::string& name, const LmiExpression& F, double margin,
                        LmiRole role) {
  const std::string what = "LMI '" + name + "'";
  if (F.rows() != F.cols()) {
    ThrowInputError(kSource, what, "matrix is not square", SizeText(F.rows(), F.cols()));
  }
  if (F.rows() == 0) ThrowInputError(kSource, what, "matrix is empty", "0x0");
  if (!(margin >= 0.0) || !std::isfinite(margin)) {
    ThrowInputError(kSource, what + ": margin", "must be finite and >= 0", FormatNumber(margin));
  }
  CheckExpression(what, F);
  const AffineCoefficients c = Coefficients(F);
  if (!IsSymmetric(c.constant)) {
    ThrowInputError(kSource, what, "constant term is not symmetric (to 1e-12 relative)");
  }
  for (std::size_t n = 0; n < c.scalars.size(); ++n) {
    if (!IsSymmetric(c.terms[n])) {
      ThrowInputError(kSource, what,
                      "coefficient matrix of " + ScalarName(c.scalars[n]) +
                          " is not symmetric (to 1e-12 relative)");
    }
  }
  lmis_.push_back(LmiConstraint{name, F, margin, role});
}

void LmiProblem::AddEquality(const std::string& name, const LmiExpression& F) {
  const std::string what = "equality '" + name + "'";
  if (F.rows() == 0 || F.cols() == 0) {
    ThrowInputError(kSource, what, "matrix is empty", SizeText(F.rows(), F.cols()));
  }
  CheckExpression(what, F);
  const AffineCoefficients c = Coefficients(F);
  bool symmetric = IsSymmetric(c.constant);
  for (std::size_t n = 0; symmetric && n < c.terms.size(); ++n) {
    symmetric = IsSymmetric(c.terms[n]);
  }
  EqualityConstraint e;
  e.name = name;
  e.F = F;
  e.symmetric = symmetric;
  equalities_.push_back(std::move(e));
}

void LmiProblem::SetObjective(const Eigen::VectorXd& c, double constant) {
  if (c.size() != num_scalars_) {
    ThrowInputError(
        kSource, "objective", "coefficient vector must have num_scalars() entries",
        std::to_string(c.size()) + " entries, " + std::to_string(num_scalars_) + " scalars");
  }
  for (Eigen::Index k = 0; k < c.size(); ++k) {
    if (!std::isfinite(c[k])) {
      ThrowInputError(kSource, "objective: coefficient of " + ScalarName(static_cast<int>(k)),
                      "must be finite", FormatNumber(c[k]));
    }
  }
  if (!std::isfinite(constant)) {
    ThrowInputError(kSource, "objective constant", "must be finite", FormatNumber(constant));
  }
  objective_ = c;
  objective_constant_ = constant;
}

Eigen::VectorXd LmiProblem::TraceFunctional(VariableId v, const Eigen::MatrixXd& W) const {
  const DecisionVariable& d = variable(v);
  if (W.rows() != d.cols || W.cols() != d.rows) {
    ThrowInputError(
        kSource, "TraceFunctional: variable '" + d.name + "'",
        "W must be cols x rows of the variable",
        SizeText(W.rows(), W.cols()) + " for a " + SizeText(d.rows, d.cols) + " variable");
  }
  if (!W.allFinite()) {
    ThrowInputError(kSource, "TraceFunctional: variable '" + d.name + "'", "NaN or inf in W");
  }
  // tr(W X) = sum_ij W(j, i) X(i, j).
  Eigen::VectorXd c = Eigen::VectorXd::Zero(num_scalars_);
  if (d.structure == VariableStructure::kFull) {
    for (int i = 0; i < d.rows; ++i) {
      for (int j = 0; j < d.cols; ++j) c[d.offset + i * d.cols + j] = W(j, i);
    }
  } else {
    for (int i = 0; i < d.rows; ++i) {
      for (int j = i; j < d.rows; ++j) {
        c[d.offset + SymmetricIndex(i, j, d.rows)] = i == j ? W(i, i) : W(i, j) + W(j, i);
      }
    }
  }
  return c;
}

void LmiProblem::SetVariableValue(VariableId v, const Eigen::MatrixXd& X, Eigen::VectorXd* x) const {
  const DecisionVariable& d = variable(v);
  if (x == nullptr || x->size() != num_scalars_) {
    ThrowInputError(kSource, "SetVariableValue: x", "must have num_scalars() entries");
  }
  if (X.rows() != d.rows || X.cols() != d.cols) {
    ThrowInputError(kSource, "SetVariableValue: X", "must be " + std::to_string(d.rows) + " x " + std::to_string(d.cols),
                    std::to_string(X.rows()) + " x " + std::to_string(X.cols()));
  }
  for (int i = 0; i < d.rows; ++i) {
    if (d.structure == VariableStructure::kFull) {
      for (int j = 0; j < d.cols; ++j) (*x)[d.offset + i * d.cols + j] = X(i, j);
    } else {
      for (int j = i; j < d.rows; ++j) (*x)[d.offset + SymmetricIndex(i, j, d.rows)] = X(i, j);
    }
  }
}

Eigen::MatrixXd LmiProblem::VariableValue(VariableId v, const Eigen::VectorXd& x) const {
  const DecisionVariable& d = variable(v);
  if (x.size() != num_scalars_) {
    ThrowInputError(
        kSource, "VariableValue: x", "must have num_scalars() entries",
        std::to_string(x.size()) + " entries, " + std::to_string(num_scalars_) + " scalars");
  }
  Eigen::MatrixXd X(d.rows, d.cols);
  if (d.structure == VariableStructure::kFull) {
    for (int i = 0; i < d.rows; ++i) {
      for (int j = 0; j < d.cols; ++j) X(i, j) = x[d.offset + i * d.cols + j];
    }
  } else {
    for (int i = 0; i < d.rows; ++i) {
      for (int j = i; j < d.rows; ++j) {
        X(i, j) = X(j, i) = x[d.offset + SymmetricIndex(i, j, d.rows)];
      }
    }
  }
  return X;
}

AffineCoefficients LmiProblem::Coefficients(const LmiExpression& F) const {
  CheckExpression("Coefficients", F);
  using Triplet = Eigen::Triplet<double>;
  std::map<int, std::vector<Triplet>> triplets;
  // Adds L.col(u) * R.row(w) at (row, col) to the coefficient of scalar k.
  auto add_outer = [&triplets](int k, const Eigen::MatrixXd& L, int u, const Eigen::MatrixXd& R,
                               int w, Eigen::Index row, Eigen::Index col) {
    std::vector<Triplet>& list = triplets[k];
    for (Eigen::Index a = 0; a < L.rows(); ++a) {
      const double la = L(a, u);
      if (la == 0.0) continue;
      for (Eigen::Index b = 0; b < R.cols(); ++b) {
        const double rb = R(w, b);
        if (rb == 0.0) continue;
        list.emplace_back(static_cast<int>(row + a), static_cast<int>(col + b), la * rb);
      }
    }
  };
  for (const MatrixTerm& t : F.matrix_terms()) {
    const DecisionVariable& v = variables_[t.variable];
    if (v.structure == VariableStructure::kFull) {
      for (int i = 0; i < v.rows; ++i) {
        for (int j = 0; j < v.cols; ++j) {
          const int k = v.offset + i * v.cols + j;
          // X = sum X(i,j) E_ij; X' = sum X(i,j) E_ji.
          if (t.transposed) {
            add_outer(k, t.left, j, t.right, i, t.row, t.col);
          } else {
            add_outer(k, t.left, i, t.right, j, t.row, t.col);
          }
        }
      }
    } else {
      for (int i = 0; i < v.rows; ++i) {
        for (int j = i; j < v.rows; ++j) {
          const int k = v.offset + SymmetricIndex(i, j, v.rows);
          add_outer(k, t.left, i, t.right, j, t.row, t.col);
          if (i != j) add_outer(k, t.left, j, t.right, i, t.row, t.col);
        }
      }
    }
  }
  for (const ScaledTerm& t : F.scaled_terms()) {
    const int k = variables_[t.variable].offset;
    std::vector<Triplet>& list = triplets[k];
    for (Eigen::Index a = 0; a < t.matrix.rows(); ++a) {
      for (Eigen::Index b = 0; b < t.matrix.cols(); ++b) {
        if (t.matrix(a, b) != 0.0) {
          list.emplace_back(static_cast<int>(t.row + a), static_cast<int>(t.col + b),
                            t.matrix(a, b));
        }
      }
    }
  }
  AffineCoefficients c;
  c.constant = F.constant();
  for (const auto& [k, list] : triplets) {
    Eigen::SparseMatrix<double> S(F.rows(), F.cols());
    S.setFromTriplets(list.begin(), list.end());
    S.prune([](Eigen::Index, Eigen::Index, double value) { return value != 0.0; });
    if (S.nonZeros() == 0) continue;
    c.scalars.push_back(k);
    c.terms.push_back(std::move(S));
  }
  return c;
}

LmiProblem LmiProblem::WithLmis(const std::vector<int>& lmis) const {
  LmiProblem sub;
  sub.id_ = id_;
  sub.num_scalars_ = num_scalars_;
  sub.variables_ = variables_;
  sub.equalities_ = equalities_;
  sub.objective_ = objective_;
  sub.objective_constant_ = objective_constant_;
  sub.lmis_.reserve(lmis.size());
  for (int b : lmis) {
    if (b < 0 || b >= static_cast<int>(lmis_.size())) {
      ThrowInputError(kSource, "WithLmis", "LMI index out of range", std::to_string(b));
    }
    sub.lmis_.push_back(lmis_[static_cast<std::size_t>(b)]);
  }
  return sub;
}

Eigen::MatrixXd LmiProblem::Evaluate(const LmiExpression& F, const Eigen::VectorXd& x) const {
  CheckExpression("Evaluate", F);
  if (x.size() != num_scalars_) {
    ThrowInputError(
        kSource, "Evaluate: x", "must have num_scalars() entries",
        std::to_string(x.size()) + " entries, " + std::to_string(num_scalars_) + " scalars");
  }
  Eigen::MatrixXd value = F.constant();
  for (const MatrixTerm& t : F.matrix_terms()) {
    const Eigen::MatrixXd X = VariableValue(VariableId{t.variable}, x);
    const Eigen::MatrixXd product = t.transposed ? Eigen::MatrixXd(t.left * X.transpose() * t.right)
                                                 : Eigen::MatrixXd(t.left * X * t.right);
    value.block(t.row, t.col, product.rows(), product.cols()) += product;
  }
  for (const ScaledTerm& t : F.scaled_terms()) {
    const double s = x[variables_[t.variable].offset];
    value.block(t.row, t.col, t.matrix.rows(), t.matrix.cols()) += s * t.matrix;
  }
  return value;
}

LmiProblem::EvaluationBound LmiProblem::EvaluateBound(const LmiExpression& F, const Eigen::VectorXd& x) const {
  CheckExpression("EvaluateBound", F);
  if (x.size() != num_scalars_) {
    ThrowInputError(
        kSource, "EvaluateBound: x", "must have num_scalars() entries",
        std::to_string(x.size()) + " entries, " + std::to_string(num_scalars_) + " scalars");
  }
  EvaluationBound bound;
  bound.magnitude = F.constant().cwiseAbs();
  Eigen::Index longest = 0;
  for (const MatrixTerm& t : F.matrix_terms()) {
    const Eigen::MatrixXd X = VariableValue(VariableId{t.variable}, x).cwiseAbs();
    const Eigen::MatrixXd product = t.transposed ? Eigen::MatrixXd(t.left.cwiseAbs() * X.transpose() * t.right.cwiseAbs())
                                                 : Eigen::MatrixXd(t.left.cwiseAbs() * X * t.right.cwiseAbs());
    bound.magnitude.block(t.row, t.col, product.rows(), product.cols()) += product;
    longest = std::max(longest, t.left.cols() + t.right.rows());
  }
  for (const ScaledTerm& t : F.scaled_terms()) {
    const double s = std::abs(x[variables_[t.variable].offset]);
    bound.magnitude.block(t.row, t.col, t.matrix.rows(), t.matrix.cols()) += s * t.matrix.cwiseAbs();
  }
  bound.chain = static_cast<int>(longest + static_cast<Eigen::Index>(F.matrix_terms().size() + F.scaled_terms().size())) + 1;
  return bound;
}

LinearEqualities LmiProblem::EqualityRows() const {
  using Triplet = Eigen::Triplet<double>;
  std::vector<Triplet> triplets;
  std::vector<double> b;
  LinearEqualities result;
  for (std::size_t e = 0; e < equalities_.size(); ++e) {
    const EqualityConstraint& eq = equalities_[e];
    const AffineCoefficients c = Coefficients(eq.F);
    // Dense row index of entry (i, j) of this constraint (-1: not a row).
    const Eigen::Index rows = eq.F.rows();
    const Eigen::Index cols = eq.F.cols();
    std::vector<int> row_of(static_cast<std::size_t>(rows * cols), -1);
    for (Eigen::Index i = 0; i < rows; ++i) {
      for (Eigen::Index j = eq.symmetric ? i : 0; j < cols; ++j) {
        row_of[static_cast<std::size_t>(i * cols + j)] = static_cast<int>(b.size());
        b.push_back(c.constant(i, j));
        result.constraint.push_back(static_cast<int>(e));
        result.entry_row.push_back(static_cast<int>(i));
        result.entry_col.push_back(static_cast<int>(j));
      }
    }
    for (std::size_t n = 0; n < c.scalars.size(); ++n) {
      const Eigen::SparseMatrix<double>& S = c.terms[n];
      for (int outer = 0; outer < S.outerSize(); ++outer) {
        for (Eigen::SparseMatrix<double>::InnerIterator it(S, outer); it; ++it) {
          const int r = row_of[static_cast<std::size_t>(it.row() * cols + it.col())];
          if (r >= 0) triplets.emplace_back(r, c.scalars[n], it.value());
        }
      }
    }
  }
  result.A.resize(static_cast<Eigen::Index>(b.size()), num_scalars_);
  result.A.setFromTriplets(triplets.begin(), triplets.end());
  result.b = Eigen::Map<const Eigen::VectorXd>(b.data(), static_cast<Eigen::Index>(b.size()));
  return result;
}

}  // namespace lpv
