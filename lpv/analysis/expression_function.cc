#include "lpv/analysis/expression_function.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "lpv/core/error.h"

namespace lpv {

namespace {

double SpectralNorm(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return 0.0;
  if (m.rows() == 1 || m.cols() == 1) return m.norm();
  return Eigen::JacobiSVD<Eigen::MatrixXd>(m).singularValues()(0);
}

class ExpressionFunction final : public MatrixFunction {
 public:
  ExpressionFunction(std::vector<ExpressionTerm> terms, std::size_t dims) : terms_(std::move(terms)), dims_(dims) {
    for (const ExpressionTerm& t : terms_) {
      norms_.push_back(SpectralNorm(t.coefficient));
      // Second derivatives, symbolically (the curvature bound).
      std::vector<Expression> h(dims_ * dims_);
      for (std::size_t i = 0; i < dims_; ++i) {
        for (std::size_t j = 0; j <= i; ++j) {
          h[i * dims_ + j] = t.gradient[i].Derivative(j);
          h[j * dims_ + i] = h[i * dims_ + j];
        }
      }
      hessians_.push_back(std::move(h));
    }
  }

  Eigen::Index rows() const override { return terms_.front().coefficient.rows(); }
  Eigen::Index cols() const override { return terms_.front().coefficient.cols(); }
  std::size_t dims() const override { return dims_; }

  Eigen::MatrixXd Evaluate(const Eigen::VectorXd& rho) const override {
    Check(rho);
    Eigen::MatrixXd f = Eigen::MatrixXd::Zero(rows(), cols());
    for (const ExpressionTerm& t : terms_) f += t.g.Evaluate(rho.data(), dims_) * t.coefficient;
    return f;
  }

  Eigen::MatrixXd Derivative(const Eigen::VectorXd& rho, std::size_t i) const override {
    Check(rho);
    if (i >= dims_) throw std::invalid_argument("expression function: derivative index out of range");
    Eigen::MatrixXd f = Eigen::MatrixXd::Zero(rows(), cols());
    for (const ExpressionTerm& t : terms_) f += t.gradient[i].Evaluate(rho.data(), dims_) * t.coefficient;
    return f;
  }

  CellBound Bound(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const override {
    Check(lo);
    Check(hi);
    std::vector<Interval> box(dims_);
    for (std::size_t i = 0; i < dims_; ++i) {
      if (!(lo(static_cast<Eigen::Index>(i)) <= hi(static_cast<Eigen::Index>(i)))) {
        throw std::invalid_argument("expression function bound: lo > hi on axis " + std::to_string(i));
      }
      box[i] = Interval::Of(lo(static_cast<Eigen::Index>(i)), hi(static_cast<Eigen::Index>(i)));
    }
    const Eigen::VectorXd centre = 0.5 * (lo + hi);
    CellBound bound;
    bound.value = TermBound(box, centre, [](const ExpressionTerm& t) -> const Expression& { return t.g; });
    bound.slope.resize(dims_);
    for (std::size_t i = 0; i < dims_; ++i) {
      bound.slope[i] =
          TermBound(box, centre, [i](const ExpressionTerm& t) -> const Expression& { return t.gradient[i]; });
    }
    bound.curvature.resize(dims_ * dims_);
    for (std::size_t k = 0; k < dims_ * dims_; ++k) {
      const std::size_t i = k / dims_, j = k % dims_;
      if (j < i) {
        bound.curvature[k] = bound.curvature[j * dims_ + i];
        continue;
      }
      bound.curvature[k] = TermBound(box, centre, [this, k](const ExpressionTerm& t) -> const Expression& {
        return hessians_[static_cast<std::size_t>(&t - terms_.data())][k];
      });
    }
    return bound;
  }

  std::vector<std::vector<double>> Breakpoints() const override { return std::vector<std::vector<double>>(dims_); }

 private:
  void Check(const Eigen::VectorXd& rho) const {
    if (static_cast<std::size_t>(rho.size()) != dims_) {
      throw std::invalid_argument("expression function: rho has " + std::to_string(rho.size()) +
                                  " entries, the function takes " + std::to_string(dims_));
    }
  }

  // ||sum_k h_k(c) M_k|| + sum_k dev(H_k, h_k(c)) ||M_k|| for h_k = pick(term k).
  template <class Pick>
  double TermBound(const std::vector<Interval>& box, const Eigen::VectorXd& centre, Pick pick) const {
    Eigen::MatrixXd at_centre = Eigen::MatrixXd::Zero(rows(), cols());
    double spread = 0.0;
    for (std::size_t k = 0; k < terms_.size(); ++k) {
      const Expression& h = pick(terms_[k]);
      if (norms_[k] == 0.0) continue;
      const double y = h.Evaluate(centre.data(), dims_);
      const Interval range = h.Enclose(box);
      if (!range.defined() || !std::isfinite(y)) return kUndefinedBound;
      at_centre += y * terms_[k].coefficient;
      spread += std::max({range.hi - y, y - range.lo, 0.0}) * norms_[k];
    }
    const double b = SpectralNorm(at_centre) + spread;
    return std::isfinite(b) ? std::min(b, kUndefinedBound) : kUndefinedBound;
  }

  std::vector<ExpressionTerm> terms_;
  std::vector<double> norms_;
  std::vector<std::vector<Expression>> hessians_;  // per term, dims^2 (row-major)
  std::size_t dims_;
};

}  // namespace

MatrixFunctionPtr MakeExpressionFunction(std::vector<ExpressionTerm> terms, std::size_t dims) {
  const char* source = "matrix function";
  if (terms.empty()) ThrowInputError(source, "terms", "an expression function needs at least one term");
  for (const ExpressionTerm& t : terms) {
    if (t.coefficient.rows() != terms.front().coefficient.rows() ||
        t.coefficient.cols() != terms.front().coefficient.cols()) {
      ThrowInputError(source, "terms", "coefficients of different sizes");
    }
    if (!t.coefficient.allFinite()) ThrowInputError(source, "terms", "non-finite coefficient");
    if (t.gradient.size() != dims) ThrowInputError(source, "terms", "a gradient needs one entry per parameter");
  }
  return std::make_shared<ExpressionFunction>(std::move(terms), dims);
}

}  // namespace lpv
