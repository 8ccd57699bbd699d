#include "lpv/synthesis/polytopic_synthesis.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include "lpv/analysis/frozen_analysis.h"
#include "lpv/analysis/lyapunov_lmi.h"
#include "lpv/analysis/simplex_lyapunov.h"
#include "lpv/analysis/simplex_polynomial.h"
#include "lpv/analysis/symmetric_eigen.h"
#include "lpv/core/error.h"

namespace lpv {

namespace {

constexpr const char* kSource = "polytopic synthesis";

// (sum alpha)^d sum_ij alpha_i alpha_j term(i, j) over N weights.
template <typename T, typename F>
SimplexPoly<T> QuadraticCondition(std::size_t N, int polya, F term) {
  SimplexPoly<T> p;
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t j = 0; j < N; ++j) {
      SimplexExponent e(N, 0);
      ++e[i];
      ++e[j];
      AddTerm(&p, e, term(i, j));
    }
  }
  return TimesSumPower(p, N, polya);
}

struct PolytopeLmi {
  LmiProblem problem;
  VariableId Y;
  std::vector<VariableId> W;
  VariableId t;  // kMargin only
};

enum class Form { kMargin, kFeasibility, kVertices };

// kMargin: max t, I <= Y <= kappa I, effort at the vertices, coefficients
// <= -t I. kFeasibility: Y >= I, coefficients <= -I. kVertices: Y >= I,
// N_ii <= -I (necessary for the class).
PolytopeLmi BuildPolytopeLmi(const std::vector<Eigen::MatrixXd>& A, const std::vector<Eigen::MatrixXd>& B,
                             const SynthesisOptions& options, int polya, Form form) {
  const std::size_t N = A.size();
  const Eigen::Index n = A[0].rows(), m = B[0].cols();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  PolytopeLmi lmi;
  LmiProblem& problem = lmi.problem;
  lmi.Y = problem.AddSymmetric("Y", static_cast<int>(n));
  for (std::size_t i = 0; i < N; ++i) {
    lmi.W.push_back(problem.AddFull("W" + std::to_string(i + 1), static_cast<int>(m), static_cast<int>(n)));
  }
  const bool margin = form == Form::kMargin;
  if (margin) lmi.t = problem.AddScalar("t");
  const LmiExpression Y = problem.Var(lmi.Y);
  problem.AddLmi("Y >= I", Y - LmiExpression::Constant(I));
  if (margin) {
    problem.AddLmi("Y <= kappa I", LmiExpression::Constant(options.condition_bound * I) - Y);
    for (std::size_t i = 0; i < N; ++i) {
      const LmiExpression W = problem.Var(lmi.W[i]);
      const double mu = options.effort_bound;
      problem.AddLmi("effort at vertex " + std::to_string(i + 1),
                     LmiExpression::Block({{LmiExpression::Constant(mu * mu * Eigen::MatrixXd::Identity(m, m)), W},
                                           {W.Transposed(), Y}}));
    }
  }
  auto term = [&](std::size_t i, std::size_t j) {
    const LmiExpression BW = B[i] * problem.Var(lmi.W[j]);
    return LmiExpression(A[i] * Y + Y * A[i].transpose() - BW - BW.Transposed() + (2.0 * options.decay_rate) * Y);
  };
  auto add = [&](const std::string& name, const LmiExpression& coefficient) {
    LmiExpression F = -coefficient;
    if (margin) F -= problem.Scaled(lmi.t, I);
    problem.AddLmi(name, F, margin ? 0.0 : 1.0);
  };
  if (form == Form::kVertices) {
    for (std::size_t i = 0; i < N; ++i) add("vertex " + std::to_string(i + 1), term(i, i));
  } else {
    for (const auto& [e, coefficient] : QuadraticCondition<LmiExpression>(N, polya, term)) {
      std::string label;
      for (int k : e) label += (label.empty() ? "" : ",") + std::to_string(k);
      add("coefficient (" + label + ")", (1.0 / Multinomial(e)) * coefficient);
    }
  }
  if (margin) {
    double largest = 0.0;
    for (const Eigen::MatrixXd& a : A) largest = std::max(largest, a.norm());
    AddMarginObjective(problem, lmi.t, 2.0 * largest + 2.0 * options.decay_rate + 1.0);
  }
  return lmi;
}

// The simplex lattice {alpha = k / R : sum k = R}.
std::vector<Eigen::VectorXd> SimplexLattice(std::size_t N, int R) {
  std::vector<Eigen::VectorXd> out;
  std::vector<int> k(N, 0);
  std::function<void(std::size_t, int)> fill = [&](std::size_t i, int left) {
    if (i + 1 == N) {
      k[i] = left;
      Eigen::VectorXd alpha(static_cast<Eigen::Index>(N));
      for (std::size_t j = 0; j < N; ++j) alpha(static_cast<Eigen::Index>(j)) = static_cast<double>(k[j]) / R;
      out.push_back(alpha);
      return;
    }
    for (int v = 0; v <= left; ++v) {
      k[i] = v;
      fill(i + 1, left - v);
    }
  };
  fill(0, R);
  return out;
}

Eigen::MatrixXd Weighted(const std::vector<Eigen::MatrixXd>& M, const Eigen::VectorXd& alpha) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(M[0].rows(), M[0].cols());
  for (std::size_t i = 0; i < M.size(); ++i) out += alpha(static_cast<Eigen::Index>(i)) * M[i];
  return out;
}

}  // namespace

SynthesisReport SynthesizePolytope(const LpvModel& model, LmiSolver& solver, const SynthesisOptions& options) {
  options.Check();
  const std::string source = "LPV model '" + model.name() + "'";
  if (model.scheduling() != LpvModel::Scheduling::kSimplex) ThrowInputError(source, "A", "not a polytopic model");
  if (!model.has_bu()) ThrowInputError(source, "Bu", "synthesis needs the control input matrix Bu");
  if (options.lyapunov.kind != LyapunovClass::Kind::kConstant) {
    ThrowInputError(kSource, "lyapunov",
                    "on a polytope the synthesis uses a constant Y (quadratic stability, any rate of the weights); a "
                    "parameter-dependent Y(alpha) is not implemented",
                    options.lyapunov.ToString());
  }
  if (options.region.active() || options.l2 || options.tracked_output.size() > 0) {
    ThrowInputError(kSource, options.l2 ? "l2" : options.region.active() ? "region" : "tracked_output",
                    "pole regions, L2 designs and reference feedforward are not implemented on polytopes");
  }
  if (options.polya_order < 0 || options.polya_order > 8) {
    ThrowInputError(kSource, "polya_order", "must be in 0..8", std::to_string(options.polya_order));
  }
  const std::size_t N = model.n_vertices();
  std::vector<Eigen::MatrixXd> A, B;
  SynthesisReport report;
  for (std::size_t i = 0; i < N; ++i) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(N));
    e(static_cast<Eigen::Index>(i)) = 1.0;
    A.push_back(model.a().EvaluateWeights(e));
    B.push_back(model.bu().EvaluateWeights(e));
    report.nodes.push_back(e);
  }
  const bool constant_b = model.bu().form() != ParameterMatrix::Form::kPolytopic;
  // The coefficient count C(N + 1 + d, N - 1) of the relaxation.
  double coefficients = 1.0;
  for (std::size_t k = 1; k < N; ++k) coefficients = coefficients * static_cast<double>(2 + options.polya_order + k) / k;
  if (!constant_b && coefficients > 20000.0) {
    ThrowInputError(kSource, "polya_order",
                    "the relaxation would have " + FormatNumber(coefficients) + " coefficient LMIs (at most 20000)",
                    std::to_string(options.polya_order));
  }
  // With a constant Bu the condition is affine in alpha: order 0 is exact.
  const int polya = constant_b ? 0 : options.polya_order;
  report.basis = HomogeneousBasis(N, 0);

  // The design.
  PolytopeLmi lmi = BuildPolytopeLmi(A, B, options, polya, Form::kMargin);
  LmiSolution solution = solver.Solve(lmi.problem, options.solve);
  ++report.solves;
  report.solver = solution.solver;
  const bool solved = solution.x.size() == lmi.problem.num_scalars();
  const double t_star = solved ? solution.x(lmi.problem.variable(lmi.t).offset) : std::nan("");
  const PolytopeLmi* design = &lmi;
  LmiSolution chosen = solution;
  if (solved && t_star > 0.0) {
    chosen.x(lmi.problem.variable(lmi.t).offset) = 0.5 * t_star;
    report.lmi_verdict = Verify(lmi.problem, chosen, options.verdict);
    report.margin = t_star;
  }
  PolytopeLmi feasibility;
  if (report.lmi_verdict.verdict == Verdict::kFeasible) {
    report.effort_bound_met = true;
  } else {
    feasibility = BuildPolytopeLmi(A, B, options, polya, Form::kFeasibility);
    chosen = solver.Solve(feasibility.problem, options.solve);
    ++report.solves;
    report.lmi_verdict = Verify(feasibility.problem, chosen, options.verdict);
    report.margin = 0.0;
    design = &feasibility;
    if (report.lmi_verdict.verdict != Verdict::kFeasible) {
      // The vertex conditions are necessary for the class: their
      // infeasibility proves that no constant-Y design exists.
      const PolytopeLmi vertices = BuildPolytopeLmi(A, B, options, polya, Form::kVertices);
      const LmiSolution s = solver.Solve(vertices.problem, options.solve);
      ++report.solves;
      const VerdictReport v = Verify(vertices.problem, s, options.verdict);
      std::ostringstream out;
      if (v.verdict == Verdict::kInfeasible) {
        report.verdict = Verdict::kInfeasible;
        report.lmi_verdict = v;
        out << "infeasible: no constant-Y state feedback stabilises the vertices (" << v.summary << ")";
      } else {
        report.verdict = Verdict::kUnknown;
        out << "unknown: the Polya relaxation of order " << polya << " was not satisfied ("
            << report.lmi_verdict.summary << "); the vertex conditions alone are "
            << VerdictName(v.verdict) << "; a higher --polya may succeed";
      }
      report.summary = out.str();
      return report;
    }
  }
  const Eigen::MatrixXd Y = design->problem.VariableValue(design->Y, chosen.x);
  report.Y = {Y};
  for (VariableId w : design->W) report.W.push_back(design->problem.VariableValue(w, chosen.x));
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Y);
  for (const Eigen::MatrixXd& W : report.W) report.K.push_back(lu.solve(W.transpose()).transpose());  // W Y^-1
  const Eigen::MatrixXd P = Y.inverse();

  // Independent check 1: the Polya coefficients in P coordinates.
  const double decay = options.decay_rate;
  auto p_term = [&](std::size_t i, std::size_t j) {
    const Eigen::MatrixXd Acl = A[i] - B[i] * report.K[j];
    return Eigen::MatrixXd(Acl.transpose() * P + P * Acl + 2.0 * decay * P);
  };
  CertifyReport& c = report.closed_loop;
  c.lyapunov = options.lyapunov;
  c.basis = report.basis;
  c.P = {P};
  c.margin = std::numeric_limits<double>::infinity();
  bool coefficients_pass = true;
  for (const auto& [e, coefficient] : QuadraticCondition<Eigen::MatrixXd>(N, polya, p_term)) {
    const SmallestEigenvalue s = SmallestSymmetricEigenvalue(-coefficient / Multinomial(e));
    coefficients_pass = coefficients_pass && s.value > s.allowance;
    c.margin = std::min(c.margin, s.value - s.allowance);
  }
  const SmallestEigenvalue p_eig = SmallestSymmetricEigenvalue(P);
  c.p_min = p_eig.value;
  c.p_max = p_eig.largest;
  coefficients_pass = coefficients_pass && p_eig.value > p_eig.allowance;

  // Independent check 2: the frozen loops on a simplex lattice (at most
  // ~2000 points) with the Lyapunov inequality of P = Y^-1.
  int R = 1;
  while (R < 64 && SimplexLattice(N, R + 1).size() <= 2000) ++R;
  report.dense.worst_abscissa = -std::numeric_limits<double>::infinity();
  report.dense.worst_margin = std::numeric_limits<double>::infinity();
  for (const Eigen::VectorXd& alpha : SimplexLattice(N, R)) {
    const Eigen::MatrixXd Acl = Weighted(A, alpha) - Weighted(B, alpha) * Weighted(report.K, alpha);
    ++report.dense.points;
    const double abscissa = Eigen::EigenSolver<Eigen::MatrixXd>(Acl, false).eigenvalues().real().maxCoeff();
    if (abscissa > report.dense.worst_abscissa) {
      report.dense.worst_abscissa = abscissa;
      report.dense.worst_point = alpha;
    }
    for (const Mode& mode : Modes(Acl)) {
      report.dense.worst_damping = std::min(report.dense.worst_damping, mode.damping);
      report.dense.largest_frequency = std::max(report.dense.largest_frequency, mode.natural_frequency);
    }
    const double margin = SmallestSymmetricEigenvalue(-(Acl.transpose() * P + P * Acl + 2.0 * decay * P)).value;
    report.dense.worst_margin = std::min(report.dense.worst_margin, margin);
  }
  report.dense.passed = report.dense.worst_abscissa < -decay + 1e-12 && report.dense.worst_margin > 0.0;

  // Independent check 3 (constant Bu): the closed-loop polytope certified
  // by a new LMI of its own.
  std::ostringstream cert;
  if (constant_b) {
    LpvModelData data;
    data.name = model.name() + " (closed loop)";
    std::vector<Eigen::MatrixXd> vertices;
    for (std::size_t i = 0; i < N; ++i) vertices.push_back(A[i] - B[i] * report.K[i]);
    data.a = ParameterMatrix::Polytopic(vertices);
    CertifyOptions certify = options.certify;
    certify.lyapunov = options.lyapunov;
    certify.decay_rate = decay;
    const CertifyReport closed = CertifyPolytope(LpvModel(std::move(data), kSource), solver, certify);
    report.solves += closed.solves;
    c = closed;
    c.verdict = coefficients_pass && closed.verdict == Verdict::kFeasible ? Verdict::kFeasible : Verdict::kUnknown;
    cert << "closed-loop polytope certified by its own LMI: " << closed.summary;
  } else {
    c.verdict = coefficients_pass ? Verdict::kFeasible : Verdict::kUnknown;
    c.guarantee = coefficients_pass ? CertificateGuarantee::kWholeSetPolya : CertificateGuarantee::kNone;
    if (!coefficients_pass) c.margin = 0.0;
    if (coefficients_pass) c.certified_decay_rate = decay + c.margin / (2.0 * c.p_max);
    cert << VerdictName(c.verdict) << " (constant P = Y^-1, Polya order " << polya
         << " coefficients recomputed from the K_i: margin " << FormatNumber(c.margin) << ", certified decay rate "
         << FormatNumber(c.certified_decay_rate) << " 1/s)";
  }
  c.summary = cert.str();
  report.verdict = c.verdict == Verdict::kFeasible && report.dense.passed ? Verdict::kFeasible : Verdict::kUnknown;

  double largest_gain = 0.0;
  for (const Eigen::MatrixXd& K : report.K) {
    largest_gain = std::max(largest_gain, Eigen::JacobiSVD<Eigen::MatrixXd>(K).singularValues()(0));
  }
  std::ostringstream out;
  out << VerdictName(report.verdict) << ": K at " << N << " vertices (constant Y, W(alpha) = sum alpha_i W_i, "
      << (constant_b ? std::string("constant Bu: order 0 is exact, --polya not used")
                     : "Polya order " + std::to_string(polya)) << "; "
      << (report.effort_bound_met ? "LMI margin " + FormatNumber(report.margin) + " with ||K_i|| <= " +
                                        FormatNumber(options.effort_bound)
                                  : std::string("feasibility-form design without effort bound"))
      << ", largest ||K_i|| " << FormatNumber(largest_gain) << "); coefficients in P = Y^-1 "
      << (coefficients_pass ? "passed" : "FAILED") << "; frozen check on " << report.dense.points
      << " simplex points: " << (report.dense.passed ? "passed" : "FAILED") << " (worst abscissa "
      << FormatNumber(report.dense.worst_abscissa) << " 1/s); " << c.summary;
  report.summary = out.str();
  return report;
}

}  // namespace lpv
