#include "lpv/analysis/lyapunov_lmi.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "lpv/analysis/certify_report.h"
#include "lpv/core/error.h"

namespace lpv {

namespace {

constexpr const char* kSource = "Lyapunov LMI";

}  // namespace

void PullInsideUnitBounds(const LmiProblem& problem, const std::vector<VariableId>& constant,
                          const std::vector<VariableId>& scaled, double kappa, Eigen::VectorXd* x,
                          const std::vector<double>& weights) {
  if (!(kappa > 1.0)) throw std::invalid_argument("PullInsideUnitBounds: kappa must be > 1");
  if (!weights.empty() && weights.size() != constant.size()) {
    throw std::invalid_argument("PullInsideUnitBounds: one weight per constant variable");
  }
  constexpr double kShift = 1e-6;
  const double middle = 0.5 * (1.0 + 1.0 / kappa);
  for (std::size_t k = 0; k < constant.size(); ++k) {
    Eigen::MatrixXd X = (1.0 - kShift) * problem.VariableValue(constant[k], *x);
    if (X.rows() != X.cols()) throw std::invalid_argument("PullInsideUnitBounds: a constant variable is not square");
    X.diagonal().array() += kShift * middle * (weights.empty() ? 1.0 : weights[k]);
    problem.SetVariableValue(constant[k], X, x);
  }
  for (VariableId v : scaled) problem.SetVariableValue(v, (1.0 - kShift) * problem.VariableValue(v, *x), x);
}

bool SolveCoefficientForm(const LmiProblem& problem, bool margin, VariableId t, LmiSolver& solver,
                          const LmiSolveOptions& options, CertifyReport* report, LmiSolution* solution) {
  LmiSolveOptions solve = options;
  if (!margin || (solve.warm_start != nullptr && solve.warm_start->x.size() != problem.num_scalars())) {
    solve.warm_start = nullptr;
  }
  *solution = solver.Solve(problem, solve);
  if (margin) report->margin_solution = std::make_shared<const LmiSolution>(*solution);
  ++report->solves;
  report->solver = solution->solver;
  report->solver_status = solution->status;
  if (solution->x.size() != problem.num_scalars()) return false;
  if (!margin) return true;
  report->lmi_margin = solution->x(problem.variable(t).offset);
  return report->lmi_margin > 0.0;
}

VerdictReport CoefficientCheckVerdict(bool passed, std::size_t coefficients, const std::string& kind,
                                      const LmiSolution& solution) {
  VerdictReport v;
  v.verdict = passed ? Verdict::kFeasible : Verdict::kUnknown;
  v.solver = solution.solver;
  v.solver_status = solution.status;
  v.summary = std::string(passed ? "feasible" : "unknown") + ": " + std::to_string(coefficients) + " " + kind +
              " coefficients recomputed from the P_k" +
              (passed ? ", all positive definite" : ", not all positive definite");
  return v;
}

std::string RateLabel(const Eigen::VectorXd& v) {
  std::string s = "rate=(";
  for (Eigen::Index j = 0; j < v.size(); ++j) {
    if (j > 0) s += ", ";
    s += FormatNumber(v(j));
  }
  return s + ")";
}

void MinimiseScalar(LmiProblem& problem, VariableId v) {
  Eigen::VectorXd objective = Eigen::VectorXd::Zero(problem.num_scalars());
  objective(problem.variable(v).offset) = 1.0;
  problem.SetObjective(objective);
}

void AddMarginObjective(LmiProblem& problem, VariableId t, double cap) {
  problem.AddLmi("t <= cap", LmiExpression::Constant(cap * Eigen::MatrixXd::Ones(1, 1)) -
                                 problem.Scaled(t, Eigen::MatrixXd::Ones(1, 1)));
  Eigen::VectorXd c = Eigen::VectorXd::Zero(problem.num_scalars());
  c(problem.variable(t).offset) = -1.0;
  problem.SetObjective(c);
}

std::string PointLabel(const std::vector<std::string>& names, const Eigen::VectorXd& rho) {
  if (rho.size() == 0) return "(no parameters)";
  std::string s = rho.size() > 1 ? "(" : "";
  for (Eigen::Index j = 0; j < rho.size(); ++j) {
    if (j > 0) s += ", ";
    const std::size_t jj = static_cast<std::size_t>(j);
    s += (jj < names.size() ? names[jj] : "rho" + std::to_string(j)) + "=" + FormatNumber(rho(j));
  }
  return rho.size() > 1 ? s + ")" : s;
}

Eigen::VectorXd CheckFormPoint(const LyapunovLmi& check, const std::vector<Eigen::MatrixXd>& P) {
  if (P.size() != check.P.size()) throw std::invalid_argument("CheckFormPoint: one matrix per P_k");
  Eigen::VectorXd x = Eigen::VectorXd::Zero(check.problem.num_scalars());
  for (std::size_t k = 0; k < P.size(); ++k) check.problem.SetVariableValue(check.P[k], P[k], &x);
  return x;
}

std::vector<Eigen::MatrixXd> LyapunovLmi::Matrices(const Eigen::VectorXd& x) const {
  std::vector<Eigen::MatrixXd> values;
  for (VariableId v : P) values.push_back(problem.VariableValue(v, x));
  return values;
}

LyapunovLmi BuildLyapunovLmi(const MatrixFunction& A, const LyapunovBasis& basis,
                             const std::vector<Eigen::VectorXd>& samples,
                             const std::vector<Eigen::VectorXd>& rate_vertices,
                             const LyapunovLmiOptions& options) {
  if (samples.empty()) ThrowInputError(kSource, "samples", "no sample points");
  if (rate_vertices.empty()) ThrowInputError(kSource, "rate_vertices", "no rate vertices");
  if (A.rows() != A.cols() || A.rows() < 1) {
    ThrowInputError(kSource, "A", "must be square and non-empty",
                    std::to_string(A.rows()) + " x " + std::to_string(A.cols()));
  }
  if (A.dims() != basis.dims()) {
    ThrowInputError(kSource, "A",
                    "is a function of " + std::to_string(A.dims()) + " parameters, the basis of " +
                        std::to_string(basis.dims()));
  }
  if (!(options.decay_rate >= 0.0) || !std::isfinite(options.decay_rate)) {
    ThrowInputError(kSource, "decay_rate", "must be finite and >= 0",
                    FormatNumber(options.decay_rate));
  }
  if (!(options.condition_bound > 1.0) || !std::isfinite(options.condition_bound)) {
    ThrowInputError(kSource, "condition_bound", "must be finite and > 1",
                    FormatNumber(options.condition_bound));
  }
  if (!options.sample_labels.empty() && options.sample_labels.size() != samples.size()) {
    ThrowInputError(kSource, "sample_labels", "must have one label per sample");
  }
  const bool margin = options.form == LyapunovLmiOptions::Form::kMargin;
  const bool check = options.form == LyapunovLmiOptions::Form::kCheck;
  const int n = static_cast<int>(A.rows());
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);

  LyapunovLmi lmi;
  LmiProblem& problem = lmi.problem;
  for (std::size_t k = 0; k < basis.size(); ++k) {
    lmi.P.push_back(problem.AddSymmetric(basis.size() == 1 ? "P" : "P" + std::to_string(k), n));
  }
  if (margin) lmi.t = problem.AddScalar("t");

  // P(rho) = sum_k w_k P_k as an expression.
  auto combination = [&](const Eigen::VectorXd& w) {
    LmiExpression e(n, n);
    for (std::size_t k = 0; k < basis.size(); ++k) {
      const double wk = w(static_cast<Eigen::Index>(k));
      if (wk != 0.0) e += wk * problem.Var(lmi.P[k]);
    }
    return e;
  };

  const bool constant = basis.size() == 1;
  // kMargin: I / kappa <= P(rho_s) <= I; kFeasibility: P(rho_s) >= I;
  // kCheck: P(rho_s) > 0.
  const double lower = margin ? 1.0 / options.condition_bound : check ? 0.0 : 1.0;
  const std::string lower_name = margin ? "P >= I/kappa" : check ? "P > 0" : "P >= I";
  auto label_of = [&](std::size_t s) {
    return options.sample_labels.empty() ? PointLabel(options.parameter_names, samples[s]) : options.sample_labels[s];
  };
  if (constant) {
    problem.AddLmi(lower_name, problem.Var(lmi.P[0]) - LmiExpression::Constant(lower * I));
    if (margin) problem.AddLmi("P <= I", LmiExpression::Constant(I) - problem.Var(lmi.P[0]));
  }
  const LmiRole role = LmiRole::kSampled;
  std::vector<Eigen::VectorXd> values;
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const Eigen::VectorXd& rho = samples[s];
    if (static_cast<std::size_t>(rho.size()) != basis.dims() || !rho.allFinite()) {
      ThrowInputError(kSource, "samples[" + std::to_string(s) + "]",
                      "must have " + std::to_string(basis.dims()) + " finite entries");
    }
    values.push_back(basis.Values(rho));
    if (constant) continue;
    const std::string label = label_of(s);
    const LmiExpression P = combination(values.back());
    problem.AddLmi(lower_name + " at " + label, P - LmiExpression::Constant(lower * I), 0.0, role);
    if (margin) problem.AddLmi("P <= I at " + label, LmiExpression::Constant(I) - P, 0.0, role);
  }
  // The rate vertices' labels, once (a polytope's rate vector has one entry
  // per vertex).
  std::vector<std::string> rate_labels;
  for (const Eigen::VectorXd& v : rate_vertices) rate_labels.push_back(RateLabel(v));
  double largest_a = 0.0;
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const Eigen::VectorXd& rho = samples[s];
    const Eigen::MatrixXd a = A.Evaluate(rho);
    largest_a = std::max(largest_a, a.norm());
    if (!a.allFinite()) ThrowInputError(kSource, "A", "non-finite entry at " + label_of(s));
    const std::string label = label_of(s);
    for (std::size_t r = 0; r < rate_vertices.size(); ++r) {
      const Eigen::VectorXd& v = rate_vertices[r];
      if (static_cast<std::size_t>(v.size()) != basis.dims() || !v.allFinite()) {
        ThrowInputError(kSource, "rate_vertices",
                        "each must have " + std::to_string(basis.dims()) + " finite entries");
      }
      // Weights of the rate term: sum_j v_j d phi_k / d rho_j.
      const Eigen::VectorXd rate = basis.RateDerivatives(rho, v);
      LmiExpression dv(n, n);
      for (std::size_t k = 0; k < basis.size(); ++k) {
        const auto kk = static_cast<Eigen::Index>(k);
        const double w = values[s](kk);
        const LmiExpression X = problem.Var(lmi.P[k]);
        if (w != 0.0) dv += w * (a.transpose() * X + X * a);
        const double diagonal = 2.0 * options.decay_rate * w + rate(kk);
        if (diagonal != 0.0) dv += diagonal * X;
      }
      LmiExpression M = -dv;
      if (margin) M -= problem.Scaled(lmi.t, I);
      const std::string name = "lyapunov at " + label +
                               (rate_vertices.size() > 1 || !v.isZero(0.0) ? ", " + rate_labels[r] : "");
      problem.AddLmi(name, M, margin || check ? 0.0 : 1.0,
                     constant && samples.size() == 1 ? LmiRole::kRequired : role);
    }
  }
  if (margin) {
    // With ||P(rho_s)|| <= 1, t <= 2 ||A_s|| + 2 alpha for a constant P; the
    // cap keeps the problem bounded when a rate term could grow without it
    // and is inactive otherwise.
    AddMarginObjective(problem, lmi.t, 2.0 * largest_a + 2.0 * options.decay_rate + 1.0);
  }
  return lmi;
}

}  // namespace lpv
