#include "lpv/model/parameter_matrix.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <utility>

#include "lpv/core/error.h"

namespace lpv {

namespace {

constexpr const char* kSource = "parameter matrix";

std::string SizeText(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

void CheckArgumentSize(const Eigen::VectorXd& v, std::size_t n, const char* what) {
  if (static_cast<std::size_t>(v.size()) != n) {
    throw std::invalid_argument(std::string("ParameterMatrix::") + what + ": argument has " +
                                std::to_string(v.size()) + " entries, expected " +
                                std::to_string(n));
  }
}

// Integer power by repeated multiplication (exact for small exponents, the
// only kind a polynomial model has).
double Power(double x, int e) {
  double r = 1.0;
  for (int k = 0; k < e; ++k) r *= x;
  return r;
}

}  // namespace

std::string MonomialName(const std::vector<int>& exponents, const std::vector<std::string>& names) {
  if (exponents.size() != names.size()) {
    throw std::invalid_argument("MonomialName: exponents and names differ in length");
  }
  std::string text;
  for (std::size_t j = 0; j < exponents.size(); ++j) {
    for (int k = 0; k < exponents[j]; ++k) {
      if (!text.empty()) text += "*";
      text += names[j];
    }
  }
  return text.empty() ? std::string("1") : text;
}

const char* FormName(ParameterMatrix::Form form) {
  switch (form) {
    case ParameterMatrix::Form::kConstant:
      return "constant";
    case ParameterMatrix::Form::kPolynomial:
      return "polynomial";
    case ParameterMatrix::Form::kPolytopic:
      return "polytopic";
    case ParameterMatrix::Form::kGridded:
      return "gridded";
  }
  return "unknown";
}

ParameterMatrix::ParameterMatrix() { matrices_.emplace_back(0, 0); }

void ParameterMatrix::CheckEntries(const Eigen::MatrixXd& m, const std::string& field) {
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (!std::isfinite(m(r, c))) {
        ThrowInputError(kSource, field + "[" + std::to_string(r) + "][" + std::to_string(c) + "]",
                        "entry is not finite", FormatNumber(m(r, c)));
      }
    }
  }
}

void ParameterMatrix::CheckMatrixList(const std::vector<Eigen::MatrixXd>& list,
                                      const std::string& name) {
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string field = name + "[" + std::to_string(i) + "]";
    if (list[i].rows() != list[0].rows() || list[i].cols() != list[0].cols()) {
      ThrowInputError(kSource, field,
                      "size differs from " + name + "[0] (" + SizeText(list[0]) + ")",
                      SizeText(list[i]));
    }
    CheckEntries(list[i], field);
  }
}

ParameterMatrix ParameterMatrix::Constant(Eigen::MatrixXd value) {
  CheckEntries(value, "value");
  ParameterMatrix m;
  m.rows_ = value.rows();
  m.cols_ = value.cols();
  m.matrices_.assign(1, std::move(value));
  return m;
}

ParameterMatrix ParameterMatrix::Polynomial(std::size_t n_parameters,
                                            std::vector<PolynomialTerm> terms) {
  if (terms.empty()) ThrowInputError(kSource, "terms", "a polynomial needs at least one term");
  std::set<std::vector<int>> seen;
  for (std::size_t k = 0; k < terms.size(); ++k) {
    const std::string field = "terms[" + std::to_string(k) + "]";
    const PolynomialTerm& term = terms[k];
    if (term.exponents.size() != n_parameters) {
      ThrowInputError(kSource, field + ".exponents",
                      "expected " + std::to_string(n_parameters) + " exponents",
                      std::to_string(term.exponents.size()));
    }
    for (int e : term.exponents) {
      if (e < 0)
        ThrowInputError(kSource, field + ".exponents", "negative exponent", std::to_string(e));
    }
    if (!seen.insert(term.exponents).second) {
      ThrowInputError(kSource, field, "duplicate monomial (same exponents as an earlier term)");
    }
    if (term.coefficient.rows() != terms[0].coefficient.rows() ||
        term.coefficient.cols() != terms[0].coefficient.cols()) {
      ThrowInputError(kSource, field + ".coefficient",
                      "size differs from terms[0] (" + SizeText(terms[0].coefficient) + ")",
                      SizeText(term.coefficient));
    }
    CheckEntries(term.coefficient, field + ".coefficient");
  }
  ParameterMatrix m;
  m.form_ = Form::kPolynomial;
  m.rows_ = terms[0].coefficient.rows();
  m.cols_ = terms[0].coefficient.cols();
  m.n_parameters_ = n_parameters;
  m.matrices_.clear();
  m.terms_ = std::move(terms);
  return m;
}

ParameterMatrix ParameterMatrix::Polytopic(std::vector<Eigen::MatrixXd> vertices) {
  if (vertices.empty())
    ThrowInputError(kSource, "vertices", "a polytope needs at least one vertex");
  CheckMatrixList(vertices, "vertices");
  ParameterMatrix m;
  m.form_ = Form::kPolytopic;
  m.rows_ = vertices[0].rows();
  m.cols_ = vertices[0].cols();
  m.matrices_ = std::move(vertices);
  return m;
}

ParameterMatrix ParameterMatrix::Gridded(RectilinearGrid grid,
                                         std::vector<Eigen::MatrixXd> values) {
  if (grid.dims() == 0) ThrowInputError(kSource, "grid", "a gridded matrix needs a grid with axes");
  if (values.size() != grid.size()) {
    ThrowInputError(kSource, "values",
                    "expected one matrix per grid point (" + std::to_string(grid.size()) + ")",
                    std::to_string(values.size()));
  }
  CheckMatrixList(values, "values");
  ParameterMatrix m;
  m.form_ = Form::kGridded;
  m.rows_ = values[0].rows();
  m.cols_ = values[0].cols();
  m.n_parameters_ = grid.dims();
  m.interpolator_ = std::make_shared<const MultilinearInterpolator>(grid);
  m.matrices_ = std::move(values);
  return m;
}

int ParameterMatrix::Degree() const {
  int degree = 0;
  for (const PolynomialTerm& term : terms_) {
    int total = 0;
    for (int e : term.exponents) total += e;
    degree = std::max(degree, total);
  }
  return degree;
}

const RectilinearGrid& ParameterMatrix::grid() const {
  if (form_ != Form::kGridded)
    throw std::logic_error("ParameterMatrix::grid: not a gridded matrix");
  return interpolator_->grid();
}

Eigen::MatrixXd ParameterMatrix::Evaluate(const Eigen::VectorXd& rho) const {
  switch (form_) {
    case Form::kConstant:
      return matrices_[0];
    case Form::kPolytopic:
      throw std::logic_error(
          "ParameterMatrix::Evaluate: a polytopic matrix takes simplex weights "
          "(EvaluateWeights)");
    case Form::kPolynomial: {
      CheckArgumentSize(rho, n_parameters_, "Evaluate");
      Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(rows_, cols_);
      for (const PolynomialTerm& term : terms_) {
        double factor = 1.0;
        for (std::size_t j = 0; j < n_parameters_; ++j) {
          factor *= Power(rho[static_cast<Eigen::Index>(j)], term.exponents[j]);
        }
        sum += factor * term.coefficient;
      }
      return sum;
    }
    case Form::kGridded:
      break;
  }
  CheckArgumentSize(rho, n_parameters_, "Evaluate");
  CellLocation location;
  interpolator_->Locate(rho.data(), &location);
  CornerWeights corners;
  interpolator_->Weights(location, &corners);
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(rows_, cols_);
  for (std::size_t c = 0; c < corners.count; ++c) {
    if (corners.weight[c] != 0.0) sum += corners.weight[c] * matrices_[corners.index[c]];
  }
  return sum;
}

Eigen::MatrixXd ParameterMatrix::EvaluateWeights(const Eigen::VectorXd& alpha) const {
  if (form_ == Form::kConstant) return matrices_[0];
  if (form_ != Form::kPolytopic) {
    throw std::logic_error("ParameterMatrix::EvaluateWeights: only for polytopic matrices");
  }
  CheckArgumentSize(alpha, matrices_.size(), "EvaluateWeights");
  // Slack for weights computed in floating point (a few ulps per entry).
  constexpr double kNegativeSlack = 1e-12;
  constexpr double kSumSlack = 1e-9;
  if (!alpha.allFinite() || alpha.minCoeff() < -kNegativeSlack ||
      std::abs(alpha.sum() - 1.0) > kSumSlack) {
    throw std::invalid_argument(
        "ParameterMatrix::EvaluateWeights: weights are not in the unit simplex");
  }
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(rows_, cols_);
  for (std::size_t i = 0; i < matrices_.size(); ++i) {
    sum += alpha[static_cast<Eigen::Index>(i)] * matrices_[i];
  }
  return sum;
}

Eigen::MatrixXd ParameterMatrix::Derivative(const Eigen::VectorXd& rho, std::size_t j) const {
  switch (form_) {
    case Form::kConstant:
      return Eigen::MatrixXd::Zero(rows_, cols_);
    case Form::kPolytopic:
      throw std::logic_error("ParameterMatrix::Derivative: a polytope has no parameter derivative");
    case Form::kGridded:
      throw std::logic_error(
          "ParameterMatrix::Derivative: a gridded matrix is only piecewise "
          "differentiable");
    case Form::kPolynomial:
      break;
  }
  CheckArgumentSize(rho, n_parameters_, "Derivative");
  if (j >= n_parameters_) {
    throw std::invalid_argument("ParameterMatrix::Derivative: parameter index " +
                                std::to_string(j) + " out of range");
  }
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(rows_, cols_);
  for (const PolynomialTerm& term : terms_) {
    if (term.exponents[j] == 0) continue;
    double factor =
        term.exponents[j] * Power(rho[static_cast<Eigen::Index>(j)], term.exponents[j] - 1);
    for (std::size_t i = 0; i < n_parameters_; ++i) {
      if (i != j) factor *= Power(rho[static_cast<Eigen::Index>(i)], term.exponents[i]);
    }
    sum += factor * term.coefficient;
  }
  return sum;
}

}  // namespace lpv
