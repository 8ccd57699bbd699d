#include "lpv/lmi/lmi_expression.h"

#include <algorithm>
#include <string>
#include <utility>

#include "lpv/core/error.h"

namespace lpv {
namespace {

constexpr const char* kSource = "LMI expression";

std::string SizeText(Eigen::Index rows, Eigen::Index cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

// The problem id of a combination of two expressions; 0 (constant) combines
// with anything, two different non-zero ids are an error.
std::uint64_t CombinedProblemId(const std::string& operation, std::uint64_t a, std::uint64_t b) {
  if (a != 0 && b != 0 && a != b) {
    ThrowInputError(kSource, operation,
                    "expressions of two different LMI problems cannot be combined",
                    "problem ids " + std::to_string(a) + " and " + std::to_string(b));
  }
  return a != 0 ? a : b;
}

bool IsEmpty(const LmiExpression& e) { return e.rows() == 0 && e.cols() == 0; }

}  // namespace

LmiExpression::LmiExpression(Eigen::Index rows, Eigen::Index cols)
    : rows_(rows), cols_(cols), constant_(Eigen::MatrixXd::Zero(rows, cols)) {
  if (rows < 0 || cols < 0) {
    ThrowInputError(kSource, "LmiExpression(rows, cols)", "negative size", SizeText(rows, cols));
  }
}

LmiExpression LmiExpression::Constant(const Eigen::MatrixXd& M) {
  LmiExpression e(M.rows(), M.cols());
  e.constant_ = M;
  return e;
}

LmiExpression& LmiExpression::operator+=(const LmiExpression& other) {
  if (rows_ != other.rows_ || cols_ != other.cols_) {
    ThrowInputError(kSource, "operator+", "sizes of the operands differ",
                    SizeText(rows_, cols_) + " + " + SizeText(other.rows_, other.cols_));
  }
  problem_id_ = CombinedProblemId("operator+", problem_id_, other.problem_id_);
  constant_ += other.constant_;
  matrix_terms_.insert(matrix_terms_.end(), other.matrix_terms_.begin(), other.matrix_terms_.end());
  scaled_terms_.insert(scaled_terms_.end(), other.scaled_terms_.begin(), other.scaled_terms_.end());
  return *this;
}

LmiExpression& LmiExpression::operator-=(const LmiExpression& other) {
  if (rows_ != other.rows_ || cols_ != other.cols_) {
    ThrowInputError(kSource, "operator-", "sizes of the operands differ",
                    SizeText(rows_, cols_) + " - " + SizeText(other.rows_, other.cols_));
  }
  LmiExpression negated = other;
  negated *= -1.0;
  return *this += negated;
}

LmiExpression& LmiExpression::operator*=(double s) {
  constant_ *= s;
  for (MatrixTerm& t : matrix_terms_) t.left *= s;
  for (ScaledTerm& t : scaled_terms_) t.matrix *= s;
  return *this;
}

LmiExpression LmiExpression::Transposed() const {
  LmiExpression e(cols_, rows_);
  e.problem_id_ = problem_id_;
  e.constant_ = constant_.transpose();
  e.matrix_terms_.reserve(matrix_terms_.size());
  for (const MatrixTerm& t : matrix_terms_) {
    // (L X R)' = R' X' L'.
    MatrixTerm u;
    u.variable = t.variable;
    u.transposed = !t.transposed;
    u.left = t.right.transpose();
    u.right = t.left.transpose();
    u.row = t.col;
    u.col = t.row;
    e.matrix_terms_.push_back(std::move(u));
  }
  e.scaled_terms_.reserve(scaled_terms_.size());
  for (const ScaledTerm& t : scaled_terms_) {
    ScaledTerm u;
    u.variable = t.variable;
    u.matrix = t.matrix.transpose();
    u.row = t.col;
    u.col = t.row;
    e.scaled_terms_.push_back(std::move(u));
  }
  return e;
}

LmiExpression LmiExpression::Symmetrized() const {
  if (rows_ != cols_) {
    ThrowInputError(kSource, "Symmetrized", "expression is not square", SizeText(rows_, cols_));
  }
  LmiExpression e = *this;
  e += Transposed();
  return e;
}

LmiExpression LmiExpression::Block(const std::vector<std::vector<LmiExpression>>& blocks) {
  const std::size_t block_rows = blocks.size();
  const std::size_t block_cols = blocks.empty() ? 0 : blocks.front().size();
  for (std::size_t i = 0; i < block_rows; ++i) {
    if (blocks[i].size() != block_cols) {
      ThrowInputError(kSource, "Block: block row " + std::to_string(i),
                      "every block row must have the same number of blocks",
                      std::to_string(blocks[i].size()) + " blocks, block row 0 has " +
                          std::to_string(block_cols));
    }
  }
  // Heights of block rows and widths of block columns, from the non-empty
  // blocks (-1: not yet known; stays 0 when every block is empty).
  std::vector<Eigen::Index> heights(block_rows, -1);
  std::vector<Eigen::Index> widths(block_cols, -1);
  std::uint64_t problem_id = 0;
  for (std::size_t i = 0; i < block_rows; ++i) {
    for (std::size_t j = 0; j < block_cols; ++j) {
      const LmiExpression& b = blocks[i][j];
      const std::string where =
          "Block: block (" + std::to_string(i) + ", " + std::to_string(j) + ")";
      problem_id = CombinedProblemId(where, problem_id, b.problem_id());
      if (IsEmpty(b)) continue;
      if (heights[i] >= 0 && heights[i] != b.rows()) {
        ThrowInputError(
            kSource, where, "height differs from the other blocks of its block row",
            SizeText(b.rows(), b.cols()) + ", block row height " + std::to_string(heights[i]));
      }
      if (widths[j] >= 0 && widths[j] != b.cols()) {
        ThrowInputError(
            kSource, where, "width differs from the other blocks of its block column",
            SizeText(b.rows(), b.cols()) + ", block column width " + std::to_string(widths[j]));
      }
      heights[i] = b.rows();
      widths[j] = b.cols();
    }
  }
  std::vector<Eigen::Index> row_offset(block_rows + 1, 0);
  std::vector<Eigen::Index> col_offset(block_cols + 1, 0);
  for (std::size_t i = 0; i < block_rows; ++i) {
    row_offset[i + 1] = row_offset[i] + std::max<Eigen::Index>(heights[i], 0);
  }
  for (std::size_t j = 0; j < block_cols; ++j) {
    col_offset[j + 1] = col_offset[j] + std::max<Eigen::Index>(widths[j], 0);
  }
  LmiExpression e(row_offset[block_rows], col_offset[block_cols]);
  e.problem_id_ = problem_id;
  for (std::size_t i = 0; i < block_rows; ++i) {
    for (std::size_t j = 0; j < block_cols; ++j) {
      const LmiExpression& b = blocks[i][j];
      if (IsEmpty(b)) continue;
      const Eigen::Index r0 = row_offset[i];
      const Eigen::Index c0 = col_offset[j];
      e.constant_.block(r0, c0, b.rows(), b.cols()) = b.constant_;
      for (MatrixTerm t : b.matrix_terms_) {
        t.row += r0;
        t.col += c0;
        e.matrix_terms_.push_back(std::move(t));
      }
      for (ScaledTerm t : b.scaled_terms_) {
        t.row += r0;
        t.col += c0;
        e.scaled_terms_.push_back(std::move(t));
      }
    }
  }
  return e;
}

LmiExpression LmiExpression::FromVariable(std::uint64_t problem_id, int variable, int var_rows,
                                          int var_cols) {
  LmiExpression e(var_rows, var_cols);
  e.problem_id_ = problem_id;
  MatrixTerm t;
  t.variable = variable;
  t.left = Eigen::MatrixXd::Identity(var_rows, var_rows);
  t.right = Eigen::MatrixXd::Identity(var_cols, var_cols);
  e.matrix_terms_.push_back(std::move(t));
  return e;
}

LmiExpression LmiExpression::FromScaled(std::uint64_t problem_id, int variable,
                                        const Eigen::MatrixXd& M) {
  LmiExpression e(M.rows(), M.cols());
  e.problem_id_ = problem_id;
  ScaledTerm t;
  t.variable = variable;
  t.matrix = M;
  e.scaled_terms_.push_back(std::move(t));
  return e;
}

LmiExpression operator*(const Eigen::MatrixXd& L, const LmiExpression& e) {
  if (L.cols() != e.rows()) {
    ThrowInputError(kSource, "operator* (matrix * expression)",
                    "the matrix must have as many columns as the expression has rows",
                    SizeText(L.rows(), L.cols()) + " * " + SizeText(e.rows(), e.cols()));
  }
  LmiExpression r(L.rows(), e.cols());
  r.problem_id_ = e.problem_id_;
  r.constant_ = L * e.constant_;
  r.matrix_terms_.reserve(e.matrix_terms_.size());
  for (const MatrixTerm& t : e.matrix_terms_) {
    MatrixTerm u = t;
    u.left = L.middleCols(t.row, t.left.rows()) * t.left;
    u.row = 0;
    r.matrix_terms_.push_back(std::move(u));
  }
  r.scaled_terms_.reserve(e.scaled_terms_.size());
  for (const ScaledTerm& t : e.scaled_terms_) {
    ScaledTerm u = t;
    u.matrix = L.middleCols(t.row, t.matrix.rows()) * t.matrix;
    u.row = 0;
    r.scaled_terms_.push_back(std::move(u));
  }
  return r;
}

LmiExpression operator*(const LmiExpression& e, const Eigen::MatrixXd& R) {
  if (R.rows() != e.cols()) {
    ThrowInputError(kSource, "operator* (expression * matrix)",
                    "the matrix must have as many rows as the expression has columns",
                    SizeText(e.rows(), e.cols()) + " * " + SizeText(R.rows(), R.cols()));
  }
  LmiExpression r(e.rows(), R.cols());
  r.problem_id_ = e.problem_id_;
  r.constant_ = e.constant_ * R;
  r.matrix_terms_.reserve(e.matrix_terms_.size());
  for (const MatrixTerm& t : e.matrix_terms_) {
    MatrixTerm u = t;
    u.right = t.right * R.middleRows(t.col, t.right.cols());
    u.col = 0;
    r.matrix_terms_.push_back(std::move(u));
  }
  r.scaled_terms_.reserve(e.scaled_terms_.size());
  for (const ScaledTerm& t : e.scaled_terms_) {
    ScaledTerm u = t;
    u.matrix = t.matrix * R.middleRows(t.col, t.matrix.cols());
    u.col = 0;
    r.scaled_terms_.push_back(std::move(u));
  }
  return r;
}

LmiExpression operator+(LmiExpression a, const LmiExpression& b) {
  a += b;
  return a;
}

LmiExpression operator-(LmiExpression a, const LmiExpression& b) {
  a -= b;
  return a;
}

LmiExpression operator-(LmiExpression a) {
  a *= -1.0;
  return a;
}

LmiExpression operator*(double s, LmiExpression e) {
  e *= s;
  return e;
}

LmiExpression operator*(LmiExpression e, double s) {
  e *= s;
  return e;
}

}  // namespace lpv
