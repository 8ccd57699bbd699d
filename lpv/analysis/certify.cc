#include "lpv/analysis/certify.h"

#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "lpv/analysis/frozen_mode_certificate.h"
#include "lpv/analysis/box_polya.h"
#include "lpv/analysis/certify_scaling.h"
#include "lpv/analysis/lyapunov_equation.h"
#include "lpv/analysis/lyapunov_lmi.h"
#include "lpv/analysis/sample_points.h"
#include "lpv/analysis/simplex_lyapunov.h"
#include "lpv/analysis/symmetric_eigen.h"
#include "lpv/core/error.h"

namespace lpv {

namespace {

constexpr const char* kSource = "certify options";

// A candidate P from one round: the margin form first, then the
// feasibility form. Returns false with the report's verdict set when the
// round decides (infeasible or unknown).
struct RoundOutcome {
  bool have_candidate = false;
  std::vector<Eigen::MatrixXd> P;
};

// The frozen-mode certificate (frozen_mode_certificate.h) of `feasibility`
// (the kFeasibility form at these samples), checked like a solver's duals:
// the infeasible verdict and *z when it passes, nullopt otherwise.
std::optional<VerdictReport> CheckFrozenMode(const LmiProblem& feasibility, const MatrixFunction& A,
                                             const LyapunovBasis& basis, const std::vector<Eigen::VectorXd>& samples,
                                             const std::vector<Eigen::VectorXd>& rate_vertices,
                                             const CertifyOptions& options, const std::string& label,
                                             std::vector<Eigen::MatrixXd>* z) {
  std::optional<std::vector<Eigen::MatrixXd>> candidate =
      FrozenModeCertificate(A, basis, samples, rate_vertices, options.decay_rate);
  if (!candidate) return std::nullopt;
  LmiSolution dual;
  dual.solver = label;
  dual.lmi_duals = *candidate;
  VerdictReport check = Verify(feasibility, dual, options.verdict);
  if (check.verdict != Verdict::kInfeasible) return std::nullopt;
  *z = std::move(*candidate);
  return check;
}

RoundOutcome SolveRound(const MatrixFunction& A, const LyapunovBasis& basis,
                        const std::vector<Eigen::VectorXd>& samples, LmiSolver& solver,
                        const CertifyOptions& options, CertifyReport* report,
                        const std::vector<std::string>& sample_labels = {}) {
  RoundOutcome outcome;
  const double n = static_cast<double>(A.rows());
  CheckLmiSize(static_cast<double>(basis.size()) * n * (n + 1) / 2 + 1,
               options.lyapunov.ToString() + " P of " + std::to_string(A.rows()) + " states (" +
                   std::to_string(basis.size()) + " matrix term" + (basis.size() == 1 ? "" : "s") + ")",
               options.max_lmi_scalars);
  LyapunovLmiOptions lmi_options;
  lmi_options.decay_rate = options.decay_rate;
  lmi_options.condition_bound = options.condition_bound;
  lmi_options.parameter_names = report->parameter_names;
  lmi_options.sample_labels = sample_labels;
  const LyapunovLmi margin = BuildLyapunovLmi(A, basis, samples, report->rate_vertices, lmi_options);
  const auto start = std::chrono::steady_clock::now();
  LmiSolveOptions margin_solve = options.solve;
  if (margin_solve.warm_start != nullptr && margin_solve.warm_start->x.size() != margin.problem.num_scalars()) {
    margin_solve.warm_start = nullptr;
  }
  LmiSolution solution = solver.Solve(margin.problem, margin_solve);
  report->margin_solution = std::make_shared<const LmiSolution>(solution);
  ++report->solves;
  report->solver = solution.solver;
  report->solver_status = solution.status;
  report->lmi_margin = std::numeric_limits<double>::quiet_NaN();
  if (solution.x.size() == margin.problem.num_scalars()) {
    const int t = margin.problem.variable(margin.t).offset;
    const double t_star = solution.x(t);
    report->lmi_margin = t_star;
    if (t_star > 0.0) {
      // Verified against what stability needs, P(rho_s) > 0 and M_s,v > 0
      // strictly (the kCheck form), not against the margin form's
      // normalisation I / kappa <= P <= I, which an interior-point solver
      // meets only to its tolerance: a fixed pull inside those bounds
      // destroyed every solution whose t* was below the pull.
      lmi_options.form = LyapunovLmiOptions::Form::kCheck;
      const LyapunovLmi check = BuildLyapunovLmi(A, basis, samples, report->rate_vertices, lmi_options);
      const std::vector<Eigen::MatrixXd> candidate = margin.Matrices(solution.x);
      LmiSolution point;
      point.status = solution.status;
      point.solver = solution.solver;
      point.x = CheckFormPoint(check, candidate);
      report->lmi_verdict = Verify(check.problem, point, options.verdict);
      if (report->lmi_verdict.verdict == Verdict::kFeasible) {
        outcome.have_candidate = true;
        outcome.P = candidate;
      }
    }
  }
  if (!outcome.have_candidate) {
    lmi_options.form = LyapunovLmiOptions::Form::kFeasibility;
    const LyapunovLmi feasibility = BuildLyapunovLmi(A, basis, samples, report->rate_vertices, lmi_options);
    LmiSolveOptions cold = options.solve;
    cold.warm_start = nullptr;
    const LmiSolution second = solver.Solve(feasibility.problem, cold);
    ++report->solves;
    report->solver_status = second.status;
    report->lmi_verdict = Verify(feasibility.problem, second, options.verdict);
    std::vector<Eigen::MatrixXd> certificate = second.lmi_duals;
    if (report->lmi_verdict.verdict == Verdict::kUnknown) {
      // The frozen mode's exact certificate where the solver's duals fall
      // short of the resolution.
      if (auto exact = CheckFrozenMode(feasibility.problem, A, basis, samples, report->rate_vertices, options,
                                       second.solver + " + frozen-mode certificate", &certificate)) {
        report->lmi_verdict = *exact;
      }
    }
    if (report->lmi_verdict.verdict == Verdict::kFeasible) {
      outcome.have_candidate = true;
      outcome.P = feasibility.Matrices(second.x);
    } else if (report->lmi_verdict.verdict == Verdict::kInfeasible) {
      report->verdict = Verdict::kInfeasible;
      report->guarantee = CertificateGuarantee::kNone;
      report->infeasibility_certificate = certificate;
      report->note = "no Lyapunov function of the class with a condition ratio below " +
                     FormatNumber(report->lmi_verdict.certificate.certified_radius) + " exists at the " +
                     std::to_string(samples.size()) + " sample point" + (samples.size() == 1 ? "" : "s");
    } else {
      report->verdict = Verdict::kUnknown;
      report->guarantee = CertificateGuarantee::kNone;
      report->note = "neither form gave a verified answer (" + report->lmi_verdict.summary + ")";
    }
  }
  report->solve_seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

// The vertex-convexity certificate of a constant P: M affine (polytope) or
// multi-affine (box) in the parameters, so lambda_min(M) is smallest at a
// vertex of the set. Sets the report's verdict.
void CertifyAtVertices(const MatrixFunction& A, const std::vector<Eigen::VectorXd>& vertices,
                       const Eigen::MatrixXd& P, double alpha, CertifyReport* report) {
  const VertexCheck check = CheckAtVertices(A, vertices, P, alpha);
  if (check.passed) {
    report->verdict = Verdict::kFeasible;
    report->guarantee = CertificateGuarantee::kWholeSetConvexity;
    report->margin = check.margin;
    report->p_min = check.p_min;
    report->p_max = check.p_max;
  } else {
    report->verdict = Verdict::kUnknown;
    report->guarantee = CertificateGuarantee::kSamplesOnly;
  }
}

void CheckCommon(const CertifyOptions& options) { options.Check(); }

}  // namespace


namespace {

// A constant A whose eigenvalues are all in the open left half-plane (the
// frozen check) is stable; when neither the Lyapunov equation nor the LMIs
// could show it, a certificate that no Lyapunov function of condition ratio
// below the resolution exists means that it is stable only at the
// resolution of double precision (the Lyapunov operator's condition number
// is then about 1 / eps): marginal, not infeasible.
void MarginalIfFrozenStable(bool constant, CertifyReport* report) {
  if (!constant || !report->frozen.stable || report->verdict == Verdict::kFeasible || report->marginal) return;
  report->verdict = Verdict::kUnknown;
  report->marginal = true;
  report->note = "A is constant and its computed eigenvalues are all in the open left half-plane, but neither the "
                 "Lyapunov equation's solution nor the LMIs gave a Lyapunov function that passes the check (" +
                 report->lmi_verdict.summary +
                 "): the Lyapunov operator is too ill-conditioned for double precision (a slow and a fast mode, "
                 "or a mode near the imaginary axis)";
}

// A constant (scaled) A: X solves (A + alpha I)'X + X(A + alpha I) + I = 0,
// P = X / lambda_max(X), verified at the one vertex like any constant P.
// False (report untouched) when A + alpha I is not Hurwitz to working
// precision or the check fails: the LMIs decide then.
bool CertifyConstant(const Eigen::MatrixXd& a, std::size_t dims, const CertifyOptions& options,
                     CertifyReport* report) {
  const Eigen::Index n = a.rows();
  const Eigen::MatrixXd shifted = a + options.decay_rate * Eigen::MatrixXd::Identity(n, n);
  const auto start = std::chrono::steady_clock::now();
  const std::optional<Eigen::MatrixXd> x = SolveLyapunov(shifted, Eigen::MatrixXd::Identity(n, n));
  if (!x) return false;
  const double top = x->cwiseAbs().maxCoeff();
  if (!(top > 0.0) || !std::isfinite(top)) return false;
  const Eigen::MatrixXd P = *x / top;
  const MatrixFunctionPtr A = MakeConstantFunction(a, dims);
  const Eigen::VectorXd point = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dims));
  const VertexCheck check = CheckAtVertices(*A, {point}, P, options.decay_rate);
  if (!check.passed) return false;
  report->verdict = Verdict::kFeasible;
  report->guarantee = CertificateGuarantee::kWholeSetConvexity;
  report->lyapunov_equation = true;
  report->method = "constant P from the Lyapunov equation (A is constant)";
  report->P = {P};
  report->margin = check.margin;
  report->p_min = check.p_min;
  report->p_max = check.p_max;
  report->rounds = 1;
  report->solver = "lyapunov-equation";
  report->solver_status = SolverStatus::kSolved;
  report->lmi_margin = std::numeric_limits<double>::quiet_NaN();
  report->lmi_verdict = VerdictReport{};
  report->lmi_verdict.verdict = Verdict::kFeasible;
  report->lmi_verdict.solver = report->solver;
  report->lmi_verdict.summary = "feasible: the Lyapunov equation's solution is positive definite and so is -(A'P + PA + 2aP)";
  report->solve_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return true;
}

// A constant A + alpha I that is not Hurwitz: the frozen-mode certificate
// of the feasibility form at the one sample, checked without a solve (so
// also for an A too large for the solver: a 60-state A's decay-rate search
// was refused by the size limit above its abscissa). False (report
// untouched) when there is no such mode or the check fails.
bool ProveConstantInfeasible(const MatrixFunction& A, const CertifyOptions& options, CertifyReport* report) {
  const auto start = std::chrono::steady_clock::now();
  LyapunovLmiOptions lmi_options;
  lmi_options.form = LyapunovLmiOptions::Form::kFeasibility;
  lmi_options.decay_rate = options.decay_rate;
  lmi_options.condition_bound = options.condition_bound;
  lmi_options.parameter_names = report->parameter_names;
  const LyapunovLmi feasibility = BuildLyapunovLmi(A, report->basis, report->samples, report->rate_vertices, lmi_options);
  std::vector<Eigen::MatrixXd> z;
  const std::optional<VerdictReport> check = CheckFrozenMode(feasibility.problem, A, report->basis, report->samples,
                                                             report->rate_vertices, options, "frozen-mode certificate", &z);
  if (!check) return false;
  report->lmi_verdict = *check;
  report->verdict = Verdict::kInfeasible;
  report->guarantee = CertificateGuarantee::kNone;
  report->infeasibility_certificate = std::move(z);
  report->rounds = 1;
  report->solver = check->solver;
  report->solver_status = SolverStatus::kNotSet;
  report->lmi_margin = std::numeric_limits<double>::quiet_NaN();
  report->note = "A is constant and A + alpha I has an eigenvalue with real part >= 0: no Lyapunov function with this "
                 "decay rate exists (certificate W = Re(v v*) of that mode, checked; no solve)";
  report->solve_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return true;
}

// True when A takes one value over the box: the same at every point given
// and no slope over the whole box.
bool IsConstantOver(const MatrixFunction& A, const std::vector<Eigen::VectorXd>& points, const ParameterSet& parameters) {
  if (points.empty()) return false;
  const Eigen::MatrixXd first = A.Evaluate(points.front());
  for (const Eigen::VectorXd& rho : points) {
    if (A.Evaluate(rho) != first) return false;
  }
  if (parameters.empty()) return true;
  for (const std::vector<double>& axis : A.Breakpoints()) {
    if (!axis.empty()) return false;
  }
  const CellBound bound = A.Bound(parameters.Min(), parameters.Max());
  for (double slope : bound.slope) {
    if (slope != 0.0) return false;
  }
  return true;
}

// Certify's work on the scaled problem: A and the parameters' rates in
// scaled units, options.decay_rate in units of sigma. The caller finishes
// the report (FinishCertifyReport).
CertifyReport CertifyScaled(const MatrixFunction& A, const ParameterSet& parameters, LmiSolver& solver,
                            const CertifyOptions& options, bool vertex_convexity,
                            const std::vector<std::vector<double>>& axes) {
  const std::size_t d = parameters.size();
  CertifyReport report;
  report.lyapunov = options.lyapunov;
  report.method = options.lyapunov.ToString() + " P";
  report.parameter_names = parameters.Names();
  report.axes = axes;
  report.basis = MakeLyapunovBasis(options.lyapunov, parameters);
  report.rate_vertices = RateVertices(report.basis, parameters);
  Eigen::VectorXd lo(static_cast<Eigen::Index>(d)), hi(static_cast<Eigen::Index>(d));
  for (std::size_t j = 0; j < d; ++j) {
    lo(static_cast<Eigen::Index>(j)) = parameters[j].min();
    hi(static_cast<Eigen::Index>(j)) = parameters[j].max();
  }
  const bool convexity = vertex_convexity && report.basis.size() == 1;
  report.samples = convexity ? BoxCorners(parameters) : ProductPoints(axes);
  // The LMI's size before it is built: one block per sample and rate vertex.
  const double blocks = static_cast<double>(report.samples.size()) * static_cast<double>(report.rate_vertices.size());
  if (blocks > kMaxLmiBlocks) {
    ThrowInputError("certify", "size",
                    "the LMI would have " + FormatNumber(blocks) + " blocks (" + std::to_string(report.samples.size()) +
                        " sample points x " + std::to_string(report.rate_vertices.size()) +
                        " rate vertices; limit " + FormatNumber(kMaxLmiBlocks) +
                        "): give coarser grids, fewer parameters with bounded rates, or the constant class "
                        "(one rate vertex)");
  }
  // After the size check: the frozen analysis visits every node (a 10^6-point
  // grid takes ~40 s), which a refused problem should not wait for.
  report.frozen = AnalyseFrozen(A, axes, report.parameter_names, options.frozen);
  // A frozen point at which A + alpha I is not Hurwitz is a sample too: no
  // P of any class exists there, and a frozen mode proves it exactly
  // (frozen_mode_certificate.h) when the point is one of the LMI's.
  const FrozenPointReport& worst = report.frozen.worst_abscissa;
  if (worst.spectral_abscissa + options.decay_rate >= 0.0 && static_cast<std::size_t>(worst.rho.size()) == d &&
      !NearPoint(report.samples, worst.rho)) {
    report.samples.push_back(worst.rho);
  }
  const bool constant = IsConstantOver(A, report.samples, parameters);
  if (constant) {
    CertifyReport lti = report;
    lti.basis = MakeLyapunovBasis(LyapunovClass::Parse("constant"), parameters);
    lti.rate_vertices = RateVertices(lti.basis, parameters);
    lti.samples = {report.samples.front()};
    if (CertifyConstant(A.Evaluate(report.samples.front()), d, options, &lti)) return lti;
    if (ProveConstantInfeasible(A, options, &lti)) return lti;
  }

  for (report.rounds = 1; report.rounds <= options.max_rounds; ++report.rounds) {
    const RoundOutcome round = SolveRound(A, report.basis, report.samples, solver, options, &report);
    if (!round.have_candidate) {
      MarginalIfFrozenStable(constant, &report);
      return report;
    }
    report.P = round.P;
    if (convexity) {
      CertifyAtVertices(A, report.samples, report.P[0], options.decay_rate, &report);
      return report;
    }
    report.whole_set = CheckWholeSet(A, report.basis, report.P, report.rate_vertices,
                                     options.decay_rate, lo, hi, axes, options.whole_set);
    if (report.whole_set.outcome == WholeSetCheck::Outcome::kCertified) {
      report.verdict = Verdict::kFeasible;
      report.guarantee = CertificateGuarantee::kWholeSetRefinement;
      report.margin = report.whole_set.margin;
      report.p_min = report.whole_set.p_min;
      report.p_max = report.whole_set.p_max;
      return report;
    }
    report.verdict = Verdict::kUnknown;
    report.guarantee = CertificateGuarantee::kSamplesOnly;
    report.note = "the P found at the samples fails between them (" + report.whole_set.summary + ")";
    if (report.whole_set.outcome == WholeSetCheck::Outcome::kInconclusive) break;
    bool added = false;
    for (const Eigen::VectorXd& point : report.whole_set.violation_points) {
      if (!NearPoint(report.samples, point)) {
        report.samples.push_back(point);
        added = true;
      }
    }
    if (!added) break;
  }
  report.rounds = std::min(report.rounds, options.max_rounds);
  return report;
}

// A constant P for a polytope: A(alpha) = sum_i alpha_i A_i, the vertices as
// samples (a constant P that works there works everywhere), A given by its
// scaled vertices.
CertifyReport CertifyPolytopeConstant(const std::vector<Eigen::MatrixXd>& vertices, LmiSolver& solver,
                                      const CertifyOptions& options) {
  const std::size_t nv = vertices.size();
  const auto dims = static_cast<Eigen::Index>(nv);
  const MatrixFunctionPtr A = WeightedSum(vertices);
  CertifyReport report;
  report.lyapunov = options.lyapunov;
  report.method = "constant P";
  report.frozen = AnalyseFrozenPolytope(vertices, options.frozen);
  report.basis = HomogeneousBasis(nv, 0);
  report.rate_vertices = {Eigen::VectorXd::Zero(dims)};
  std::vector<std::string> labels;
  labels.reserve(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    report.parameter_names.push_back("alpha" + std::to_string(i + 1));
    labels.push_back("vertex " + std::to_string(i + 1));
  }
  report.samples = SimplexVertices(nv);
  report.rounds = 1;
  bool constant = true;
  for (const Eigen::MatrixXd& v : vertices) constant = constant && v == vertices.front();
  if (constant) {
    CertifyReport lti = report;
    lti.samples = {report.samples.front()};
    if (CertifyConstant(vertices.front(), nv, options, &lti)) {
      lti.P = {lti.P.front()};
      return lti;
    }
  }
  const RoundOutcome round = SolveRound(*A, report.basis, report.samples, solver, options, &report, labels);
  if (round.have_candidate) {
    report.P = round.P;
    CertifyAtVertices(*A, report.samples, report.P[0], options.decay_rate, &report);
  }
  MarginalIfFrozenStable(constant, &report);
  return report;
}

}  // namespace

namespace {

CertifyReport CertifyOneClass(const MatrixFunction& A, const ParameterSet& parameters, LmiSolver& solver,
                              const CertifyOptions& options, bool vertex_convexity) {
  CheckCommon(options);
  const std::size_t d = parameters.size();
  if (A.dims() != d) {
    ThrowInputError("certify", "A",
                    "is a function of " + std::to_string(A.dims()) + " parameters, the set has " +
                        std::to_string(d));
  }
  if (A.rows() != A.cols() || A.rows() < 1) ThrowInputError("certify", "A", "must be square and non-empty");
  const std::vector<std::vector<double>> axes = SampleAxes(parameters, A.Breakpoints(), options.min_axis_samples);
  std::vector<Eigen::VectorXd> points = ProductPoints(axes);
  for (const Eigen::VectorXd& corner : BoxCorners(parameters)) points.push_back(corner);
  // The scale-free form (problem_scaling.h): the states balanced when every
  // part of A can be rescaled exactly, the time scale always.
  ProblemScaling scaling = FunctionScaling(A, points);
  const Eigen::VectorXd d_state = scaling.StateScale(A.rows());
  MatrixFunctionPtr scaled = RescaledFunction(A, d_state.cwiseInverse() / scaling.time_scale, d_state);
  if (!scaled) {
    scaling = FunctionScaling(A, points, false);
    scaled = Scaled(1.0 / scaling.time_scale, Borrowed(A));
  }
  CertifyReport report = CertifyScaled(*scaled, ScaleRates(parameters, scaling.time_scale), solver,
                                       ScaledCertifyOptions(options, scaling), vertex_convexity, axes);
  FinishCertifyReport(scaling, options, &report);
  return report;
}

CertifyReport CertifyModelOneClass(const LpvModel& model, LmiSolver& solver, const CertifyOptions& options) {
  CheckCommon(options);
  const ParameterMatrix& a = model.a();
  if (model.scheduling() == LpvModel::Scheduling::kSimplex) {
    if (options.box_conditions == CertifyOptions::BoxConditions::kPolya) {
      ThrowInputError(kSource, "box_conditions", "the box Polya conditions are for parameter boxes; a polytope takes "
                                                 "its own Polya conditions (affine or poly:G with a Polya order)");
    }
    // Weights that move arbitrarily fast: P constant in them, whatever the
    // class (as a box parameter with an unbounded rate is treated).
    const bool weights_fixed_p = !model.simplex_rate().bounded();
    if (options.lyapunov.kind != LyapunovClass::Kind::kConstant && !weights_fixed_p) {
      return CertifyPolytope(model, solver, options);
    }
    const ProblemScaling scaling = ComputeProblemScaling(a.matrices());
    std::vector<Eigen::MatrixXd> vertices;
    vertices.reserve(a.matrices().size());
    for (const Eigen::MatrixXd& v : a.matrices()) vertices.push_back(scaling.ScaleState(v));
    CertifyReport report = CertifyPolytopeConstant(vertices, solver, ScaledCertifyOptions(options, scaling));
    if (options.lyapunov.kind != LyapunovClass::Kind::kConstant) {
      report.method += " (constant in the weights: their rates are unbounded, as a box parameter's would be)";
    }
    FinishCertifyReport(scaling, options, &report);
    return report;
  }
  if (options.box_conditions == CertifyOptions::BoxConditions::kPolya) return CertifyBoxPolya(model, solver, options);
  const MatrixFunctionPtr A = MakeFunction(a, model.parameters().size());
  return CertifyOneClass(*A, model.parameters(), solver, options, IsMultiAffine(a));
}

}  // namespace

std::optional<LyapunovClass> PoorerClass(const LyapunovClass& c) {
  switch (c.kind) {
    case LyapunovClass::Kind::kConstant:
      return std::nullopt;
    case LyapunovClass::Kind::kAffine:
    case LyapunovClass::Kind::kBasis:
      return LyapunovClass::Parse("constant");
    case LyapunovClass::Kind::kPolynomial:
      if (c.degree <= 1) return LyapunovClass::Parse("constant");
      if (c.degree == 2) return LyapunovClass::Parse("affine");
      return LyapunovClass::Parse("poly:" + std::to_string(c.degree - 1));
  }
  return std::nullopt;
}

CertifyReport CertifyNested(const std::function<CertifyReport(const CertifyOptions&)>& certify,
                            const CertifyOptions& options) {
  CertifyReport report = certify(options);
  const std::optional<LyapunovClass> poorer = options.nested_classes ? PoorerClass(options.lyapunov) : std::nullopt;
  if (!poorer) return report;
  CertifyOptions base_options = options;
  base_options.lyapunov = *poorer;
  base_options.solve.warm_start = nullptr;
  CertifyReport base = CertifyNested(certify, base_options);
  const bool better = base.verdict == Verdict::kFeasible &&
                      (report.verdict != Verdict::kFeasible || base.certified_decay_rate > report.certified_decay_rate);
  if (!better) {
    report.solves += base.solves;
    report.solve_seconds += base.solve_seconds;
    RewriteCertifySummary(options, &report);
    return report;
  }
  // The poorer class's certificate is one of this class too (its P with the
  // other terms 0): reported as the class's, with its own basis.
  base.solves += report.solves;
  base.solve_seconds += report.solve_seconds;
  base.lyapunov = options.lyapunov;
  base.method += " (nested in " + options.lyapunov.ToString() + ": it certifies " +
                 (report.verdict == Verdict::kFeasible
                      ? "a higher decay rate than the " + options.lyapunov.ToString() + " P found, " +
                            FormatNumber(report.certified_decay_rate) + " 1/s"
                      : std::string("where the ") + options.lyapunov.ToString() + " P found does not") +
                 ")";
  RewriteCertifySummary(options, &base);
  return base;
}

CertifyReport Certify(const MatrixFunction& A, const ParameterSet& parameters, LmiSolver& solver,
                      const CertifyOptions& options, bool vertex_convexity) {
  return CertifyNested(
      [&](const CertifyOptions& o) { return CertifyOneClass(A, parameters, solver, o, vertex_convexity); }, options);
}

CertifyReport CertifyModel(const LpvModel& model, LmiSolver& solver, const CertifyOptions& options) {
  return CertifyNested([&](const CertifyOptions& o) { return CertifyModelOneClass(model, solver, o); }, options);
}

VertexCheck CheckAtVertices(const MatrixFunction& A, const std::vector<Eigen::VectorXd>& vertices,
                            const Eigen::MatrixXd& P, double decay) {
  const DefinitenessBound p = PositiveDefiniteBound(P);
  VertexCheck check;
  check.passed = p.positive;
  check.margin = std::numeric_limits<double>::infinity();
  check.p_min = p.lower;
  check.p_max = p.largest;
  const Eigen::Index n = P.rows();
  // Forming -(A'P + PA + 2 decay P): each entry is a sum of 2n + 1 products
  // (plus the symmetrisation), within gamma_(2n+3) of the same sum of
  // magnitudes (Higham, Lemma 3.3).
  const double gamma = RoundingGamma(static_cast<int>(2 * n + 3));
  const Eigen::MatrixXd abs_p = P.cwiseAbs();
  for (const Eigen::VectorXd& rho : vertices) {
    const Eigen::MatrixXd a = A.Evaluate(rho);
    const Eigen::MatrixXd abs_a = a.cwiseAbs();
    const Eigen::MatrixXd error = gamma * (abs_a.transpose() * abs_p + abs_p * abs_a + 2.0 * std::abs(decay) * abs_p);
    const DefinitenessBound m = PositiveDefiniteBound(-(a.transpose() * P + P * a + 2.0 * decay * P), error);
    check.passed = check.passed && m.positive;
    check.margin = std::min(check.margin, m.lower);
  }
  return check;
}

bool IsMultiAffine(const ParameterMatrix& a) {
  if (a.form() == ParameterMatrix::Form::kConstant) return true;
  if (a.form() != ParameterMatrix::Form::kPolynomial) return false;
  for (const PolynomialTerm& term : a.terms()) {
    for (int e : term.exponents) {
      if (e > 1) return false;
    }
  }
  return true;
}

}  // namespace lpv
