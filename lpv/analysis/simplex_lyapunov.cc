#include "lpv/analysis/simplex_lyapunov.h"

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "lpv/analysis/certify_scaling.h"
#include "lpv/analysis/frozen_analysis.h"
#include "lpv/analysis/lyapunov_lmi.h"
#include "lpv/analysis/simplex_polynomial.h"
#include "lpv/analysis/symmetric_eigen.h"
#include "lpv/lmi/definiteness.h"
#include "lpv/core/error.h"
#include "lpv/lmi/lmi_problem.h"

namespace lpv {

namespace {

using Exponent = SimplexExponent;
template <typename T>
using Poly = SimplexPoly<T>;

template <typename T>
void AddTo(Poly<T>* p, const Exponent& m, const T& value) {
  AddTerm(p, m, value);
}

// The two conditions of the file comment as polynomials in alpha with
// coefficients of type T, built from P_k (in the order of `exponents`) by
// the operations T supports (T = LmiExpression or Eigen::MatrixXd). With a
// rate slack (simplex_lyapunov.h, RateSlackT) the rate term is bounded by
// nu Z instead of being enumerated at the rate vertices, and `bounds` holds
// the 2N + 1 conditions (sum alpha)^d (X_j -+ (dP/dalpha_j - Q)) (in pairs)
// and (sum alpha)^d (Z - sum_j X_j) (last).
template <typename T>
struct Conditions {
  Poly<T> positivity;               // (sum alpha)^d P
  std::vector<Poly<T>> derivative;  // per rate vertex (or one with the slack): -(sum alpha)^d [...]
  std::vector<Poly<T>> bounds;      // the slack's conditions (empty without): pairs per X_j, then Z
};

template <typename T>
struct RateSlackT {
  double nu = 0.0;
  std::vector<Exponent> exponents;  // of Q, Z and each X_j: degree g - 1
  std::vector<T> Q;
  std::vector<T> Z;                 // Z >= sum_j X_j
  std::vector<std::vector<T>> X;    // X[j][m]
};

template <typename T>
Conditions<T> BuildConditions(const std::vector<Eigen::MatrixXd>& A, const std::vector<Exponent>& exponents,
                              const std::vector<T>& P, int polya, double decay,
                              const std::vector<Eigen::VectorXd>& rates, const RateSlackT<T>* slack = nullptr) {
  const std::size_t n = A.size();
  Poly<T> p;
  for (std::size_t k = 0; k < exponents.size(); ++k) AddTo(&p, exponents[k], P[k]);
  Conditions<T> c;
  c.positivity = TimesSumPower(p, n, polya);
  // A(alpha)'P + PA: degree g + 1.
  Poly<T> lyapunov;
  for (std::size_t k = 0; k < exponents.size(); ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      Exponent e = exponents[k];
      ++e[i];
      AddTo(&lyapunov, e, T(A[i].transpose() * P[k] + P[k] * A[i]));
    }
  }
  if (decay != 0.0) {
    for (const auto& [m, v] : TimesSum(p, n)) AddTo(&lyapunov, m, T(2.0 * decay * v));
  }
  auto negated_power = [&](const Poly<T>& total) {
    Poly<T> negated;
    for (const auto& [m, t] : TimesSumPower(total, n, polya)) negated.emplace(m, T(-1.0 * t));
    return negated;
  };
  if (slack != nullptr) {
    // For every admissible rate r (sum r = 0, |r_j| <= nu):
    // dP/dt = sum_j r_j (D_j - Q) <= sum_j |r_j| X_j <= nu sum_j X_j <= nu Z
    // whenever X_j >= +-(D_j - Q), D_j = dP/dalpha_j, and Z >= sum_j X_j (Z
    // keeps each derivative coefficient to three matrices, where sum_j X_j
    // would put all N + 2 in every one of them).
    Poly<T> total = lyapunov;
    Poly<T> z;
    for (std::size_t m = 0; m < slack->exponents.size(); ++m) AddTo(&z, slack->exponents[m], slack->Z[m]);
    for (const auto& [m, v] : TimesSumPower(z, n, 2)) AddTo(&total, m, T(slack->nu * v));
    c.derivative.push_back(negated_power(total));
    for (std::size_t j = 0; j < n; ++j) {
      Poly<T> d_minus_q;  // D_j - Q, degree g - 1
      for (std::size_t k = 0; k < exponents.size(); ++k) {
        const int kj = exponents[k][j];
        if (kj == 0) continue;
        Exponent e = exponents[k];
        --e[j];
        AddTo(&d_minus_q, e, T(static_cast<double>(kj) * P[k]));
      }
      for (std::size_t m = 0; m < slack->exponents.size(); ++m) AddTo(&d_minus_q, slack->exponents[m], T(-1.0 * slack->Q[m]));
      for (const double sign : {-1.0, 1.0}) {
        Poly<T> bound;
        for (std::size_t m = 0; m < slack->exponents.size(); ++m) AddTo(&bound, slack->exponents[m], slack->X[j][m]);
        for (const auto& [m, v] : d_minus_q) AddTo(&bound, m, T(sign * v));
        c.bounds.push_back(TimesSumPower(bound, n, polya));
      }
    }
    Poly<T> z_bound = z;  // Z - sum_j X_j
    for (std::size_t j = 0; j < n; ++j) {
      for (std::size_t m = 0; m < slack->exponents.size(); ++m) {
        AddTo(&z_bound, slack->exponents[m], T(-1.0 * slack->X[j][m]));
      }
    }
    c.bounds.push_back(TimesSumPower(z_bound, n, polya));
    return c;
  }
  for (const Eigen::VectorXd& v : rates) {
    Poly<T> total = lyapunov;
    // dP/dt = sum_j v_j dP/dalpha_j, degree g - 1, homogenised by (sum alpha)^2.
    for (const auto& [m, r] : HomogenisedRateTerm(exponents, P, v, n)) AddTo(&total, m, r);
    c.derivative.push_back(negated_power(total));
  }
  return c;
}

void CheckVertices(const std::vector<Eigen::MatrixXd>& vertices) {
  if (vertices.size() < 2) throw std::invalid_argument("Polya certificate: at least two vertices are needed");
  for (const Eigen::MatrixXd& a : vertices) {
    if (a.rows() != a.cols() || a.rows() != vertices[0].rows()) {
      throw std::invalid_argument("Polya certificate: vertices must be square and of one size");
    }
  }
}

}  // namespace

std::vector<std::vector<int>> HomogeneousExponents(std::size_t n, int g) {
  std::vector<std::vector<int>> out;
  std::vector<int> e(n, 0);
  std::function<void(std::size_t, int)> place = [&](std::size_t i, int left) {
    if (i + 1 == n) {
      e[i] = left;
      out.push_back(e);
      return;
    }
    for (int k = left; k >= 0; --k) {
      e[i] = k;
      place(i + 1, left - k);
    }
  };
  if (n > 0) place(0, g);
  return out;
}

LyapunovBasis HomogeneousBasis(std::size_t n, int g) {
  LyapunovBasis basis;
  basis.offset = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  basis.scale = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(n));
  basis.exponents = HomogeneousExponents(n, g);
  basis.depends.assign(n, g >= 1);
  return basis;
}

std::vector<Eigen::VectorXd> SimplexRateVertices(std::size_t n, double nu) {
  if (n < 2 || !(nu >= 0.0)) throw std::invalid_argument("SimplexRateVertices: need N >= 2 and nu >= 0");
  if (nu == 0.0) return {Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n))};
  std::vector<Eigen::VectorXd> out;
  const std::size_t patterns = std::size_t{1} << (n - 1);
  for (std::size_t free = 0; free < n; ++free) {
    for (std::size_t s = 0; s < patterns; ++s) {
      Eigen::VectorXd r(static_cast<Eigen::Index>(n));
      double sum = 0.0;
      std::size_t bit = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (i == free) continue;
        r(static_cast<Eigen::Index>(i)) = ((s >> bit++) & 1U) ? nu : -nu;
        sum += r(static_cast<Eigen::Index>(i));
      }
      r(static_cast<Eigen::Index>(free)) = -sum;
      if (std::abs(sum) > nu * (1.0 + 1e-12)) continue;
      bool duplicate = false;
      for (const Eigen::VectorXd& q : out) duplicate = duplicate || (q - r).lpNorm<Eigen::Infinity>() == 0.0;
      if (!duplicate) out.push_back(r);
    }
  }
  return out;
}

PolyaCheck CheckPolyaCertificate(const std::vector<Eigen::MatrixXd>& vertices, int degree,
                                 const std::vector<Eigen::MatrixXd>& P, int polya, double decay,
                                 const std::vector<Eigen::VectorXd>& rate_vertices, const SimplexRateSlack* slack) {
  CheckVertices(vertices);
  const std::vector<Exponent> exponents = HomogeneousExponents(vertices.size(), degree);
  if (P.size() != exponents.size()) throw std::invalid_argument("Polya certificate: wrong number of P_k");
  RateSlackT<Eigen::MatrixXd> s;
  if (slack != nullptr) {
    s.nu = slack->nu;
    s.exponents = HomogeneousExponents(vertices.size(), std::max(0, degree - 1));
    if (degree < 1 || slack->Q.size() != s.exponents.size() || slack->X.size() != vertices.size()) {
      throw std::invalid_argument("Polya certificate: the rate slack does not fit the degree and the vertices");
    }
    for (const auto& xj : slack->X) {
      if (xj.size() != s.exponents.size()) throw std::invalid_argument("Polya certificate: wrong number of X_j terms");
    }
    if (slack->Z.size() != s.exponents.size()) throw std::invalid_argument("Polya certificate: wrong number of Z terms");
    s.Q = slack->Q;
    s.Z = slack->Z;
    s.X = slack->X;
  }
  const Conditions<Eigen::MatrixXd> c =
      BuildConditions(vertices, exponents, P, polya, decay, rate_vertices, slack != nullptr ? &s : nullptr);
  PolyaCheck check;
  check.passed = true;
  check.margin = std::numeric_limits<double>::infinity();
  check.p_min = std::numeric_limits<double>::infinity();
  for (const auto& [m, coefficient] : c.positivity) {
    const DefinitenessBound e = PositiveDefiniteBound(coefficient / Multinomial(m));
    check.passed = check.passed && e.positive;
    check.p_min = std::min(check.p_min, e.lower);
    check.p_max = std::max(check.p_max, e.largest);
    ++check.coefficients;
  }
  for (const Poly<Eigen::MatrixXd>& poly : c.derivative) {
    for (const auto& [m, coefficient] : poly) {
      const DefinitenessBound e = PositiveDefiniteBound(coefficient / Multinomial(m));
      check.passed = check.passed && e.positive;
      check.margin = std::min(check.margin, e.lower);
      ++check.coefficients;
    }
  }
  // The slack's bounds: a solver leaves them active (X_j = +-(...) to its
  // tolerance), so they are not required to be strictly positive. If every
  // coefficient of both bounds of X_j has lambda_min >= -eps_j (rigorous
  // lower bounds), then X_j + eps_j I >= +-(D_j - Q) on the simplex and the
  // rate term is below nu sum_j (X_j + eps_j I): the derivative margin pays
  // nu sum_j eps_j.
  // Likewise Z + eps_z I >= sum_j X_j: the margin pays nu (eps_z + sum_j
  // eps_j) in all.
  double shortfall = 0.0;
  auto missing = [&](const Poly<Eigen::MatrixXd>& poly) {
    double eps = 0.0;
    for (const auto& [m, coefficient] : poly) {
      eps = std::max(eps, -PositiveDefiniteBound(coefficient / Multinomial(m)).lower);
      ++check.coefficients;
    }
    return eps;
  };
  if (!c.bounds.empty()) {
    for (std::size_t j = 0; j + 1 < c.bounds.size(); j += 2) shortfall += std::max(missing(c.bounds[j]), missing(c.bounds[j + 1]));
    shortfall += missing(c.bounds.back());
  }
  if (slack != nullptr && shortfall > 0.0) {
    check.margin -= slack->nu * shortfall;
    check.passed = check.passed && check.margin > 0.0;
  }
  if (!check.passed) {
    check.margin = 0.0;
    check.p_min = 0.0;
  }
  return check;
}

double SimplexRateVertexCount(std::size_t n) {
  // Each vertex has n - 1 entries +-nu and one free entry -sum with |sum|
  // <= nu. For odd n the free entry is 0 and the others balance: n
  // binom(n - 1, (n - 1) / 2) vectors. For even n every entry is +-nu with
  // sum 0: binom(n, n / 2) vectors (each found from every free index).
  if (n < 2) return 1.0;
  auto binomial = [](double a, double b) { return std::exp(std::lgamma(a + 1) - std::lgamma(b + 1) - std::lgamma(a - b + 1)); };
  const double m = static_cast<double>(n);
  return std::round(n % 2 == 1 ? m * binomial(m - 1, (m - 1) / 2) : binomial(m, m / 2));
}

namespace {

// The number of monomials of degree D in N weights: binom(N - 1 + D, D).
double MonomialCount(std::size_t n, int degree) {
  if (degree < 0) return 0.0;
  return std::exp(std::lgamma(static_cast<double>(n) + degree) - std::lgamma(degree + 1.0) -
                  std::lgamma(static_cast<double>(n)));
}

// CertifyPolytope on the scaled vertices, nu the scaled bound on the
// weights' rates and options with the scaled decay rate.
CertifyReport CertifyPolytopeScaled(const std::vector<Eigen::MatrixXd>& A, double nu, LmiSolver& solver,
                                    const CertifyOptions& options, const std::string& source) {
  const int g = options.lyapunov.degree;
  const int d = options.polya_order;
  const std::size_t nv = A.size();
  const int n = static_cast<int>(A[0].rows());
  // The size of each formulation, before anything is built.
  const double positivity = MonomialCount(nv, g + d);
  const double derivative = MonomialCount(nv, g + 1 + d);
  const double vertex_blocks = nu > 0.0 && g >= 1 ? SimplexRateVertexCount(nv) * derivative : derivative;
  const double slack_blocks = derivative + (2.0 * static_cast<double>(nv) + 1.0) * MonomialCount(nv, g - 1 + d);
  bool use_slack = false;
  if (nu > 0.0 && g >= 1) {
    switch (options.simplex_rate_term) {
      case CertifyOptions::SimplexRateTerm::kVertices:
        use_slack = false;
        break;
      case CertifyOptions::SimplexRateTerm::kSlack:
        use_slack = true;
        break;
      case CertifyOptions::SimplexRateTerm::kAuto:
        use_slack = SimplexRateVertexCount(nv) > kMaxEnumeratedRateVertices;
        break;
    }
  }
  const double blocks = positivity + (use_slack ? slack_blocks : vertex_blocks);
  if (blocks > kMaxPolyaConditions) {
    ThrowInputError(source, "lyapunov",
                    "the Polya conditions of " + options.lyapunov.ToString() + " P with Polya order " + std::to_string(d) +
                        " on " + std::to_string(nv) + " vertices have " + FormatNumber(std::round(blocks)) +
                        " coefficient conditions (" + (use_slack ? "rate term bounded by slack matrices" : "rate vertices enumerated") +
                        "; limit " + FormatNumber(kMaxPolyaConditions) +
                        "): lower the degree or the Polya order, or use the constant class (one condition per vertex)");
  }
  const double matrices = MonomialCount(nv, g) + (use_slack ? (2.0 + static_cast<double>(nv)) * MonomialCount(nv, g - 1) : 0.0);
  CheckLmiSize(matrices * n * (n + 1) / 2.0 + 1.0,
               options.lyapunov.ToString() + " homogeneous P of " + std::to_string(n) + " states on " +
                   std::to_string(nv) + " vertices",
               options.max_lmi_scalars);
  const std::vector<Exponent> exponents = HomogeneousExponents(nv, g);
  const std::vector<Eigen::VectorXd> rates = use_slack ? std::vector<Eigen::VectorXd>{} : SimplexRateVertices(nv, nu);

  CertifyReport report;
  report.lyapunov = options.lyapunov;
  report.method = options.lyapunov.ToString() + " homogeneous P on the simplex, Polya order " + std::to_string(d) +
                  (nu > 0.0 && g >= 1
                       ? (use_slack ? ", rate term bounded by slack matrices (the " + FormatNumber(SimplexRateVertexCount(nv)) +
                                          " rate vertices would give " + FormatNumber(std::round(vertex_blocks)) + " conditions)"
                                    : ", " + std::to_string(rates.size()) + " rate vertices")
                       : std::string());
  report.frozen = AnalyseFrozenPolytope(A, options.frozen);
  report.basis = HomogeneousBasis(nv, g);
  report.rate_vertices = use_slack ? std::vector<Eigen::VectorXd>{} : rates;
  for (std::size_t i = 0; i < nv; ++i) report.parameter_names.push_back("alpha" + std::to_string(i + 1));
  report.rounds = 1;
  const std::vector<Exponent> slack_exponents = use_slack ? HomogeneousExponents(nv, g - 1) : std::vector<Exponent>{};

  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const auto start = std::chrono::steady_clock::now();
  // The margin form first, then the homogeneous feasibility form.
  for (const bool margin : {true, false}) {
    LmiProblem problem;
    std::vector<VariableId> vars;
    std::vector<LmiExpression> P;
    for (std::size_t k = 0; k < exponents.size(); ++k) {
      vars.push_back(problem.AddSymmetric("P" + std::to_string(k), n));
      P.push_back(problem.Var(vars.back()));
    }
    RateSlackT<LmiExpression> slack;
    std::vector<VariableId> q_vars, z_vars;
    std::vector<std::vector<VariableId>> x_vars(use_slack ? nv : 0);
    if (use_slack) {
      slack.nu = nu;
      slack.exponents = slack_exponents;
      for (std::size_t m = 0; m < slack_exponents.size(); ++m) {
        q_vars.push_back(problem.AddSymmetric("Q" + std::to_string(m), n));
        slack.Q.push_back(problem.Var(q_vars.back()));
      }
      for (std::size_t m = 0; m < slack_exponents.size(); ++m) {
        z_vars.push_back(problem.AddSymmetric("Z" + std::to_string(m), n));
        slack.Z.push_back(problem.Var(z_vars.back()));
      }
      slack.X.resize(nv);
      for (std::size_t j = 0; j < nv; ++j) {
        for (std::size_t m = 0; m < slack_exponents.size(); ++m) {
          x_vars[j].push_back(problem.AddSymmetric("X" + std::to_string(j) + "_" + std::to_string(m), n));
          slack.X[j].push_back(problem.Var(x_vars[j].back()));
        }
      }
    }
    VariableId t;
    if (margin) t = problem.AddScalar("t");
    const Conditions<LmiExpression> c =
        BuildConditions(A, exponents, P, d, options.decay_rate, rates, use_slack ? &slack : nullptr);
    const double lower = margin ? 1.0 / options.condition_bound : 1.0;
    double largest_a = 0.0;
    for (const Eigen::MatrixXd& a : A) largest_a = std::max(largest_a, a.norm());
    for (const auto& [m, coefficient] : c.positivity) {
      const LmiExpression b = (1.0 / Multinomial(m)) * coefficient;
      problem.AddLmi("P coefficient", b - LmiExpression::Constant(lower * I));
      if (margin) problem.AddLmi("P coefficient <= I", LmiExpression::Constant(I) - b);
    }
    for (const Poly<LmiExpression>& poly : c.derivative) {
      for (const auto& [m, coefficient] : poly) {
        LmiExpression b = (1.0 / Multinomial(m)) * coefficient;
        if (margin) b -= problem.Scaled(t, I);
        problem.AddLmi("derivative coefficient", b, margin ? 0.0 : 1.0);
      }
    }
    for (std::size_t k = 0; k < c.bounds.size(); ++k) {
      for (const auto& [m, coefficient] : c.bounds[k]) {
        const std::string name = k + 1 == c.bounds.size() ? std::string("rate slack Z")
                                                            : "rate slack " + std::to_string(k / 2 + 1) +
                                                                  (k % 2 == 0 ? " upper" : " lower");
        problem.AddLmi(name, (1.0 / Multinomial(m)) * coefficient);
      }
    }
    if (margin) AddMarginObjective(problem, t, 2.0 * largest_a + 2.0 * options.decay_rate + 1.0 + 2.0 * nu * g);
    LmiSolution solution;
    if (!SolveCoefficientForm(problem, margin, t, solver, options.solve, &report, &solution)) continue;
    if (!margin) {
      report.lmi_verdict = Verify(problem, solution, options.verdict);
      if (report.lmi_verdict.verdict != Verdict::kFeasible) continue;
    }
    std::vector<Eigen::MatrixXd> values;
    for (VariableId v : vars) values.push_back(problem.VariableValue(v, solution.x));
    SimplexRateSlack slack_values;
    if (use_slack) {
      slack_values.nu = nu;
      for (VariableId v : q_vars) slack_values.Q.push_back(problem.VariableValue(v, solution.x));
      for (VariableId v : z_vars) slack_values.Z.push_back(problem.VariableValue(v, solution.x));
      for (const auto& xj : x_vars) {
        slack_values.X.emplace_back();
        for (VariableId v : xj) slack_values.X.back().push_back(problem.VariableValue(v, solution.x));
      }
    }
    // The verification, independent of the solver: the coefficients
    // recomputed from the P_k (and the slack), each positive definite above
    // its rounding allowance (what stability needs; the margin form's
    // normalisation of the coefficients, which a solver meets only to its
    // tolerance, is not part of it).
    const PolyaCheck check = CheckPolyaCertificate(A, g, values, d, options.decay_rate, rates,
                                                   use_slack ? &slack_values : nullptr);
    if (margin) report.lmi_verdict = CoefficientCheckVerdict(check.passed, check.coefficients, "Polya", solution);
    if (!check.passed) continue;
    report.verdict = Verdict::kFeasible;
    report.guarantee = CertificateGuarantee::kWholeSetPolya;
    report.P = values;
    report.has_rate_slack = use_slack;
    report.rate_slack = slack_values;
    report.margin = check.margin;
    report.p_min = check.p_min;
    report.p_max = check.p_max;
    break;
  }
  report.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (report.verdict != Verdict::kFeasible) {
    report.note = "the relaxation gives no certificate (it is sufficient only; a higher degree or Polya order may)";
  }
  return report;
}

}  // namespace

CertifyReport CertifyPolytope(const LpvModel& model, LmiSolver& solver, const CertifyOptions& options) {
  options.Check();
  const std::string source = "LPV model '" + model.name() + "'";
  if (model.scheduling() != LpvModel::Scheduling::kSimplex) {
    ThrowInputError(source, "A", "CertifyPolytope needs a polytopic model");
  }
  if (options.lyapunov.kind == LyapunovClass::Kind::kBasis) {
    ThrowInputError(source, "lyapunov",
                    "basis functions are for box parameter sets; on a polytope use poly:G (homogeneous in the weights)",
                    options.lyapunov.ToString());
  }
  const int g = options.lyapunov.degree;
  const RateBound rate = model.simplex_rate();
  if (g >= 1 && !rate.bounded()) {
    ThrowInputError(source, "simplex_rate",
                    "a parameter-dependent P on a polytope needs a bound on the weights' rates "
                    "(simplex_rate; 0 for time-invariant weights), or use the constant class",
                    "unbounded");
  }
  // The scale-free form (problem_scaling.h).
  const ProblemScaling scaling = ComputeProblemScaling(model.a().matrices());
  std::vector<Eigen::MatrixXd> A;
  for (const Eigen::MatrixXd& v : model.a().matrices()) A.push_back(scaling.ScaleState(v));
  const double nu = g >= 1 ? std::max(std::abs(rate.lower()), std::abs(rate.upper())) / scaling.time_scale : 0.0;
  CertifyReport report = CertifyPolytopeScaled(A, nu, solver, ScaledCertifyOptions(options, scaling), source);
  FinishCertifyReport(scaling, options, &report);
  return report;
}

}  // namespace lpv
