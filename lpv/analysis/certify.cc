#include "lpv/analysis/certify.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "lpv/analysis/box_polya.h"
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

RoundOutcome SolveRound(const MatrixFunction& A, const LyapunovBasis& basis,
                        const std::vector<Eigen::VectorXd>& samples, LmiSolver& solver,
                        const CertifyOptions& options, CertifyReport* report) {
  RoundOutcome outcome;
  LyapunovLmiOptions lmi_options;
  lmi_options.decay_rate = options.decay_rate;
  lmi_options.condition_bound = options.condition_bound;
  lmi_options.parameter_names = report->parameter_names;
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
      // Verified at the samples with half the margin (strictly inside),
      // pulled inside P's bounds first: CSDP returns P <= I violated by
      // ~1e-8, and without the pull its margin form always failed and fell
      // back to the feasibility form, whose margin no other backend reports.
      LmiSolution halved = solution;
      PullInsideUnitBounds(margin.problem, {margin.P.front()}, {margin.P.begin() + 1, margin.P.end()},
                           options.condition_bound, &halved.x);
      halved.x(t) = 0.5 * t_star;
      report->lmi_verdict = Verify(margin.problem, halved, options.verdict);
      if (report->lmi_verdict.verdict == Verdict::kFeasible) {
        outcome.have_candidate = true;
        outcome.P = margin.Matrices(halved.x);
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
    if (report->lmi_verdict.verdict == Verdict::kFeasible) {
      outcome.have_candidate = true;
      outcome.P = feasibility.Matrices(second.x);
    } else if (report->lmi_verdict.verdict == Verdict::kInfeasible) {
      report->verdict = Verdict::kInfeasible;
      report->guarantee = CertificateGuarantee::kNone;
    } else {
      report->verdict = Verdict::kUnknown;
      report->guarantee = CertificateGuarantee::kNone;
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

void Finish(CertifyReport* report, double alpha) {
  if (report->verdict == Verdict::kFeasible) {
    report->certified_decay_rate = alpha + report->margin / (2.0 * report->p_max);
  } else {
    report->margin = 0.0;
    report->certified_decay_rate = 0.0;
  }
  std::ostringstream s;
  s << VerdictName(report->verdict) << " (" << report->lyapunov.ToString() << " P, "
    << CertificateGuaranteeName(report->guarantee) << ")";
  if (report->verdict == Verdict::kFeasible) {
    s << ": margin " << FormatNumber(report->margin) << ", certified decay rate "
      << FormatNumber(report->certified_decay_rate) << " 1/s";
  } else if (report->verdict == Verdict::kInfeasible) {
    s << ": " << report->lmi_verdict.summary;
  }
  s << "; frozen " << (report->frozen.stable ? "stable" : "unstable") << " at "
    << report->frozen.points << " points; " << report->rounds << " round"
    << (report->rounds == 1 ? "" : "s") << ", " << report->solves << " solve"
    << (report->solves == 1 ? "" : "s");
  report->summary = s.str();
}

void CheckCommon(const CertifyOptions& options) { options.Check(); }

}  // namespace

void CertifyOptions::Check() const {
  if (!(decay_rate >= 0.0) || !std::isfinite(decay_rate)) {
    ThrowInputError(kSource, "decay_rate", "must be finite and >= 0 [1/s]", FormatNumber(decay_rate));
  }
  if (!(condition_bound > 1.0) || !std::isfinite(condition_bound)) {
    ThrowInputError(kSource, "condition_bound", "must be finite and > 1", FormatNumber(condition_bound));
  }
  if (min_axis_samples < 2) {
    ThrowInputError(kSource, "min_axis_samples", "must be >= 2", std::to_string(min_axis_samples));
  }
  if (max_rounds < 1) ThrowInputError(kSource, "max_rounds", "must be >= 1", std::to_string(max_rounds));
  if (polya_order < 0 || polya_order > 12) {
    ThrowInputError(kSource, "polya_order", "must be an integer in 0..12", std::to_string(polya_order));
  }
  if (whole_set.max_cells < 1 || whole_set.max_violations < 1 ||
      !(whole_set.margin_fraction >= 0.0 && whole_set.margin_fraction < 1.0)) {
    ThrowInputError(kSource, "whole_set", "max_cells and max_violations must be >= 1, margin_fraction in [0, 1)");
  }
  if (frozen.subdivisions < 1 || frozen.max_points < 1) {
    ThrowInputError(kSource, "frozen", "subdivisions and max_points must be >= 1");
  }
  CheckSolveOptions(solve, kSource);
}

const char* CertificateGuaranteeName(CertificateGuarantee g) {
  switch (g) {
    case CertificateGuarantee::kWholeSetRefinement:
      return "whole-set (cell refinement)";
    case CertificateGuarantee::kWholeSetConvexity:
      return "whole-set (vertex convexity)";
    case CertificateGuarantee::kWholeSetPolya:
      return "whole-set (Polya coefficients)";
    case CertificateGuarantee::kWholeSetBoxPolya:
      return "whole-set (Bernstein coefficients on the box)";
    case CertificateGuarantee::kSamplesOnly:
      return "sample points only";
    case CertificateGuarantee::kNone:
      return "none";
  }
  return "none";
}

CertifyReport Certify(const MatrixFunction& A, const ParameterSet& parameters, LmiSolver& solver,
                      const CertifyOptions& options, bool vertex_convexity) {
  CheckCommon(options);
  const std::size_t d = parameters.size();
  if (A.dims() != d) {
    ThrowInputError("certify", "A",
                    "is a function of " + std::to_string(A.dims()) + " parameters, the set has " +
                        std::to_string(d));
  }
  if (A.rows() != A.cols() || A.rows() < 1) ThrowInputError("certify", "A", "must be square and non-empty");
  CertifyReport report;
  report.lyapunov = options.lyapunov;
  report.parameter_names = parameters.Names();
  const std::vector<std::vector<double>> axes = SampleAxes(parameters, A.Breakpoints(), options.min_axis_samples);
  report.axes = axes;
  report.frozen = AnalyseFrozen(A, axes, report.parameter_names, options.frozen);
  report.basis = MakeLyapunovBasis(options.lyapunov, parameters);
  report.rate_vertices = RateVertices(report.basis, parameters);
  Eigen::VectorXd lo(static_cast<Eigen::Index>(d)), hi(static_cast<Eigen::Index>(d));
  for (std::size_t j = 0; j < d; ++j) {
    lo(static_cast<Eigen::Index>(j)) = parameters[j].min();
    hi(static_cast<Eigen::Index>(j)) = parameters[j].max();
  }
  const bool convexity = vertex_convexity && report.basis.size() == 1;
  if (convexity) {
    report.samples = BoxCorners(parameters);
  } else {
    report.samples = ProductPoints(axes);
  }

  for (report.rounds = 1; report.rounds <= options.max_rounds; ++report.rounds) {
    const RoundOutcome round = SolveRound(A, report.basis, report.samples, solver, options, &report);
    if (!round.have_candidate) {
      Finish(&report, options.decay_rate);
      return report;
    }
    report.P = round.P;
    if (convexity) {
      CertifyAtVertices(A, report.samples, report.P[0], options.decay_rate, &report);
      Finish(&report, options.decay_rate);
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
      Finish(&report, options.decay_rate);
      return report;
    }
    report.verdict = Verdict::kUnknown;
    report.guarantee = CertificateGuarantee::kSamplesOnly;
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
  Finish(&report, options.decay_rate);
  return report;
}

CertifyReport CertifyModel(const LpvModel& model, LmiSolver& solver, const CertifyOptions& options) {
  CheckCommon(options);
  const ParameterMatrix& a = model.a();
  if (model.scheduling() == LpvModel::Scheduling::kSimplex) {
    if (options.box_conditions == CertifyOptions::BoxConditions::kPolya) {
      ThrowInputError(kSource, "box_conditions", "the box Polya conditions are for parameter boxes; a polytope takes "
                                                 "its own Polya conditions (affine or poly:G with a Polya order)");
    }
    if (options.lyapunov.kind != LyapunovClass::Kind::kConstant) return CertifyPolytope(model, solver, options);
    // A(alpha) = sum_i alpha_i A_i as a linear function of the weights, the
    // vertices as samples: a constant P that works there works everywhere.
    const std::size_t nv = model.n_vertices();
    const auto dims = static_cast<Eigen::Index>(nv);
    const MatrixFunctionPtr A = WeightFunction(a, nv);
    CertifyReport report;
    report.lyapunov = options.lyapunov;
    report.frozen = AnalyseFrozenPolytope(a.matrices(), options.frozen);
    report.basis = HomogeneousBasis(nv, 0);
    report.rate_vertices = {Eigen::VectorXd::Zero(dims)};
    for (std::size_t i = 0; i < nv; ++i) report.parameter_names.push_back("alpha" + std::to_string(i + 1));
    report.samples = SimplexVertices(nv);
    report.rounds = 1;
    const RoundOutcome round = SolveRound(*A, report.basis, report.samples, solver, options, &report);
    if (round.have_candidate) {
      report.P = round.P;
      CertifyAtVertices(*A, report.samples, report.P[0], options.decay_rate, &report);
    }
    Finish(&report, options.decay_rate);
    return report;
  }
  if (options.box_conditions == CertifyOptions::BoxConditions::kPolya) return CertifyBoxPolya(model, solver, options);
  const MatrixFunctionPtr A = MakeFunction(a, model.parameters().size());
  return Certify(*A, model.parameters(), solver, options, IsMultiAffine(a));
}

VertexCheck CheckAtVertices(const MatrixFunction& A, const std::vector<Eigen::VectorXd>& vertices,
                            const Eigen::MatrixXd& P, double decay) {
  const SmallestEigenvalue p = SmallestSymmetricEigenvalue(P);
  VertexCheck check;
  check.passed = p.value > p.allowance;
  check.margin = std::numeric_limits<double>::infinity();
  check.p_min = p.value;
  check.p_max = p.largest;
  for (const Eigen::VectorXd& rho : vertices) {
    const Eigen::MatrixXd a = A.Evaluate(rho);
    const SmallestEigenvalue m = SmallestSymmetricEigenvalue(-(a.transpose() * P + P * a + 2.0 * decay * P));
    check.passed = check.passed && m.value > m.allowance;
    check.margin = std::min(check.margin, m.value - m.allowance);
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
