#include "lpv/analysis/lyapunov_basis.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "lpv/analysis/expression_function.h"
#include "lpv/core/error.h"

namespace lpv {

namespace {

constexpr int kMaxDegree = 8;
constexpr std::size_t kMaxFunctions = 16;
constexpr long kMaxValidationBoxes = 4096;

// Splits at commas outside parentheses.
std::vector<std::string> SplitTopLevel(const std::string& text) {
  std::vector<std::string> parts(1);
  int depth = 0;
  for (char ch : text) {
    if (ch == '(') ++depth;
    if (ch == ')') --depth;
    if (ch == ',' && depth == 0) {
      parts.emplace_back();
    } else {
      parts.back() += ch;
    }
  }
  return parts;
}

bool AllDefined(const std::vector<const Expression*>& expressions, const std::vector<Interval>& box) {
  for (const Expression* e : expressions) {
    if (!e->Enclose(box).defined()) return false;
  }
  return true;
}

// Whether every expression has a defined enclosure on every box of some
// subdivision of `box` (bisecting the widest axis, budget boxes in all).
bool DefinedOver(const std::vector<const Expression*>& expressions, const std::vector<Interval>& box,
                 long* budget) {
  if (--*budget < 0) return false;
  if (AllDefined(expressions, box)) return true;
  // Split the widest axis that some expression depends on.
  std::size_t widest = box.size();
  for (std::size_t i = 0; i < box.size(); ++i) {
    const bool used = std::any_of(expressions.begin(), expressions.end(),
                                  [i](const Expression* e) { return e->DependsOn(i); });
    if (used && (widest == box.size() || box[i].hi - box[i].lo > box[widest].hi - box[widest].lo)) widest = i;
  }
  if (widest == box.size() || !(box[widest].hi > box[widest].lo)) return false;
  const double mid = 0.5 * (box[widest].lo + box[widest].hi);
  std::vector<Interval> left = box, right = box;
  left[widest].hi = mid;
  right[widest].lo = mid;
  return DefinedOver(expressions, left, budget) && DefinedOver(expressions, right, budget);
}

double IntegerPower(double x, int e) {
  double p = 1.0;
  for (int k = 0; k < e; ++k) p *= x;
  return p;
}

void CheckRho(const LyapunovBasis& basis, const Eigen::VectorXd& rho) {
  if (static_cast<std::size_t>(rho.size()) != basis.dims()) {
    throw std::invalid_argument("Lyapunov basis: rho has " + std::to_string(rho.size()) +
                                " entries, expected " + std::to_string(basis.dims()));
  }
}

}  // namespace

LyapunovClass LyapunovClass::Parse(const std::string& text, const std::string& source) {
  LyapunovClass c;
  if (text == "constant") return c;
  if (text == "affine") {
    c.kind = Kind::kAffine;
    c.degree = 1;
    return c;
  }
  if (text.rfind("basis:", 0) == 0) {
    c.kind = Kind::kBasis;
    c.functions = SplitTopLevel(text.substr(6));
    if (c.functions.size() > kMaxFunctions) {
      ThrowInputError(source, "lyapunov", "at most " + std::to_string(kMaxFunctions) + " basis functions", text);
    }
    for (const std::string& f : c.functions) {
      if (f.find_first_not_of(" \t") == std::string::npos) {
        ThrowInputError(source, "lyapunov", "basis:f1,f2,... needs non-empty functions of the parameters", text);
      }
    }
    return c;
  }
  if (text.rfind("poly:", 0) == 0) {
    const std::string digits = text.substr(5);
    const bool numeric = !digits.empty() && digits.size() <= 2 &&
                         std::all_of(digits.begin(), digits.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
    const int degree = numeric ? std::stoi(digits) : 0;
    if (degree >= 1 && degree <= kMaxDegree) {
      c.kind = Kind::kPolynomial;
      c.degree = degree;
      return c;
    }
    ThrowInputError(source, "lyapunov",
                    "the degree G of poly:G must be an integer in 1.." + std::to_string(kMaxDegree),
                    text);
  }
  ThrowInputError(source, "lyapunov", "expected constant, affine, poly:G or basis:f1,f2,...", text);
}

std::string LyapunovClass::ToString() const {
  switch (kind) {
    case Kind::kConstant:
      return "constant";
    case Kind::kAffine:
      return "affine";
    case Kind::kPolynomial:
      return "poly:" + std::to_string(degree);
    case Kind::kBasis: {
      std::string s = "basis:";
      for (std::size_t k = 0; k < functions.size(); ++k) s += (k ? "," : "") + functions[k];
      return s;
    }
  }
  return "constant";
}

Eigen::VectorXd LyapunovBasis::Values(const Eigen::VectorXd& rho) const {
  CheckRho(*this, rho);
  Eigen::VectorXd v(static_cast<Eigen::Index>(size()));
  const std::size_t m = exponents.size();
  if (!functions.empty()) {
    Eigen::VectorXd f(static_cast<Eigen::Index>(functions.size()));
    for (std::size_t k = 0; k < functions.size(); ++k) {
      f(static_cast<Eigen::Index>(k)) = functions[k].value.Evaluate(rho.data(), dims());
    }
    v.tail(f.size()) = mix.size() == 0 ? f : Eigen::VectorXd(mix * f + shift);
  }
  for (std::size_t k = 0; k < m; ++k) {
    double p = 1.0;
    for (std::size_t j = 0; j < dims(); ++j) {
      const auto jj = static_cast<Eigen::Index>(j);
      p *= IntegerPower((rho(jj) - offset(jj)) / scale(jj), exponents[k][j]);
    }
    v(static_cast<Eigen::Index>(k)) = p;
  }
  return v;
}

Eigen::VectorXd LyapunovBasis::RateDerivatives(const Eigen::VectorXd& rho, const Eigen::VectorXd& v) const {
  if (static_cast<std::size_t>(v.size()) != dims()) throw std::invalid_argument("Lyapunov basis: rate vector of the wrong size");
  Eigen::VectorXd rate = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(size()));
  for (std::size_t j = 0; j < dims(); ++j) {
    const double vj = v(static_cast<Eigen::Index>(j));
    if (vj != 0.0 && depends[j]) rate += vj * Derivatives(rho, j);
  }
  return rate;
}

Eigen::VectorXd LyapunovBasis::Derivatives(const Eigen::VectorXd& rho, std::size_t j) const {
  CheckRho(*this, rho);
  if (j >= dims()) throw std::invalid_argument("Lyapunov basis: derivative index out of range");
  Eigen::VectorXd v = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(size()));
  const std::size_t m = exponents.size();
  if (!functions.empty()) {
    Eigen::VectorXd f(static_cast<Eigen::Index>(functions.size()));
    for (std::size_t k = 0; k < functions.size(); ++k) {
      f(static_cast<Eigen::Index>(k)) = functions[k].gradient[j].Evaluate(rho.data(), dims());
    }
    v.tail(f.size()) = mix.size() == 0 ? f : Eigen::VectorXd(mix * f);
  }
  for (std::size_t k = 0; k < m; ++k) {
    const int e = exponents[k][j];
    if (e == 0) continue;
    double p = e / scale(static_cast<Eigen::Index>(j));
    for (std::size_t i = 0; i < dims(); ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      p *= IntegerPower((rho(ii) - offset(ii)) / scale(ii), exponents[k][i] - (i == j ? 1 : 0));
    }
    v(static_cast<Eigen::Index>(k)) = p;
  }
  return v;
}

MatrixFunctionPtr LyapunovBasis::Function(const std::vector<Eigen::MatrixXd>& P) const {
  if (P.size() != size()) {
    throw std::invalid_argument("Lyapunov basis: " + std::to_string(P.size()) +
                                " matrices for a basis of " + std::to_string(size()));
  }
  PolynomialTerms terms;
  for (std::size_t k = 0; k < exponents.size(); ++k) terms.push_back({exponents[k], P[k]});
  if (functions.empty()) return MakePolynomialFunction(std::move(terms), offset, scale);
  // sum_k phi_k Q_k = sum_k shift_k Q_k + sum_i f_i (sum_k mix_ki Q_k).
  const std::vector<Eigen::MatrixXd> user_p = UserCoefficients(P);
  if (mix.size() > 0) {
    Eigen::MatrixXd constant = Eigen::MatrixXd::Zero(P.front().rows(), P.front().cols());
    for (std::size_t k = 0; k < functions.size(); ++k) {
      constant += shift(static_cast<Eigen::Index>(k)) * P[exponents.size() + k];
    }
    terms.push_back({std::vector<int>(dims(), 0), constant});
  }
  MatrixFunctionPtr f = MakePolynomialFunction(std::move(terms), offset, scale);
  std::vector<ExpressionTerm> user;
  for (std::size_t i = 0; i < functions.size(); ++i) {
    user.push_back({functions[i].value, functions[i].gradient, user_p[i]});
  }
  return Sum(f, MakeExpressionFunction(std::move(user), dims()));
}

std::vector<Eigen::MatrixXd> LyapunovBasis::UserForm(const std::vector<Eigen::MatrixXd>& P) const {
  if (P.size() != size()) throw std::invalid_argument("Lyapunov basis: wrong number of matrices");
  if (functions.empty()) return P;
  const std::size_t m = exponents.size();
  std::vector<Eigen::MatrixXd> out(P.begin(), P.begin() + static_cast<std::ptrdiff_t>(m));
  if (mix.size() > 0) {
    for (std::size_t k = 0; k < functions.size(); ++k) out[0] += shift(static_cast<Eigen::Index>(k)) * P[m + k];
  }
  for (Eigen::MatrixXd& c : UserCoefficients(P)) out.push_back(std::move(c));
  return out;
}

std::vector<Eigen::MatrixXd> LyapunovBasis::UserCoefficients(const std::vector<Eigen::MatrixXd>& P) const {
  const std::size_t m = exponents.size();
  std::vector<Eigen::MatrixXd> out;
  for (std::size_t i = 0; i < functions.size(); ++i) {
    if (mix.size() == 0) {
      out.push_back(P[m + i]);
      continue;
    }
    Eigen::MatrixXd c = Eigen::MatrixXd::Zero(P.front().rows(), P.front().cols());
    for (std::size_t k = 0; k < functions.size(); ++k) {
      c += mix(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(i)) * P[m + k];
    }
    out.push_back(c);
  }
  return out;
}

MatrixFunctionPtr LyapunovBasis::DerivativeFunction(const std::vector<Eigen::MatrixXd>& P,
                                                    std::size_t j) const {
  if (P.size() != size()) {
    throw std::invalid_argument("Lyapunov basis: wrong number of matrices");
  }
  if (j >= dims()) throw std::invalid_argument("Lyapunov basis: derivative index out of range");
  PolynomialTerms terms;
  for (std::size_t k = 0; k < exponents.size(); ++k) {
    const int e = exponents[k][j];
    if (e == 0) continue;
    std::vector<int> lowered = exponents[k];
    lowered[j] -= 1;
    terms.push_back({lowered, (e / scale(static_cast<Eigen::Index>(j))) * P[k]});
  }
  std::vector<ExpressionTerm> user;
  const std::vector<Eigen::MatrixXd> user_p = UserCoefficients(P);
  for (std::size_t i = 0; i < functions.size(); ++i) {
    if (!functions[i].value.DependsOn(j)) continue;
    user.push_back({functions[i].gradient[j], functions[i].hessian[j], user_p[i]});
  }
  MatrixFunctionPtr f =
      terms.empty() ? MakeConstantFunction(Eigen::MatrixXd::Zero(P.front().rows(), P.front().cols()), dims())
                    : MakePolynomialFunction(std::move(terms), offset, scale);
  if (user.empty()) return f;
  return Sum(f, MakeExpressionFunction(std::move(user), dims()));
}

void ConditionUserFunctions(LyapunovBasis* basis, const std::vector<Eigen::VectorXd>& points) {
  const std::size_t m = basis->functions.size();
  if (m == 0 || points.empty()) return;
  const auto mm = static_cast<Eigen::Index>(m);
  const auto n = static_cast<Eigen::Index>(points.size());
  Eigen::MatrixXd F(n, mm);
  for (Eigen::Index r = 0; r < n; ++r) {
    CheckRho(*basis, points[static_cast<std::size_t>(r)]);
    for (std::size_t k = 0; k < m; ++k) {
      F(r, static_cast<Eigen::Index>(k)) =
          basis->functions[k].value.Evaluate(points[static_cast<std::size_t>(r)].data(), basis->dims());
    }
  }
  const Eigen::VectorXd mean = F.colwise().mean().transpose();
  F.rowwise() -= mean.transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(F, Eigen::ComputeFullV);
  Eigen::VectorXd s = Eigen::VectorXd::Zero(mm);
  s.head(svd.singularValues().size()) = svd.singularValues();
  const double largest = s.size() > 0 ? s.maxCoeff() : 0.0;
  if (!std::isfinite(largest) || !(s.minCoeff() > 1e-9 * largest)) {
    ThrowInputError("lyapunov class", "lyapunov",
                    "the basis functions and the constant term are linearly dependent over the parameter box "
                    "(one is a combination of the others; drop it)");
  }
  // phi = sqrt(n) S^-1 V' (f - mean).
  basis->mix = std::sqrt(static_cast<double>(n)) * s.cwiseInverse().asDiagonal() * svd.matrixV().transpose();
  basis->shift = -basis->mix * mean;
}

BasisFunction MakeBasisFunction(const std::string& text, const ParameterSet& parameters, const std::string& source) {
  const std::size_t d = parameters.size();
  std::vector<std::string> names;
  for (std::size_t j = 0; j < d; ++j) names.push_back(parameters[j].name());
  BasisFunction f;
  f.text = text;
  f.value = Expression::Parse(text, names, source, "lyapunov");
  if (f.value.IsConstant()) {
    ThrowInputError(source, "lyapunov",
                    "basis function '" + text + "' is constant (the constant term P_0 is always in the basis)");
  }
  std::vector<const Expression*> all{&f.value};
  for (std::size_t j = 0; j < d; ++j) {
    if (f.value.DependsOn(j) && !parameters[j].rate().bounded()) {
      ThrowInputError(source, "lyapunov",
                      "basis function '" + text + "' depends on '" + names[j] +
                          "', whose rate is unbounded (dP/d" + names[j] + " times its rate would be unbounded)");
    }
    f.gradient.push_back(f.value.Derivative(j));
  }
  f.hessian.resize(d);
  for (std::size_t j = 0; j < d; ++j) {
    for (std::size_t i = 0; i < d; ++i) f.hessian[j].push_back(f.gradient[j].Derivative(i));
  }
  for (std::size_t j = 0; j < d; ++j) {
    all.push_back(&f.gradient[j]);
    for (std::size_t i = 0; i < d; ++i) all.push_back(&f.hessian[j][i]);
  }
  std::vector<Interval> box;
  for (std::size_t j = 0; j < d; ++j) box.push_back(Interval::Of(parameters[j].min(), parameters[j].max()));
  long budget = kMaxValidationBoxes;
  if (!DefinedOver(all, box, &budget)) {
    ThrowInputError(source, "lyapunov",
                    "basis function '" + text +
                        "' (or its first or second derivatives) is not defined and bounded over the whole "
                        "parameter box (a division by zero, sqrt or log of a non-positive value, "
                        "or an unbounded slope such as sqrt at 0)");
  }
  return f;
}

LyapunovBasis MakeLyapunovBasis(const LyapunovClass& lyapunov, const ParameterSet& parameters) {
  LyapunovBasis basis;
  const std::size_t d = parameters.size();
  basis.offset.resize(static_cast<Eigen::Index>(d));
  basis.scale.resize(static_cast<Eigen::Index>(d));
  basis.depends.assign(d, false);
  std::vector<std::size_t> free;
  for (std::size_t j = 0; j < d; ++j) {
    const Parameter& p = parameters[j];
    basis.offset(static_cast<Eigen::Index>(j)) = 0.5 * (p.min() + p.max());
    basis.scale(static_cast<Eigen::Index>(j)) = 0.5 * (p.max() - p.min());
    basis.depends[j] = lyapunov.degree > 0 && p.rate().bounded();
    if (basis.depends[j]) free.push_back(j);
  }
  if (lyapunov.kind == LyapunovClass::Kind::kBasis) {
    if (d == 0) ThrowInputError("lyapunov class", "lyapunov", "basis functions need a model with parameters");
    basis.exponents.push_back(std::vector<int>(d, 0));
    for (const std::string& text : lyapunov.functions) {
      basis.functions.push_back(MakeBasisFunction(text, parameters));
      for (std::size_t j = 0; j < d; ++j) {
        basis.depends[j] = basis.depends[j] || basis.functions.back().value.DependsOn(j);
      }
    }
    // A lattice over the box: 33 points per axis the functions depend on
    // (fewer in several dimensions, 4096 points at most), the middle on
    // the others.
    std::size_t used = 0;
    for (std::size_t j = 0; j < d; ++j) used += basis.depends[j] ? 1 : 0;
    int per_axis = 33;
    while (per_axis > 3 && std::pow(static_cast<double>(per_axis), static_cast<double>(used)) > 4096.0) --per_axis;
    std::vector<Eigen::VectorXd> lattice{basis.offset};
    for (std::size_t j = 0; j < d; ++j) {
      if (!basis.depends[j]) continue;
      std::vector<Eigen::VectorXd> next;
      for (const Eigen::VectorXd& point : lattice) {
        for (int k = 0; k < per_axis; ++k) {
          Eigen::VectorXd q = point;
          q(static_cast<Eigen::Index>(j)) = parameters[j].min() + (parameters[j].max() - parameters[j].min()) * k / (per_axis - 1);
          next.push_back(q);
        }
      }
      lattice = std::move(next);
    }
    ConditionUserFunctions(&basis, lattice);
    return basis;
  }
  // All exponent vectors over the free parameters with total degree <= G,
  // by total degree, then lexicographically (first parameter highest).
  for (int total = 0; total <= lyapunov.degree; ++total) {
    std::vector<int> e(d, 0);
    std::function<void(std::size_t, int)> place = [&](std::size_t slot, int left) {
      if (slot == free.size()) {
        if (left == 0) basis.exponents.push_back(e);
        return;
      }
      for (int k = left; k >= 0; --k) {
        e[free[slot]] = k;
        place(slot + 1, left - k);
      }
      e[free[slot]] = 0;
    };
    place(0, total);
  }
  return basis;
}

std::vector<Eigen::VectorXd> RateVertices(const LyapunovBasis& basis, const ParameterSet& parameters) {
  const std::size_t d = parameters.size();
  std::vector<Eigen::VectorXd> vertices{Eigen::VectorXd::Zero(static_cast<Eigen::Index>(d))};
  for (std::size_t j = 0; j < d; ++j) {
    if (!basis.depends[j]) continue;
    const std::vector<double> values = parameters[j].RateVertices();
    std::vector<Eigen::VectorXd> next;
    for (const Eigen::VectorXd& v : vertices) {
      for (double r : values) {
        Eigen::VectorXd w = v;
        w(static_cast<Eigen::Index>(j)) = r;
        next.push_back(w);
      }
    }
    vertices = std::move(next);
  }
  return vertices;
}

}  // namespace lpv
