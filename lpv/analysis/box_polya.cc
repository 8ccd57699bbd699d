#include "lpv/analysis/box_polya.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "lpv/analysis/certify_scaling.h"
#include "lpv/analysis/frozen_analysis.h"
#include "lpv/analysis/lyapunov_lmi.h"
#include "lpv/analysis/sample_points.h"
#include "lpv/analysis/simplex_polynomial.h"
#include "lpv/analysis/symmetric_eigen.h"
#include "lpv/core/error.h"

namespace lpv {

namespace {

constexpr const char* kSource = "box Polya conditions";

using Exponent = std::vector<int>;
using ScalarPoly = std::map<Exponent, double>;
using MatrixPoly = std::map<Exponent, Eigen::MatrixXd>;

double Binomial(int n, int k) {
  if (k < 0 || k > n) return 0.0;
  double b = 1.0;
  for (int i = 1; i <= k; ++i) b = b * (n - k + i) / i;
  return b;
}

ScalarPoly Times(const ScalarPoly& p, const ScalarPoly& q) {
  ScalarPoly r;
  for (const auto& [e, a] : p) {
    for (const auto& [f, b] : q) {
      Exponent g = e;
      for (std::size_t j = 0; j < g.size(); ++j) g[j] += f[j];
      r[g] += a * b;
    }
  }
  return r;
}

// (a + b u_j)^e over d variables.
ScalarPoly AffinePower(std::size_t d, std::size_t j, double a, double b, int e) {
  ScalarPoly p;
  for (int i = 0; i <= e; ++i) {
    const double c = Binomial(e, i) * std::pow(a, e - i) * std::pow(b, i);
    if (c == 0.0) continue;
    Exponent x(d, 0);
    x[j] = i;
    p[x] += c;
  }
  if (p.empty()) p[Exponent(d, 0)] = 0.0;
  return p;
}

ScalarPoly One(std::size_t d) { return {{Exponent(d, 0), 1.0}}; }

// prod_j (a_j + b_j u_j)^{e_j}.
ScalarPoly Monomial(const Exponent& e, const std::vector<double>& a, const std::vector<double>& b) {
  ScalarPoly p = One(e.size());
  for (std::size_t j = 0; j < e.size(); ++j) {
    if (e[j] > 0) p = Times(p, AffinePower(e.size(), j, a[j], b[j], e[j]));
  }
  return p;
}

// d/drho_j of prod_i (a_i + b_i u_i)^{e_i} with theta_j = (rho_j - offset_j)
// / scale_j = a_j + b_j u_j: e_j / scale_j times the monomial with e_j
// lowered (empty when e_j = 0).
ScalarPoly MonomialDerivative(const Exponent& e, std::size_t j, const std::vector<double>& a,
                              const std::vector<double>& b, double scale) {
  if (e[j] == 0) return {};
  Exponent lowered = e;
  --lowered[j];
  ScalarPoly p = Monomial(lowered, a, b);
  for (auto& [x, c] : p) c *= e[j] / scale;
  return p;
}

// The multi-indices 0 <= m_j <= D_j, first axis slowest.
std::vector<Exponent> Indices(const std::vector<int>& degrees) {
  std::vector<Exponent> all;
  Exponent m(degrees.size(), 0);
  while (true) {
    all.push_back(m);
    std::size_t j = degrees.size();
    while (j > 0 && m[j - 1] == degrees[j - 1]) {
      m[j - 1] = 0;
      --j;
    }
    if (j == 0) return all;
    ++m[j - 1];
  }
}

// Weight of the monomial u^e in the Bernstein coefficient at m (degrees D):
// prod_j C(m_j, e_j) / C(D_j, e_j), zero unless e <= m.
double BernsteinWeight(const Exponent& e, const Exponent& m, const std::vector<int>& degrees) {
  double w = 1.0;
  for (std::size_t j = 0; j < e.size(); ++j) {
    if (e[j] > m[j]) return 0.0;
    w *= Binomial(m[j], e[j]) / Binomial(degrees[j], e[j]);
  }
  return w;
}

template <typename T>
T BernsteinCoefficient(const std::map<Exponent, T>& p, const Exponent& m, const std::vector<int>& degrees, T zero) {
  for (const auto& [e, c] : p) {
    const double w = BernsteinWeight(e, m, degrees);
    if (w != 0.0) zero += w * c;
  }
  return zero;
}

template <typename T>
void RaiseDegrees(const std::map<Exponent, T>& p, std::vector<int>* degrees) {
  for (const auto& [e, c] : p) {
    for (std::size_t j = 0; j < e.size(); ++j) (*degrees)[j] = std::max((*degrees)[j], e[j]);
  }
}

std::size_t Count(const std::vector<int>& degrees) {
  std::size_t c = 1;
  for (int d : degrees) {
    c *= static_cast<std::size_t>(d + 1);
    if (c > kMaxBoxPolyaCoefficients) return kMaxBoxPolyaCoefficients + 1;
  }
  return c;
}

std::string DegreesText(const std::vector<int>& degrees) {
  std::string s = "(";
  for (std::size_t j = 0; j < degrees.size(); ++j) s += (j > 0 ? ", " : "") + std::to_string(degrees[j]);
  return s + ")";
}

}  // namespace

BoxPolyaData BuildBoxPolyaData(const std::vector<PolynomialTerm>& terms, const ParameterSet& parameters,
                               const LyapunovBasis& basis, int polya, double decay,
                               const std::vector<Eigen::VectorXd>& rate_vertices) {
  const std::size_t d = parameters.size();
  if (!basis.functions.empty()) {
    ThrowInputError(kSource, "lyapunov", "applies to the constant, affine and poly:G classes (no basis functions)");
  }
  if (basis.dims() != d || basis.size() == 0) ThrowInputError(kSource, "basis", "does not match the parameters");
  if (polya < 0 || polya > 12) ThrowInputError(kSource, "polya_order", "must be an integer in 0..12", std::to_string(polya));
  if (!(decay >= 0.0) || !std::isfinite(decay)) ThrowInputError(kSource, "decay_rate", "must be finite and >= 0");
  if (terms.empty()) ThrowInputError(kSource, "A", "no polynomial terms");
  const Eigen::Index n = terms.front().coefficient.rows();
  if (n < 1 || terms.front().coefficient.cols() != n) ThrowInputError(kSource, "A", "must be square and non-empty");
  std::vector<double> lo(d), width(d), theta_a(d), theta_b(d);
  for (std::size_t j = 0; j < d; ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    lo[j] = parameters[j].min();
    width[j] = parameters[j].max() - parameters[j].min();
    if (!(width[j] > 0.0) || !std::isfinite(width[j])) {
      ThrowInputError(kSource, "parameters[" + std::to_string(j) + "]", "needs a range of positive width");
    }
    theta_a[j] = (lo[j] - basis.offset(jj)) / basis.scale(jj);
    theta_b[j] = width[j] / basis.scale(jj);
  }
  for (const Eigen::VectorXd& v : rate_vertices) {
    if (static_cast<std::size_t>(v.size()) != d || !v.allFinite()) {
      ThrowInputError(kSource, "rate_vertices", "each must have " + std::to_string(d) + " finite entries");
    }
  }
  if (rate_vertices.empty()) ThrowInputError(kSource, "rate_vertices", "no rate vertices");

  // The expansion's degrees, known from the exponents alone: refuse an
  // oversized problem before any work.
  {
    std::vector<int> a_degrees(d, 0), p_degrees(d, 0), m_degrees(d, 0);
    for (const PolynomialTerm& t : terms) {
      for (std::size_t j = 0; j < d && j < t.exponents.size(); ++j) a_degrees[j] = std::max(a_degrees[j], t.exponents[j]);
    }
    for (const Exponent& f : basis.exponents) {
      for (std::size_t j = 0; j < d && j < f.size(); ++j) p_degrees[j] = std::max(p_degrees[j], f[j]);
    }
    for (std::size_t j = 0; j < d; ++j) {
      p_degrees[j] += polya;
      m_degrees[j] = a_degrees[j] + p_degrees[j];
    }
    const std::size_t p_count = Count(p_degrees), m_count = Count(m_degrees);
    if (p_count > kMaxBoxPolyaCoefficients || m_count > kMaxBoxPolyaCoefficients ||
        p_count + m_count * rate_vertices.size() > kMaxBoxPolyaCoefficients) {
      ThrowInputError(kSource, "polya_order",
                      "too many Bernstein coefficients (degrees " + DegreesText(m_degrees) + " per axis, " +
                          std::to_string(rate_vertices.size()) + " rate vertices; at most " +
                          std::to_string(kMaxBoxPolyaCoefficients) + "): lower the degree or the Polya order");
    }
  }
  // A(u) with rho_j = lo_j + width_j u_j.
  MatrixPoly a_poly;
  for (const PolynomialTerm& t : terms) {
    if (t.exponents.size() != d || t.coefficient.rows() != n || t.coefficient.cols() != n) {
      ThrowInputError(kSource, "A", "terms of different sizes or parameter counts");
    }
    for (const auto& [e, c] : Monomial(t.exponents, lo, width)) AddTerm(&a_poly, e, Eigen::MatrixXd(c * t.coefficient));
  }
  // phi_k(u), C_k(u) = phi_k(u) A(u), and dphi_k/drho_j(u).
  const std::size_t nk = basis.size();
  std::vector<ScalarPoly> phi(nk);
  std::vector<MatrixPoly> c_poly(nk);
  std::vector<std::vector<ScalarPoly>> dphi(nk, std::vector<ScalarPoly>(d));
  for (std::size_t k = 0; k < nk; ++k) {
    const Exponent& f = basis.exponents[k];
    phi[k] = Monomial(f, theta_a, theta_b);
    for (const auto& [e, s] : phi[k]) {
      for (const auto& [g, m] : a_poly) {
        Exponent h = e;
        for (std::size_t j = 0; j < d; ++j) h[j] += g[j];
        AddTerm(&c_poly[k], h, Eigen::MatrixXd(s * m));
      }
    }
    for (std::size_t j = 0; j < d; ++j) {
      dphi[k][j] = MonomialDerivative(f, j, theta_a, theta_b, basis.scale(static_cast<Eigen::Index>(j)));
    }
  }

  // The same expansion from absolute values: bounds of the sums' terms.
  std::vector<double> abs_lo(d), abs_width(d), abs_theta_a(d), abs_theta_b(d);
  for (std::size_t j = 0; j < d; ++j) {
    abs_lo[j] = std::abs(lo[j]);
    abs_width[j] = std::abs(width[j]);
    abs_theta_a[j] = std::abs(theta_a[j]);
    abs_theta_b[j] = std::abs(theta_b[j]);
  }
  ScalarPoly a_abs;
  for (const PolynomialTerm& t : terms) {
    const double norm = t.coefficient.norm();
    for (const auto& [e, c] : Monomial(t.exponents, abs_lo, abs_width)) a_abs[e] += c * norm;
  }
  std::vector<ScalarPoly> phi_abs(nk), c_abs(nk);
  std::vector<std::vector<ScalarPoly>> dphi_abs(nk, std::vector<ScalarPoly>(d));
  for (std::size_t k = 0; k < nk; ++k) {
    const Exponent& f = basis.exponents[k];
    phi_abs[k] = Monomial(f, abs_theta_a, abs_theta_b);
    c_abs[k] = Times(phi_abs[k], a_abs);
    for (std::size_t j = 0; j < d; ++j) {
      dphi_abs[k][j] = MonomialDerivative(f, j, abs_theta_a, abs_theta_b, basis.scale(static_cast<Eigen::Index>(j)));
    }
  }

  BoxPolyaData data;
  data.n = static_cast<int>(n);
  data.p_degrees.assign(d, 0);
  data.m_degrees.assign(d, 0);
  for (std::size_t k = 0; k < nk; ++k) {
    RaiseDegrees(phi[k], &data.p_degrees);
    RaiseDegrees(c_poly[k], &data.m_degrees);
  }
  // The rate and decay terms are of P's degrees.
  for (std::size_t j = 0; j < d; ++j) data.m_degrees[j] = std::max(data.m_degrees[j], data.p_degrees[j]);
  for (std::size_t j = 0; j < d; ++j) {
    data.p_degrees[j] += polya;
    data.m_degrees[j] += polya;
  }
  // The longest chain: a power's binomial expansion and its products over
  // the axes (degree + d), the product phi_k A and its sums (the number of
  // monomials), the Bernstein weight (2 d divisions and products) and its
  // sum over the monomials; doubled, plus a constant for the rest.
  std::size_t monomials = a_poly.size();
  for (std::size_t k = 0; k < nk; ++k) monomials = std::max(monomials, c_poly[k].size() + phi[k].size());
  double chain = 32.0 + 4.0 * static_cast<double>(d) + 2.0 * static_cast<double>(monomials);
  for (std::size_t j = 0; j < d; ++j) chain += 2.0 * data.m_degrees[j];
  const double eps = std::numeric_limits<double>::epsilon();
  data.rounding = 2.0 * chain * eps / (1.0 - 2.0 * chain * eps);
  for (const Exponent& m : Indices(data.p_degrees)) {
    std::vector<double> row(nk), bound(nk);
    for (std::size_t k = 0; k < nk; ++k) {
      row[k] = BernsteinCoefficient(phi[k], m, data.p_degrees, 0.0);
      bound[k] = BernsteinCoefficient(phi_abs[k], m, data.p_degrees, 0.0);
    }
    data.positivity.push_back(std::move(row));
    data.positivity_bound.push_back(std::move(bound));
  }
  const std::vector<Exponent> indices = Indices(data.m_degrees);
  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(n, n);
  for (const Exponent& m : indices) {
    std::vector<Eigen::MatrixXd> row(nk);
    std::vector<double> bound(nk);
    for (std::size_t k = 0; k < nk; ++k) {
      row[k] = BernsteinCoefficient(c_poly[k], m, data.m_degrees, zero);
      bound[k] = BernsteinCoefficient(c_abs[k], m, data.m_degrees, 0.0);
    }
    data.derivative_a.push_back(std::move(row));
    data.derivative_a_bound.push_back(std::move(bound));
  }
  for (const Eigen::VectorXd& v : rate_vertices) {
    // s_k(u) = 2 a phi_k(u) + sum_j v_j dphi_k/drho_j(u).
    std::vector<ScalarPoly> s(nk), s_abs(nk);
    for (std::size_t k = 0; k < nk; ++k) {
      for (const auto& [e, c] : phi[k]) s[k][e] += 2.0 * decay * c;
      for (const auto& [e, c] : phi_abs[k]) s_abs[k][e] += 2.0 * decay * c;
      for (std::size_t j = 0; j < d; ++j) {
        const double vj = v(static_cast<Eigen::Index>(j));
        if (vj == 0.0) continue;
        for (const auto& [e, c] : dphi[k][j]) s[k][e] += vj * c;
        for (const auto& [e, c] : dphi_abs[k][j]) s_abs[k][e] += std::abs(vj) * c;
      }
    }
    std::vector<std::vector<double>> per_index, per_index_bound;
    for (const Exponent& m : indices) {
      std::vector<double> row(nk), bound(nk);
      for (std::size_t k = 0; k < nk; ++k) {
        row[k] = BernsteinCoefficient(s[k], m, data.m_degrees, 0.0);
        bound[k] = BernsteinCoefficient(s_abs[k], m, data.m_degrees, 0.0);
      }
      per_index.push_back(std::move(row));
      per_index_bound.push_back(std::move(bound));
    }
    data.derivative_s.push_back(std::move(per_index));
    data.derivative_s_bound.push_back(std::move(per_index_bound));
  }
  return data;
}

BoxPolyaCheck CheckBoxPolyaCertificate(const BoxPolyaData& data, const std::vector<Eigen::MatrixXd>& P) {
  const std::size_t nk = data.positivity.empty() ? 0 : data.positivity.front().size();
  if (P.size() != nk || nk == 0) throw std::invalid_argument("CheckBoxPolyaCertificate: one P_k per basis term");
  for (const Eigen::MatrixXd& p : P) {
    if (p.rows() != data.n || p.cols() != data.n) throw std::invalid_argument("CheckBoxPolyaCertificate: P_k size");
  }
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  BoxPolyaCheck check;
  check.passed = true;
  check.margin = std::numeric_limits<double>::infinity();
  check.p_min = std::numeric_limits<double>::infinity();
  // Beside the eigenvalue's allowance, two roundings: the sum over k of
  // products a_k' P_k + P_k a_k + s_k P_k formed here (each entry a dot
  // product of length n, then nk terms: within (n + nk + 2) eps of the sum
  // of the factors' norm products; Higham, Lemma 3.1 and section 3.5), and
  // the coefficients' own rounding (data.rounding times their absolute
  // bounds, times ||P_k||).
  const double products = 2.0 * static_cast<double>(data.n + nk + 2) * kEps;
  for (std::size_t m = 0; m < data.positivity.size(); ++m) {
    const std::vector<double>& row = data.positivity[m];
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(data.n, data.n);
    double norms = 0.0;
    for (std::size_t k = 0; k < nk; ++k) {
      b += row[k] * P[k];
      norms += (products * std::abs(row[k]) + data.rounding * data.positivity_bound[m][k]) * P[k].norm();
    }
    const SmallestEigenvalue e = SmallestSymmetricEigenvalue(b);
    const double allowance = e.allowance + norms;
    check.passed = check.passed && e.value > allowance;
    check.p_min = std::min(check.p_min, e.value - allowance);
    check.p_max = std::max(check.p_max, e.largest + allowance);
    ++check.coefficients;
  }
  for (std::size_t r = 0; r < data.derivative_s.size(); ++r) {
    const std::vector<std::vector<double>>& rate = data.derivative_s[r];
    for (std::size_t m = 0; m < rate.size(); ++m) {
      Eigen::MatrixXd b = Eigen::MatrixXd::Zero(data.n, data.n);
      double norms = 0.0;
      for (std::size_t k = 0; k < nk; ++k) {
        const Eigen::MatrixXd& a = data.derivative_a[m][k];
        b -= a.transpose() * P[k] + P[k] * a + rate[m][k] * P[k];
        norms += (products * (2.0 * a.norm() + std::abs(rate[m][k])) +
                  data.rounding * (2.0 * data.derivative_a_bound[m][k] + data.derivative_s_bound[r][m][k])) *
                 P[k].norm();
      }
      const SmallestEigenvalue e = SmallestSymmetricEigenvalue(b);
      const double allowance = e.allowance + norms;
      check.passed = check.passed && e.value > allowance;
      check.margin = std::min(check.margin, e.value - allowance);
      ++check.coefficients;
    }
  }
  if (!check.passed) {
    check.margin = 0.0;
    check.p_min = 0.0;
  }
  return check;
}

bool BoxPolyaApplies(const LpvModel& model) {
  if (model.scheduling() == LpvModel::Scheduling::kSimplex) return false;
  const ParameterMatrix::Form f = model.a().form();
  return !model.parameters().empty() &&
         (f == ParameterMatrix::Form::kPolynomial || f == ParameterMatrix::Form::kConstant);
}

std::vector<PolynomialTerm> BoxPolynomialTerms(const ParameterMatrix& a, std::size_t dims) {
  if (a.form() == ParameterMatrix::Form::kPolynomial) return a.terms();
  if (a.form() == ParameterMatrix::Form::kConstant) return {{std::vector<int>(dims, 0), a.matrices().front()}};
  ThrowInputError(kSource, "A", "needs a polynomial or constant A", FormName(a.form()));
}

CertifyReport CertifyBoxPolya(const LpvModel& model, LmiSolver& solver, const CertifyOptions& options) {
  const std::string source = "LPV model '" + model.name() + "'";
  if (!BoxPolyaApplies(model)) {
    ThrowInputError(source, "A",
                    "the box Polya conditions need a polynomial (or constant) A over a parameter box; "
                    "gridded models and gain-table loops use the cell refinement, polytopes their own Polya conditions");
  }
  return CertifyBoxPolynomial(BoxPolynomialTerms(model.a(), model.parameters().size()), model.parameters(), solver,
                              options, source);
}

namespace {

// CertifyBoxPolynomial on the scaled terms, the parameters with scaled
// rates and options with the scaled decay rate.
CertifyReport CertifyBoxPolynomialScaled(const std::vector<PolynomialTerm>& terms, const ParameterSet& parameters,
                                         LmiSolver& solver, const CertifyOptions& options) {
  const std::size_t d = parameters.size();
  const MatrixFunctionPtr A =
      MakePolynomialFunction(terms, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(d)),
                             Eigen::VectorXd::Ones(static_cast<Eigen::Index>(d)));

  {
    const double n = static_cast<double>(terms.front().coefficient.rows());
    CheckLmiSize(static_cast<double>(MakeLyapunovBasis(options.lyapunov, parameters).size()) * n * (n + 1) / 2 + 1,
                 options.lyapunov.ToString() + " P of " + std::to_string(terms.front().coefficient.rows()) + " states",
                 options.max_lmi_scalars);
  }
  CertifyReport report;
  report.lyapunov = options.lyapunov;
  report.parameter_names = parameters.Names();
  report.axes = SampleAxes(parameters, A->Breakpoints(), options.min_axis_samples);
  report.frozen = AnalyseFrozen(*A, report.axes, report.parameter_names, options.frozen);
  report.basis = MakeLyapunovBasis(options.lyapunov, parameters);
  report.rate_vertices = RateVertices(report.basis, parameters);
  report.samples = BoxCorners(parameters);
  // The pull inside P's bounds below relies on it (MakeLyapunovBasis's order).
  if (report.basis.exponents.empty() ||
      std::any_of(report.basis.exponents[0].begin(), report.basis.exponents[0].end(), [](int e) { return e != 0; })) {
    throw std::logic_error("CertifyBoxPolynomial: the basis's first term is not the constant");
  }
  report.rounds = 1;
  const BoxPolyaData data =
      BuildBoxPolyaData(terms, parameters, report.basis, options.polya_order, options.decay_rate, report.rate_vertices);

  report.bernstein_coefficients = data.positivity.size() + data.derivative_a.size() * data.derivative_s.size();
  const int n = data.n;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  double a_bound = 0.0;  // ||A(rho)|| over the box
  for (const PolynomialTerm& t : terms) {
    double m = t.coefficient.norm();
    for (std::size_t j = 0; j < d; ++j) {
      m *= std::pow(std::max(std::abs(parameters[j].min()), std::abs(parameters[j].max())), t.exponents[j]);
    }
    a_bound += m;
  }
  double rate_bound = 0.0;  // a bound of the rate term's weights
  for (const auto& per_rate : data.derivative_s) {
    for (const auto& row : per_rate) {
      for (double s : row) rate_bound = std::max(rate_bound, std::abs(s));
    }
  }
  const auto start = std::chrono::steady_clock::now();
  for (const bool margin : {true, false}) {
    LmiProblem problem;
    std::vector<VariableId> vars;
    for (std::size_t k = 0; k < report.basis.size(); ++k) {
      vars.push_back(problem.AddSymmetric(report.basis.size() == 1 ? "P" : "P" + std::to_string(k), n));
    }
    VariableId t;
    if (margin) t = problem.AddScalar("t");
    const double lower = margin ? 1.0 / options.condition_bound : 1.0;
    for (const std::vector<double>& row : data.positivity) {
      LmiExpression b(n, n);
      for (std::size_t k = 0; k < vars.size(); ++k) {
        if (row[k] != 0.0) b += row[k] * problem.Var(vars[k]);
      }
      problem.AddLmi("P coefficient", b - LmiExpression::Constant(lower * I));
      if (margin) problem.AddLmi("P coefficient <= I", LmiExpression::Constant(I) - b);
    }
    for (std::size_t r = 0; r < data.derivative_s.size(); ++r) {
      for (std::size_t m = 0; m < data.derivative_a.size(); ++m) {
        LmiExpression b(n, n);
        for (std::size_t k = 0; k < vars.size(); ++k) {
          const LmiExpression X = problem.Var(vars[k]);
          const Eigen::MatrixXd& ak = data.derivative_a[m][k];
          if (!ak.isZero(0.0)) b += ak.transpose() * X + X * ak;
          const double s = data.derivative_s[r][m][k];
          if (s != 0.0) b += s * X;
        }
        LmiExpression c = -b;
        if (margin) c -= problem.Scaled(t, I);
        problem.AddLmi("derivative coefficient " + RateLabel(report.rate_vertices[r]), c, margin ? 0.0 : 1.0);
      }
    }
    if (margin) AddMarginObjective(problem, t, 2.0 * a_bound + 2.0 * options.decay_rate + 1.0 + 2.0 * rate_bound);
    LmiSolution solution;
    if (!SolveCoefficientForm(problem, margin, t, solver, options.solve, &report, &solution)) continue;
    if (!margin) {
      report.lmi_verdict = Verify(problem, solution, options.verdict);
      if (report.lmi_verdict.verdict != Verdict::kFeasible) continue;
    }
    std::vector<Eigen::MatrixXd> values;
    for (VariableId v : vars) values.push_back(problem.VariableValue(v, solution.x));
    // The verification, independent of the solver: the coefficients
    // recomputed from the P_k, each positive definite above its rounding
    // allowance (the margin form's normalisation, met by a solver only to its
    // tolerance, is not part of it).
    const BoxPolyaCheck check = CheckBoxPolyaCertificate(data, values);
    if (margin) report.lmi_verdict = CoefficientCheckVerdict(check.passed, check.coefficients, "Bernstein", solution);
    if (!check.passed) continue;
    report.verdict = Verdict::kFeasible;
    report.guarantee = CertificateGuarantee::kWholeSetBoxPolya;
    report.P = values;
    report.margin = check.margin;
    report.p_min = check.p_min;
    report.p_max = check.p_max;
    break;
  }
  if (report.verdict != Verdict::kFeasible) {
    // The relaxation proves nothing when it fails. The class's conditions at
    // sample points of the box are necessary: a verified infeasibility
    // certificate there shows that no Lyapunov function of the class exists.
    report.verdict = Verdict::kUnknown;
    report.guarantee = CertificateGuarantee::kNone;
    LyapunovLmiOptions necessary_options;
    necessary_options.form = LyapunovLmiOptions::Form::kFeasibility;
    necessary_options.decay_rate = options.decay_rate;
    necessary_options.condition_bound = options.condition_bound;
    necessary_options.parameter_names = report.parameter_names;
    const std::vector<Eigen::VectorXd> samples = ProductPoints(report.axes);
    const LyapunovLmi necessary = BuildLyapunovLmi(*A, report.basis, samples, report.rate_vertices, necessary_options);
    LmiSolveOptions cold = options.solve;
    cold.warm_start = nullptr;
    const LmiSolution solution = solver.Solve(necessary.problem, cold);
    ++report.solves;
    report.solver_status = solution.status;
    const VerdictReport v = Verify(necessary.problem, solution, options.verdict);
    if (v.verdict == Verdict::kInfeasible) {
      report.verdict = Verdict::kInfeasible;
      report.lmi_verdict = v;
      report.samples = samples;
      report.infeasibility_certificate = solution.lmi_duals;
    }
  }
  report.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.method = options.lyapunov.ToString() + " P, Bernstein degrees " + DegreesText(data.m_degrees) +
                  " with Polya order " + std::to_string(options.polya_order);
  if (report.verdict == Verdict::kInfeasible) {
    report.note = "no Lyapunov function of the class exists (verified certificate at " +
                  std::to_string(report.samples.size()) + " sample points)";
  } else if (report.verdict == Verdict::kUnknown) {
    report.note = "the relaxation gives no certificate (it is sufficient only; a higher degree or Polya order may)";
  }
  return report;
}

}  // namespace

CertifyReport CertifyBoxPolynomial(const std::vector<PolynomialTerm>& terms, const ParameterSet& parameters,
                                   LmiSolver& solver, const CertifyOptions& options, const std::string& source) {
  options.Check();
  if (options.lyapunov.kind == LyapunovClass::Kind::kBasis) {
    ThrowInputError(source, "lyapunov",
                    "the box Polya conditions take the constant, affine and poly:G classes; basis functions use "
                    "the cell refinement",
                    options.lyapunov.ToString());
  }
  if (parameters.empty()) ThrowInputError(source, "parameters", "the box Polya conditions need a parameter box");
  if (terms.empty()) ThrowInputError(source, "A", "no polynomial terms");
  const std::size_t d = parameters.size();
  // The scale-free form (problem_scaling.h), from A at the sample points.
  const MatrixFunctionPtr A =
      MakePolynomialFunction(terms, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(d)),
                             Eigen::VectorXd::Ones(static_cast<Eigen::Index>(d)));
  std::vector<Eigen::VectorXd> points = ProductPoints(SampleAxes(parameters, {}, options.min_axis_samples));
  for (const Eigen::VectorXd& corner : BoxCorners(parameters)) points.push_back(corner);
  const ProblemScaling scaling = FunctionScaling(*A, points);
  const Eigen::VectorXd state = scaling.StateScale(A->rows());
  const Eigen::VectorXd left = state.cwiseInverse() / scaling.time_scale;
  std::vector<PolynomialTerm> scaled = terms;
  for (PolynomialTerm& t : scaled) t.coefficient = left.asDiagonal() * t.coefficient * state.asDiagonal();
  CertifyReport report = CertifyBoxPolynomialScaled(scaled, ScaleRates(parameters, scaling.time_scale), solver,
                                                    ScaledCertifyOptions(options, scaling));
  FinishCertifyReport(scaling, options, &report);
  return report;
}

}  // namespace lpv
