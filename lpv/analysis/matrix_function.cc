#include "lpv/analysis/matrix_function.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "lpv/core/error.h"

namespace lpv {

namespace {

constexpr const char* kSource = "matrix function";

double SpectralNorm(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return 0.0;
  if (m.rows() == 1 || m.cols() == 1) return m.norm();
  return Eigen::JacobiSVD<Eigen::MatrixXd>(m).singularValues()(0);
}

void CheckPoint(const Eigen::VectorXd& rho, std::size_t dims, const char* what) {
  if (static_cast<std::size_t>(rho.size()) != dims) {
    throw std::invalid_argument(std::string(what) + ": rho has " + std::to_string(rho.size()) +
                                " entries, the function takes " + std::to_string(dims));
  }
}

void CheckIndex(std::size_t i, std::size_t dims) {
  if (i >= dims) {
    throw std::invalid_argument("matrix function: derivative index " + std::to_string(i) +
                                " >= dims " + std::to_string(dims));
  }
}

void CheckCell(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, std::size_t dims,
               const std::vector<std::vector<double>>& breakpoints) {
  CheckPoint(lo, dims, "matrix function bound (lo)");
  CheckPoint(hi, dims, "matrix function bound (hi)");
  for (std::size_t i = 0; i < dims; ++i) {
    if (!(lo(i) <= hi(i))) {
      throw std::invalid_argument("matrix function bound: lo > hi on axis " + std::to_string(i));
    }
    if (i < breakpoints.size()) {
      for (double b : breakpoints[i]) {
        if (b > lo(i) && b < hi(i)) {
          throw std::invalid_argument("matrix function bound: the cell [" + std::to_string(lo(i)) +
                                      ", " + std::to_string(hi(i)) + "] of axis " +
                                      std::to_string(i) + " straddles the breakpoint " +
                                      std::to_string(b));
        }
      }
    }
  }
}

// ---------------------------------------------------------------- constant

class ConstantFunction final : public MatrixFunction {
 public:
  ConstantFunction(Eigen::MatrixXd value, std::size_t dims)
      : value_(std::move(value)), dims_(dims), norm_(SpectralNorm(value_)) {}
  Eigen::Index rows() const override { return value_.rows(); }
  Eigen::Index cols() const override { return value_.cols(); }
  std::size_t dims() const override { return dims_; }
  Eigen::MatrixXd Evaluate(const Eigen::VectorXd& rho) const override {
    CheckPoint(rho, dims_, "constant function");
    return value_;
  }
  Eigen::MatrixXd Derivative(const Eigen::VectorXd& rho, std::size_t i) const override {
    CheckPoint(rho, dims_, "constant function");
    CheckIndex(i, dims_);
    return Eigen::MatrixXd::Zero(value_.rows(), value_.cols());
  }
  CellBound Bound(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const override {
    CheckCell(lo, hi, dims_, {});
    return {norm_, std::vector<double>(dims_, 0.0), std::vector<double>(dims_ * dims_, 0.0)};
  }
  std::vector<std::vector<double>> Breakpoints() const override {
    return std::vector<std::vector<double>>(dims_);
  }
  MatrixFunctionPtr Rescaled(const Eigen::VectorXd& left, const Eigen::VectorXd& right) const override {
    return std::make_shared<ConstantFunction>(left.asDiagonal() * value_ * right.asDiagonal(), dims_);
  }

 private:
  Eigen::MatrixXd value_;
  std::size_t dims_;
  double norm_;
};

// --------------------------------------------------------- weighted sum

// sum_i w_i M_i, linear in the weights w (a polytope's vertices weighted by
// the simplex coordinates): evaluated as the combination it is, only over
// the non-zero weights, so that a vertex costs one copy whatever the number
// of vertices.
class WeightedSumFunction final : public MatrixFunction {
 public:
  static MatrixFunctionPtr Make(std::vector<Eigen::MatrixXd> terms) {
    return std::make_shared<WeightedSumFunction>(std::move(terms));
  }
  explicit WeightedSumFunction(std::vector<Eigen::MatrixXd> terms) : terms_(std::move(terms)) {
    norms_.reserve(terms_.size());
    for (const Eigen::MatrixXd& m : terms_) norms_.push_back(SpectralNorm(m));
  }
  Eigen::Index rows() const override { return terms_.front().rows(); }
  Eigen::Index cols() const override { return terms_.front().cols(); }
  std::size_t dims() const override { return terms_.size(); }
  Eigen::MatrixXd Evaluate(const Eigen::VectorXd& w) const override {
    CheckPoint(w, dims(), "weighted sum");
    Eigen::MatrixXd value = Eigen::MatrixXd::Zero(rows(), cols());
    for (std::size_t i = 0; i < terms_.size(); ++i) {
      const double wi = w(static_cast<Eigen::Index>(i));
      if (wi == 1.0) {
        value += terms_[i];
      } else if (wi != 0.0) {
        value += wi * terms_[i];
      }
    }
    return value;
  }
  Eigen::MatrixXd Derivative(const Eigen::VectorXd& w, std::size_t i) const override {
    CheckPoint(w, dims(), "weighted sum");
    CheckIndex(i, dims());
    return terms_[i];
  }
  CellBound Bound(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const override {
    CheckCell(lo, hi, dims(), {});
    CellBound b;
    b.slope = norms_;
    b.curvature.assign(dims() * dims(), 0.0);
    for (std::size_t i = 0; i < terms_.size(); ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      b.value += std::max(std::abs(lo(ii)), std::abs(hi(ii))) * norms_[i];
    }
    return b;
  }
  std::vector<std::vector<double>> Breakpoints() const override {
    return std::vector<std::vector<double>>(dims());
  }
  MatrixFunctionPtr Rescaled(const Eigen::VectorXd& left, const Eigen::VectorXd& right) const override {
    std::vector<Eigen::MatrixXd> terms;
    terms.reserve(terms_.size());
    for (const Eigen::MatrixXd& m : terms_) terms.push_back(left.asDiagonal() * m * right.asDiagonal());
    return std::make_shared<WeightedSumFunction>(std::move(terms));
  }

 private:
  std::vector<Eigen::MatrixXd> terms_;
  std::vector<double> norms_;
};

// -------------------------------------------------------------- polynomial

class PolynomialFunction final : public MatrixFunction {
 public:
  PolynomialFunction(PolynomialTerms terms, Eigen::VectorXd offset, Eigen::VectorXd scale)
      : terms_(std::move(terms)), offset_(std::move(offset)), scale_(std::move(scale)) {}
  Eigen::Index rows() const override { return terms_.front().coefficient.rows(); }
  Eigen::Index cols() const override { return terms_.front().coefficient.cols(); }
  std::size_t dims() const override { return static_cast<std::size_t>(offset_.size()); }

  Eigen::MatrixXd Evaluate(const Eigen::VectorXd& rho) const override {
    CheckPoint(rho, dims(), "polynomial function");
    Eigen::MatrixXd f = Eigen::MatrixXd::Zero(rows(), cols());
    for (const PolynomialTerm& term : terms_) {
      double m = 1.0;
      for (std::size_t j = 0; j < dims(); ++j) m *= std::pow(Theta(rho, j), term.exponents[j]);
      f += m * term.coefficient;
    }
    return f;
  }

  Eigen::MatrixXd Derivative(const Eigen::VectorXd& rho, std::size_t i) const override {
    CheckPoint(rho, dims(), "polynomial function");
    CheckIndex(i, dims());
    Eigen::MatrixXd f = Eigen::MatrixXd::Zero(rows(), cols());
    for (const PolynomialTerm& term : terms_) {
      if (term.exponents[i] == 0) continue;
      double m = term.exponents[i] / scale_(static_cast<Eigen::Index>(i));
      for (std::size_t j = 0; j < dims(); ++j) {
        m *= std::pow(Theta(rho, j), term.exponents[j] - (j == i ? 1 : 0));
      }
      f += m * term.coefficient;
    }
    return f;
  }

  CellBound Bound(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const override {
    CheckCell(lo, hi, dims(), {});
    const std::size_t d = dims();
    const Eigen::VectorXd centre = 0.5 * (lo + hi);
    // Half-widths in the scaled coordinates theta.
    Eigen::VectorXd radius(static_cast<Eigen::Index>(d));
    for (std::size_t j = 0; j < d; ++j) {
      const auto jj = static_cast<Eigen::Index>(j);
      radius(jj) = 0.5 * (hi(jj) - lo(jj)) / scale_(jj);
    }
    // F(c + delta) = sum_b D_b dtheta^b: expand each monomial binomially.
    std::map<std::vector<int>, Eigen::MatrixXd> expansion;
    for (const PolynomialTerm& term : terms_) {
      std::vector<int> b(d, 0);
      ExpandTerm(term, centre, 0, 1.0, &b, &expansion);
    }
    CellBound bound;
    bound.slope.assign(d, 0.0);
    bound.curvature.assign(d * d, 0.0);
    // |theta^e| <= prod_j r_j^{e_j} on the cell (e >= 0).
    auto power = [&](const std::vector<int>& e) {
      double p = 1.0;
      for (std::size_t j = 0; j < d; ++j) p *= std::pow(radius(static_cast<Eigen::Index>(j)), e[j]);
      return p;
    };
    for (const auto& [b, D] : expansion) {
      const double norm = SpectralNorm(D);
      if (norm == 0.0) continue;
      bound.value += norm * power(b);
      std::vector<int> e = b;
      for (std::size_t i = 0; i < d; ++i) {
        if (b[i] == 0) continue;
        const double si = scale_(static_cast<Eigen::Index>(i));
        --e[i];
        bound.slope[i] += norm * b[i] / si * power(e);
        // d2/drho_i drho_j of theta^b: b_i b_j / (s_i s_j) theta^{b - e_i - e_j}
        // (i != j), b_i (b_i - 1) / s_i^2 theta^{b - 2 e_i} (i == j).
        for (std::size_t j = 0; j < d; ++j) {
          if (e[j] == 0) continue;
          const double sj = scale_(static_cast<Eigen::Index>(j));
          --e[j];
          bound.curvature[i * d + j] += norm * b[i] * (e[j] + 1) / (si * sj) * power(e);
          ++e[j];
        }
        ++e[i];
      }
    }
    return bound;
  }

  std::vector<std::vector<double>> Breakpoints() const override {
    return std::vector<std::vector<double>>(dims());
  }
  MatrixFunctionPtr Rescaled(const Eigen::VectorXd& left, const Eigen::VectorXd& right) const override {
    PolynomialTerms terms = terms_;
    for (PolynomialTerm& t : terms) t.coefficient = left.asDiagonal() * t.coefficient * right.asDiagonal();
    return std::make_shared<PolynomialFunction>(std::move(terms), offset_, scale_);
  }

 private:
  double Theta(const Eigen::VectorXd& rho, std::size_t j) const {
    const auto jj = static_cast<Eigen::Index>(j);
    return (rho(jj) - offset_(jj)) / scale_(jj);
  }

  // Adds coefficient * prod_j binom(e_j, b_j) theta_c,j^(e_j - b_j) to
  // expansion[b] for every b <= e, recursively over the axes.
  void ExpandTerm(const PolynomialTerm& term, const Eigen::VectorXd& centre, std::size_t axis,
                  double factor, std::vector<int>* b,
                  std::map<std::vector<int>, Eigen::MatrixXd>* expansion) const {
    if (axis == dims()) {
      auto it = expansion->find(*b);
      if (it == expansion->end()) {
        expansion->emplace(*b, factor * term.coefficient);
      } else {
        it->second += factor * term.coefficient;
      }
      return;
    }
    const int e = term.exponents[axis];
    const double theta = Theta(centre, axis);
    double binomial = 1.0;
    for (int k = 0; k <= e; ++k) {
      (*b)[axis] = k;
      ExpandTerm(term, centre, axis + 1, factor * binomial * std::pow(theta, e - k), b, expansion);
      binomial = binomial * (e - k) / (k + 1);
    }
    (*b)[axis] = 0;
  }

  PolynomialTerms terms_;
  Eigen::VectorXd offset_;
  Eigen::VectorXd scale_;
};

// ----------------------------------------------------------------- gridded

class GriddedFunction final : public MatrixFunction {
 public:
  explicit GriddedFunction(ParameterMatrix matrix) : matrix_(std::move(matrix)) {
    const RectilinearGrid& grid = matrix_.grid();
    for (std::size_t i = 0; i < grid.dims(); ++i) breakpoints_.push_back(grid.axis(i).points);
  }
  Eigen::Index rows() const override { return matrix_.rows(); }
  Eigen::Index cols() const override { return matrix_.cols(); }
  std::size_t dims() const override { return breakpoints_.size(); }

  Eigen::MatrixXd Evaluate(const Eigen::VectorXd& rho) const override {
    CheckPoint(rho, dims(), "gridded function");
    return matrix_.Evaluate(rho);
  }

  Eigen::MatrixXd Derivative(const Eigen::VectorXd& rho, std::size_t i) const override {
    CheckPoint(rho, dims(), "gridded function");
    CheckIndex(i, dims());
    return PieceDerivative(rho, i, rho(static_cast<Eigen::Index>(i)));
  }

  CellBound Bound(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const override {
    CheckCell(lo, hi, dims(), breakpoints_);
    const std::size_t d = dims();
    CellBound bound;
    bound.slope.assign(d, 0.0);
    bound.curvature.assign(d * d, 0.0);
    // The function is multilinear on the cell: the norm of it and of each
    // derivative is convex along every axis, hence largest at a corner.
    const std::size_t corners = std::size_t{1} << d;
    Eigen::VectorXd corner(static_cast<Eigen::Index>(d));
    for (std::size_t c = 0; c < corners; ++c) {
      for (std::size_t j = 0; j < d; ++j) {
        const auto jj = static_cast<Eigen::Index>(j);
        corner(jj) = ((c >> j) & 1U) ? hi(jj) : lo(jj);
      }
      bound.value = std::max(bound.value, SpectralNorm(matrix_.Evaluate(corner)));
      for (std::size_t i = 0; i < d; ++i) {
        if ((c >> i) & 1U) continue;  // one corner per pair along axis i
        const auto ii = static_cast<Eigen::Index>(i);
        const double piece = lo(ii) < hi(ii) ? 0.5 * (lo(ii) + hi(ii)) : lo(ii);
        bound.slope[i] = std::max(bound.slope[i], SpectralNorm(PieceDerivative(corner, i, piece)));
        // Multilinear: d2/drho_i^2 = 0; the mixed derivative along i, j is
        // constant in rho_i and rho_j and multilinear in the others, so
        // largest at a corner of theirs.
        for (std::size_t j = i + 1; j < d; ++j) {
          if ((c >> j) & 1U) continue;
          const auto jj = static_cast<Eigen::Index>(j);
          const double piece_j = lo(jj) < hi(jj) ? 0.5 * (lo(jj) + hi(jj)) : lo(jj);
          const double m = SpectralNorm(PieceMixedDerivative(corner, i, piece, j, piece_j));
          bound.curvature[i * d + j] = std::max(bound.curvature[i * d + j], m);
          bound.curvature[j * d + i] = bound.curvature[i * d + j];
        }
      }
    }
    return bound;
  }

  std::vector<std::vector<double>> Breakpoints() const override { return breakpoints_; }
  MatrixFunctionPtr Rescaled(const Eigen::VectorXd& left, const Eigen::VectorXd& right) const override {
    std::vector<Eigen::MatrixXd> values;
    values.reserve(matrix_.matrices().size());
    for (const Eigen::MatrixXd& v : matrix_.matrices()) values.push_back(left.asDiagonal() * v * right.asDiagonal());
    return std::make_shared<GriddedFunction>(ParameterMatrix::Gridded(matrix_.grid(), std::move(values)));
  }

 private:
  // Derivative along i of the piece containing `piece` (from above at a grid
  // point, from below at the last one; zero outside the grid), at rho with
  // rho_i replaced by the piece's ends: exact for a multilinear piece.
  Eigen::MatrixXd PieceDerivative(const Eigen::VectorXd& rho, std::size_t i, double piece) const {
    const std::vector<double>& axis = breakpoints_[i];
    if (axis.size() < 2 || piece < axis.front() || piece > axis.back()) {
      return Eigen::MatrixXd::Zero(rows(), cols());
    }
    std::size_t k = static_cast<std::size_t>(
        std::upper_bound(axis.begin(), axis.end(), piece) - axis.begin());
    k = std::min(std::max<std::size_t>(k, 1), axis.size() - 1);  // piece in [axis[k-1], axis[k]]
    Eigen::VectorXd a = rho;
    Eigen::VectorXd b = rho;
    const auto ii = static_cast<Eigen::Index>(i);
    a(ii) = axis[k - 1];
    b(ii) = axis[k];
    return (matrix_.Evaluate(b) - matrix_.Evaluate(a)) / (axis[k] - axis[k - 1]);
  }

  // Mixed derivative along i and j (i != j) of the piece containing
  // (piece_i, piece_j), at rho with rho_i, rho_j replaced by the pieces'
  // ends; zero where either axis has no piece there.
  Eigen::MatrixXd PieceMixedDerivative(const Eigen::VectorXd& rho, std::size_t i, double piece_i,
                                       std::size_t j, double piece_j) const {
    std::size_t ki = 0, kj = 0;
    if (!PieceOf(i, piece_i, &ki) || !PieceOf(j, piece_j, &kj)) {
      return Eigen::MatrixXd::Zero(rows(), cols());
    }
    const std::vector<double>& ai = breakpoints_[i];
    const std::vector<double>& aj = breakpoints_[j];
    const auto ii = static_cast<Eigen::Index>(i);
    const auto jj = static_cast<Eigen::Index>(j);
    Eigen::VectorXd x = rho;
    auto at = [&](double vi, double vj) {
      x(ii) = vi;
      x(jj) = vj;
      return matrix_.Evaluate(x);
    };
    const Eigen::MatrixXd diff = at(ai[ki], aj[kj]) - at(ai[ki - 1], aj[kj]) - at(ai[ki], aj[kj - 1]) +
                                 at(ai[ki - 1], aj[kj - 1]);
    return diff / ((ai[ki] - ai[ki - 1]) * (aj[kj] - aj[kj - 1]));
  }

  // The piece [axis[k-1], axis[k]] of axis i containing `piece` (as
  // PieceDerivative); false outside the grid or for a single point.
  bool PieceOf(std::size_t i, double piece, std::size_t* k) const {
    const std::vector<double>& axis = breakpoints_[i];
    if (axis.size() < 2 || piece < axis.front() || piece > axis.back()) return false;
    std::size_t m = static_cast<std::size_t>(std::upper_bound(axis.begin(), axis.end(), piece) - axis.begin());
    *k = std::min(std::max<std::size_t>(m, 1), axis.size() - 1);
    return true;
  }

  ParameterMatrix matrix_;
  std::vector<std::vector<double>> breakpoints_;
};

// ------------------------------------------------------------ compositions

void CheckSameDims(const MatrixFunction& a, const MatrixFunction& b, const char* what) {
  if (a.dims() != b.dims()) {
    throw std::invalid_argument(std::string(what) + ": functions over " + std::to_string(a.dims()) +
                                " and " + std::to_string(b.dims()) + " parameters");
  }
}

class SumFunction final : public MatrixFunction {
 public:
  SumFunction(MatrixFunctionPtr a, MatrixFunctionPtr b) : a_(std::move(a)), b_(std::move(b)) {}
  Eigen::Index rows() const override { return a_->rows(); }
  Eigen::Index cols() const override { return a_->cols(); }
  std::size_t dims() const override { return a_->dims(); }
  Eigen::MatrixXd Evaluate(const Eigen::VectorXd& rho) const override {
    return a_->Evaluate(rho) + b_->Evaluate(rho);
  }
  Eigen::MatrixXd Derivative(const Eigen::VectorXd& rho, std::size_t i) const override {
    return a_->Derivative(rho, i) + b_->Derivative(rho, i);
  }
  CellBound Bound(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const override {
    CellBound x = a_->Bound(lo, hi);
    const CellBound y = b_->Bound(lo, hi);
    x.value += y.value;
    for (std::size_t i = 0; i < x.slope.size(); ++i) x.slope[i] += y.slope[i];
    if (x.curvature.empty() || y.curvature.empty()) {
      x.curvature.clear();
    } else {
      for (std::size_t k = 0; k < x.curvature.size(); ++k) x.curvature[k] += y.curvature[k];
    }
    return x;
  }
  std::vector<std::vector<double>> Breakpoints() const override {
    return MergedBreakpoints({a_, b_}, dims());
  }
  MatrixFunctionPtr Rescaled(const Eigen::VectorXd& left, const Eigen::VectorXd& right) const override {
    MatrixFunctionPtr a = a_->Rescaled(left, right), b = b_->Rescaled(left, right);
    if (!a || !b) return nullptr;
    return std::make_shared<SumFunction>(std::move(a), std::move(b));
  }

 private:
  MatrixFunctionPtr a_, b_;
};

class ProductFunction final : public MatrixFunction {
 public:
  ProductFunction(MatrixFunctionPtr a, MatrixFunctionPtr b) : a_(std::move(a)), b_(std::move(b)) {}
  Eigen::Index rows() const override { return a_->rows(); }
  Eigen::Index cols() const override { return b_->cols(); }
  std::size_t dims() const override { return a_->dims(); }
  Eigen::MatrixXd Evaluate(const Eigen::VectorXd& rho) const override {
    return a_->Evaluate(rho) * b_->Evaluate(rho);
  }
  Eigen::MatrixXd Derivative(const Eigen::VectorXd& rho, std::size_t i) const override {
    return a_->Derivative(rho, i) * b_->Evaluate(rho) + a_->Evaluate(rho) * b_->Derivative(rho, i);
  }
  CellBound Bound(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const override {
    const CellBound x = a_->Bound(lo, hi);
    const CellBound y = b_->Bound(lo, hi);
    CellBound z;
    z.value = x.value * y.value;
    const std::size_t d = x.slope.size();
    z.slope.resize(d);
    for (std::size_t i = 0; i < d; ++i) {
      z.slope[i] = x.slope[i] * y.value + x.value * y.slope[i];
    }
    // d2(AB)/drho_i drho_j = A_ij B + A_i B_j + A_j B_i + A B_ij.
    if (!x.curvature.empty() && !y.curvature.empty()) {
      z.curvature.resize(d * d);
      for (std::size_t i = 0; i < d; ++i) {
        for (std::size_t j = 0; j < d; ++j) {
          z.curvature[i * d + j] = x.curvature[i * d + j] * y.value + x.slope[i] * y.slope[j] +
                                   x.slope[j] * y.slope[i] + x.value * y.curvature[i * d + j];
        }
      }
    }
    return z;
  }
  std::vector<std::vector<double>> Breakpoints() const override {
    return MergedBreakpoints({a_, b_}, dims());
  }
  MatrixFunctionPtr Rescaled(const Eigen::VectorXd& left, const Eigen::VectorXd& right) const override {
    const Eigen::VectorXd inner = Eigen::VectorXd::Ones(a_->cols());
    MatrixFunctionPtr a = a_->Rescaled(left, inner), b = b_->Rescaled(inner, right);
    if (!a || !b) return nullptr;
    return std::make_shared<ProductFunction>(std::move(a), std::move(b));
  }

 private:
  MatrixFunctionPtr a_, b_;
};

class ScaledFunction final : public MatrixFunction {
 public:
  ScaledFunction(double s, MatrixFunctionPtr a) : s_(s), a_(std::move(a)) {}
  Eigen::Index rows() const override { return a_->rows(); }
  Eigen::Index cols() const override { return a_->cols(); }
  std::size_t dims() const override { return a_->dims(); }
  Eigen::MatrixXd Evaluate(const Eigen::VectorXd& rho) const override {
    return s_ * a_->Evaluate(rho);
  }
  Eigen::MatrixXd Derivative(const Eigen::VectorXd& rho, std::size_t i) const override {
    return s_ * a_->Derivative(rho, i);
  }
  CellBound Bound(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const override {
    CellBound x = a_->Bound(lo, hi);
    x.value *= std::abs(s_);
    for (double& v : x.slope) v *= std::abs(s_);
    for (double& v : x.curvature) v *= std::abs(s_);
    return x;
  }
  std::vector<std::vector<double>> Breakpoints() const override { return a_->Breakpoints(); }
  MatrixFunctionPtr Rescaled(const Eigen::VectorXd& left, const Eigen::VectorXd& right) const override {
    MatrixFunctionPtr a = a_->Rescaled(left, right);
    if (!a) return nullptr;
    return std::make_shared<ScaledFunction>(s_, std::move(a));
  }

 private:
  double s_;
  MatrixFunctionPtr a_;
};

class TransposedFunction final : public MatrixFunction {
 public:
  explicit TransposedFunction(MatrixFunctionPtr a) : a_(std::move(a)) {}
  Eigen::Index rows() const override { return a_->cols(); }
  Eigen::Index cols() const override { return a_->rows(); }
  std::size_t dims() const override { return a_->dims(); }
  Eigen::MatrixXd Evaluate(const Eigen::VectorXd& rho) const override {
    return a_->Evaluate(rho).transpose();
  }
  Eigen::MatrixXd Derivative(const Eigen::VectorXd& rho, std::size_t i) const override {
    return a_->Derivative(rho, i).transpose();
  }
  CellBound Bound(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const override {
    return a_->Bound(lo, hi);
  }
  std::vector<std::vector<double>> Breakpoints() const override { return a_->Breakpoints(); }
  MatrixFunctionPtr Rescaled(const Eigen::VectorXd& left, const Eigen::VectorXd& right) const override {
    MatrixFunctionPtr a = a_->Rescaled(right, left);
    if (!a) return nullptr;
    return std::make_shared<TransposedFunction>(std::move(a));
  }

 private:
  MatrixFunctionPtr a_;
};

class BlockFunction final : public MatrixFunction {
 public:
  explicit BlockFunction(std::vector<std::vector<MatrixFunctionPtr>> blocks) : blocks_(std::move(blocks)) {
    for (const auto& row : blocks_) rows_ += row.front()->rows();
    for (const auto& f : blocks_.front()) cols_ += f->cols();
  }
  Eigen::Index rows() const override { return rows_; }
  Eigen::Index cols() const override { return cols_; }
  std::size_t dims() const override { return blocks_.front().front()->dims(); }
  Eigen::MatrixXd Evaluate(const Eigen::VectorXd& rho) const override {
    return Assemble([&](const MatrixFunction& f) { return f.Evaluate(rho); });
  }
  Eigen::MatrixXd Derivative(const Eigen::VectorXd& rho, std::size_t i) const override {
    return Assemble([&](const MatrixFunction& f) { return f.Derivative(rho, i); });
  }
  CellBound Bound(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const override {
    CellBound total;
    total.slope.assign(dims(), 0.0);
    total.curvature.assign(dims() * dims(), 0.0);
    bool curvature = true;
    for (const auto& row : blocks_) {
      for (const auto& f : row) {
        const CellBound b = f->Bound(lo, hi);
        total.value += b.value * b.value;
        for (std::size_t i = 0; i < dims(); ++i) total.slope[i] += b.slope[i] * b.slope[i];
        if (b.curvature.empty()) {
          curvature = false;
        } else {
          for (std::size_t k = 0; k < b.curvature.size(); ++k) total.curvature[k] += b.curvature[k] * b.curvature[k];
        }
      }
    }
    total.value = std::sqrt(total.value);
    for (double& v : total.slope) v = std::sqrt(v);
    for (double& v : total.curvature) v = std::sqrt(v);
    if (!curvature) total.curvature.clear();
    return total;
  }
  std::vector<std::vector<double>> Breakpoints() const override {
    std::vector<MatrixFunctionPtr> all;
    for (const auto& row : blocks_) all.insert(all.end(), row.begin(), row.end());
    return MergedBreakpoints(all, dims());
  }
  MatrixFunctionPtr Rescaled(const Eigen::VectorXd& left, const Eigen::VectorXd& right) const override {
    std::vector<std::vector<MatrixFunctionPtr>> blocks;
    Eigen::Index r = 0;
    for (const auto& row : blocks_) {
      std::vector<MatrixFunctionPtr> scaled;
      Eigen::Index c = 0;
      for (const auto& f : row) {
        MatrixFunctionPtr g = f->Rescaled(left.segment(r, f->rows()), right.segment(c, f->cols()));
        if (!g) return nullptr;
        scaled.push_back(std::move(g));
        c += f->cols();
      }
      blocks.push_back(std::move(scaled));
      r += row.front()->rows();
    }
    return std::make_shared<BlockFunction>(std::move(blocks));
  }

 private:
  template <typename Get>
  Eigen::MatrixXd Assemble(Get get) const {
    Eigen::MatrixXd m(rows_, cols_);
    Eigen::Index r = 0;
    for (const auto& row : blocks_) {
      Eigen::Index c = 0;
      for (const auto& f : row) {
        m.block(r, c, f->rows(), f->cols()) = get(*f);
        c += f->cols();
      }
      r += row.front()->rows();
    }
    return m;
  }

  std::vector<std::vector<MatrixFunctionPtr>> blocks_;
  Eigen::Index rows_ = 0, cols_ = 0;
};

class CachedFunction final : public MatrixFunction {
 public:
  explicit CachedFunction(MatrixFunctionPtr f) : f_(std::move(f)) {}
  Eigen::Index rows() const override { return f_->rows(); }
  Eigen::Index cols() const override { return f_->cols(); }
  std::size_t dims() const override { return f_->dims(); }
  Eigen::MatrixXd Evaluate(const Eigen::VectorXd& rho) const override {
    if (!has_value_ || rho.size() != value_at_.size() || rho != value_at_) {
      value_ = f_->Evaluate(rho);
      value_at_ = rho;
      has_value_ = true;
    }
    return value_;
  }
  Eigen::MatrixXd Derivative(const Eigen::VectorXd& rho, std::size_t i) const override {
    return f_->Derivative(rho, i);
  }
  CellBound Bound(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const override {
    if (!has_bound_ || lo.size() != bound_lo_.size() || lo != bound_lo_ || hi != bound_hi_) {
      bound_ = f_->Bound(lo, hi);
      bound_lo_ = lo;
      bound_hi_ = hi;
      has_bound_ = true;
    }
    return bound_;
  }
  std::vector<std::vector<double>> Breakpoints() const override { return f_->Breakpoints(); }
  MatrixFunctionPtr Rescaled(const Eigen::VectorXd& left, const Eigen::VectorXd& right) const override {
    MatrixFunctionPtr g = f_->Rescaled(left, right);
    if (!g) return nullptr;
    return std::make_shared<CachedFunction>(std::move(g));
  }

 private:
  MatrixFunctionPtr f_;
  mutable bool has_value_ = false, has_bound_ = false;
  mutable Eigen::VectorXd value_at_, bound_lo_, bound_hi_;
  mutable Eigen::MatrixXd value_;
  mutable CellBound bound_;
};

void CheckNotNull(const MatrixFunctionPtr& f, const char* what) {
  if (!f) throw std::invalid_argument(std::string(what) + ": null function");
}

}  // namespace

MatrixFunctionPtr MakeConstantFunction(Eigen::MatrixXd value, std::size_t dims) {
  if (!value.allFinite()) ThrowInputError(kSource, "constant", "non-finite entry");
  return std::make_shared<ConstantFunction>(std::move(value), dims);
}

MatrixFunctionPtr MakePolynomialFunction(PolynomialTerms terms, Eigen::VectorXd offset,
                                         Eigen::VectorXd scale) {
  if (terms.empty()) ThrowInputError(kSource, "terms", "no terms");
  if (offset.size() != scale.size()) {
    ThrowInputError(kSource, "scale",
                     "offset has " + std::to_string(offset.size()) + " entries, scale " +
                         std::to_string(scale.size()));
  }
  if (!offset.allFinite()) ThrowInputError(kSource, "offset", "non-finite entry");
  for (Eigen::Index j = 0; j < scale.size(); ++j) {
    if (!(scale(j) > 0.0) || !std::isfinite(scale(j))) {
      ThrowInputError(kSource, "scale[" + std::to_string(j) + "]",
                       "must be finite and > 0 (got " + std::to_string(scale(j)) + ")");
    }
  }
  const Eigen::Index rows = terms.front().coefficient.rows();
  const Eigen::Index cols = terms.front().coefficient.cols();
  for (std::size_t k = 0; k < terms.size(); ++k) {
    const std::string field = "terms[" + std::to_string(k) + "]";
    if (terms[k].exponents.size() != static_cast<std::size_t>(offset.size())) {
      ThrowInputError(kSource, field,
                       "exponents of length " + std::to_string(terms[k].exponents.size()) +
                           ", expected " + std::to_string(offset.size()));
    }
    for (int e : terms[k].exponents) {
      if (e < 0) ThrowInputError(kSource, field, "negative exponent " + std::to_string(e));
    }
    if (terms[k].coefficient.rows() != rows || terms[k].coefficient.cols() != cols) {
      ThrowInputError(kSource, field, "coefficient of a different size");
    }
    if (!terms[k].coefficient.allFinite()) ThrowInputError(kSource, field, "non-finite entry");
  }
  return std::make_shared<PolynomialFunction>(std::move(terms), std::move(offset), std::move(scale));
}

MatrixFunctionPtr MakeFunction(const ParameterMatrix& matrix, std::size_t dims) {
  switch (matrix.form()) {
    case ParameterMatrix::Form::kConstant:
      return MakeConstantFunction(matrix.matrices().front(), dims);
    case ParameterMatrix::Form::kPolynomial:
      if (matrix.n_parameters() != dims) break;
      return MakePolynomialFunction(matrix.terms(), Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dims)),
                                    Eigen::VectorXd::Ones(static_cast<Eigen::Index>(dims)));
    case ParameterMatrix::Form::kGridded:
      if (matrix.n_parameters() != dims) break;
      return std::make_shared<GriddedFunction>(matrix);
    case ParameterMatrix::Form::kPolytopic:
      throw std::invalid_argument("MakeFunction: a polytopic matrix is a function of simplex weights");
  }
  throw std::invalid_argument("MakeFunction: a " + std::string(FormName(matrix.form())) +
                              " matrix over " + std::to_string(matrix.n_parameters()) +
                              " parameters, expected " + std::to_string(dims));
}

MatrixFunctionPtr WeightFunction(const ParameterMatrix& matrix, std::size_t n_vertices) {
  if (matrix.form() == ParameterMatrix::Form::kConstant) {
    return MakeConstantFunction(matrix.matrices().front(), n_vertices);
  }
  if (matrix.form() != ParameterMatrix::Form::kPolytopic || matrix.n_vertices() != n_vertices) {
    throw std::invalid_argument("WeightFunction: expected a constant or a polytope of " +
                                std::to_string(n_vertices) + " vertices");
  }
  return WeightedSumFunction::Make(matrix.matrices());
}

MatrixFunctionPtr WeightedSum(std::vector<Eigen::MatrixXd> terms) {
  if (terms.empty()) throw std::invalid_argument("WeightedSum: no terms");
  for (const Eigen::MatrixXd& m : terms) {
    if (m.rows() != terms.front().rows() || m.cols() != terms.front().cols()) {
      throw std::invalid_argument("WeightedSum: terms of different sizes");
    }
    if (!m.allFinite()) ThrowInputError(kSource, "weighted sum", "non-finite entry");
  }
  return WeightedSumFunction::Make(std::move(terms));
}

MatrixFunctionPtr Sum(MatrixFunctionPtr a, MatrixFunctionPtr b) {
  CheckNotNull(a, "Sum");
  CheckNotNull(b, "Sum");
  CheckSameDims(*a, *b, "Sum");
  if (a->rows() != b->rows() || a->cols() != b->cols()) {
    throw std::invalid_argument("Sum: sizes differ");
  }
  return std::make_shared<SumFunction>(std::move(a), std::move(b));
}

MatrixFunctionPtr Product(MatrixFunctionPtr a, MatrixFunctionPtr b) {
  CheckNotNull(a, "Product");
  CheckNotNull(b, "Product");
  CheckSameDims(*a, *b, "Product");
  if (a->cols() != b->rows()) throw std::invalid_argument("Product: inner sizes differ");
  return std::make_shared<ProductFunction>(std::move(a), std::move(b));
}

MatrixFunctionPtr Scaled(double s, MatrixFunctionPtr a) {
  CheckNotNull(a, "Scaled");
  if (!std::isfinite(s)) throw std::invalid_argument("Scaled: non-finite factor");
  return std::make_shared<ScaledFunction>(s, std::move(a));
}

MatrixFunctionPtr Transposed(MatrixFunctionPtr a) {
  CheckNotNull(a, "Transposed");
  return std::make_shared<TransposedFunction>(std::move(a));
}

MatrixFunctionPtr Block(std::vector<std::vector<MatrixFunctionPtr>> blocks) {
  if (blocks.empty() || blocks.front().empty()) throw std::invalid_argument("Block: no blocks");
  const std::size_t columns = blocks.front().size();
  for (const auto& row : blocks) {
    if (row.size() != columns) throw std::invalid_argument("Block: rows of different lengths");
    for (const auto& f : row) {
      CheckNotNull(f, "Block");
      CheckSameDims(*f, *blocks.front().front(), "Block");
      if (f->rows() != row.front()->rows()) throw std::invalid_argument("Block: heights differ in a row");
    }
  }
  for (std::size_t c = 0; c < columns; ++c) {
    for (const auto& row : blocks) {
      if (row[c]->cols() != blocks.front()[c]->cols()) {
        throw std::invalid_argument("Block: widths differ in a column");
      }
    }
  }
  return std::make_shared<BlockFunction>(std::move(blocks));
}

MatrixFunctionPtr Cached(MatrixFunctionPtr f) {
  CheckNotNull(f, "Cached");
  return std::make_shared<CachedFunction>(std::move(f));
}

MatrixFunctionPtr RescaledFunction(const MatrixFunction& f, const Eigen::VectorXd& left,
                                   const Eigen::VectorXd& right) {
  if (left.size() != f.rows() || right.size() != f.cols()) {
    throw std::invalid_argument("RescaledFunction: scale vectors do not fit the function");
  }
  if (!left.allFinite() || !right.allFinite()) throw std::invalid_argument("RescaledFunction: non-finite scale");
  return f.Rescaled(left, right);
}

MatrixFunctionPtr Borrowed(const MatrixFunction& f) {
  return MatrixFunctionPtr(&f, [](const MatrixFunction*) {});
}

std::vector<std::vector<double>> MergedBreakpoints(const std::vector<MatrixFunctionPtr>& functions,
                                                   std::size_t dims) {
  std::vector<std::vector<double>> merged(dims);
  for (const MatrixFunctionPtr& f : functions) {
    CheckNotNull(f, "MergedBreakpoints");
    if (f->dims() != dims) throw std::invalid_argument("MergedBreakpoints: dims differ");
    const std::vector<std::vector<double>> points = f->Breakpoints();
    for (std::size_t i = 0; i < dims && i < points.size(); ++i) {
      merged[i].insert(merged[i].end(), points[i].begin(), points[i].end());
    }
  }
  for (std::vector<double>& axis : merged) {
    std::sort(axis.begin(), axis.end());
    axis.erase(std::unique(axis.begin(), axis.end()), axis.end());
  }
  return merged;
}

}  // namespace lpv
