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
// the operations T supports (T = LmiExpression or Eigen::MatrixXd).
template <typename T>
struct Conditions {
  Poly<T> positivity;               // (sum alpha)^d P
  std::vector<Poly<T>> derivative;  // per rate vertex: -(sum alpha)^d [...]
};

template <typename T>
Conditions<T> BuildConditions(const std::vector<Eigen::MatrixXd>& A, const std::vector<Exponent>& exponents,
                              const std::vector<T>& P, int polya, double decay,
                              const std::vector<Eigen::VectorXd>& rates) {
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
  for (const Eigen::VectorXd& v : rates) {
    Poly<T> total = lyapunov;
    // dP/dt = sum_j v_j dP/dalpha_j, degree g - 1, homogenised by (sum alpha)^2.
    for (const auto& [m, r] : HomogenisedRateTerm(exponents, P, v, n)) AddTo(&total, m, r);
    Poly<T> negated;
    for (const auto& [m, t] : TimesSumPower(total, n, polya)) negated.emplace(m, T(-1.0 * t));
    c.derivative.push_back(std::move(negated));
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
                                 const std::vector<Eigen::VectorXd>& rate_vertices) {
  CheckVertices(vertices);
  const std::vector<Exponent> exponents = HomogeneousExponents(vertices.size(), degree);
  if (P.size() != exponents.size()) throw std::invalid_argument("Polya certificate: wrong number of P_k");
  const Conditions<Eigen::MatrixXd> c = BuildConditions(vertices, exponents, P, polya, decay, rate_vertices);
  PolyaCheck check;
  check.passed = true;
  check.margin = std::numeric_limits<double>::infinity();
  check.p_min = std::numeric_limits<double>::infinity();
  for (const auto& [m, coefficient] : c.positivity) {
    const SmallestEigenvalue e = SmallestSymmetricEigenvalue(coefficient / Multinomial(m));
    check.passed = check.passed && e.value > e.allowance;
    check.p_min = std::min(check.p_min, e.value - e.allowance);
    check.p_max = std::max(check.p_max, e.largest);
    ++check.coefficients;
  }
  for (const Poly<Eigen::MatrixXd>& poly : c.derivative) {
    for (const auto& [m, coefficient] : poly) {
      const SmallestEigenvalue e = SmallestSymmetricEigenvalue(coefficient / Multinomial(m));
      check.passed = check.passed && e.value > e.allowance;
      check.margin = std::min(check.margin, e.value - e.allowance);
      ++check.coefficients;
    }
  }
  if (!check.passed) {
    check.margin = 0.0;
    check.p_min = 0.0;
  }
  return check;
}

namespace {

// CertifyPolytope on the scaled vertices, nu the scaled bound on the
// weights' rates and options with the scaled decay rate.
CertifyReport CertifyPolytopeScaled(const std::vector<Eigen::MatrixXd>& A, double nu, LmiSolver& solver,
                                    const CertifyOptions& options) {
  const int g = options.lyapunov.degree;
  const std::size_t nv = A.size();
  const int n = static_cast<int>(A[0].rows());
  const std::vector<Exponent> exponents = HomogeneousExponents(nv, g);
  const std::vector<Eigen::VectorXd> rates = SimplexRateVertices(nv, nu);

  CertifyReport report;
  report.lyapunov = options.lyapunov;
  report.method = options.lyapunov.ToString() + " homogeneous P on the simplex, Polya order " +
                  std::to_string(options.polya_order);
  report.frozen = AnalyseFrozenPolytope(A, options.frozen);
  report.basis = HomogeneousBasis(nv, g);
  report.rate_vertices = rates;
  for (std::size_t i = 0; i < nv; ++i) report.parameter_names.push_back("alpha" + std::to_string(i + 1));
  report.rounds = 1;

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
    VariableId t;
    if (margin) t = problem.AddScalar("t");
    const Conditions<LmiExpression> c = BuildConditions(A, exponents, P, options.polya_order, options.decay_rate, rates);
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
    if (margin) AddMarginObjective(problem, t, 2.0 * largest_a + 2.0 * options.decay_rate + 1.0 + 2.0 * nu * g);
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
    // allowance (what stability needs; the margin form's normalisation of
    // the coefficients, which a solver meets only to its tolerance, is not
    // part of it).
    const PolyaCheck check = CheckPolyaCertificate(A, g, values, options.polya_order, options.decay_rate, rates);
    if (margin) report.lmi_verdict = CoefficientCheckVerdict(check.passed, check.coefficients, "Polya", solution);
    if (!check.passed) continue;
    report.verdict = Verdict::kFeasible;
    report.guarantee = CertificateGuarantee::kWholeSetPolya;
    report.P = values;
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
  CertifyReport report = CertifyPolytopeScaled(A, nu, solver, ScaledCertifyOptions(options, scaling));
  FinishCertifyReport(scaling, options, &report);
  return report;
}

}  // namespace lpv
