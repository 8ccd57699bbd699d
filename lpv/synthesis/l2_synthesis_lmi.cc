#include "lpv/synthesis/l2_synthesis_lmi.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "lpv/analysis/symmetric_eigen.h"
#include "lpv/core/error.h"
#include "lpv/synthesis/state_feedback_lmi.h"

namespace lpv {

namespace {
constexpr const char* kSource = "L2 synthesis LMI";
}  // namespace

L2SynthesisLmi BuildL2SynthesisLmi(const MatrixFunction& A, const MatrixFunction& Bu, const L2Channel& channel,
                                   const LyapunovBasis& basis, const std::vector<Eigen::VectorXd>& samples,
                                   const std::vector<Eigen::VectorXd>& rate_vertices,
                                   const LyapunovLmiOptions& options, double effort_bound, double gamma_fixed,
                                   double y_cap) {
  if (samples.empty()) ThrowInputError(kSource, "samples", "no sample points");
  if (rate_vertices.empty()) ThrowInputError(kSource, "rate_vertices", "no rate vertices");
  if (!channel.B || !channel.C || !channel.D || !channel.Du) {
    ThrowInputError(kSource, "channel", "needs B, C, D and Du");
  }
  const Eigen::Index n = A.rows(), m = Bu.cols(), mw = channel.B->cols(), p = channel.C->rows();
  if (A.cols() != n || n < 1 || Bu.rows() != n || m < 1 || channel.B->rows() != n || mw < 1 ||
      channel.C->cols() != n || p < 1 || channel.D->rows() != p || channel.D->cols() != mw ||
      channel.Du->rows() != p || channel.Du->cols() != m) {
    ThrowInputError(kSource, "A, Bu, B, C, D, Du",
                    "need A n x n, Bu n x m_u, B n x m_w, C p x n, D p x m_w and Du p x m_u with n, m_u, m_w, p >= 1");
  }
  for (const MatrixFunction* f : {&A, &Bu, channel.B.get(), channel.C.get(), channel.D.get(), channel.Du.get()}) {
    if (f->dims() != basis.dims()) ThrowInputError(kSource, "A, Bu, B, C, D, Du", "must be functions of the basis' parameters");
  }
  if (!(options.decay_rate >= 0.0) || !std::isfinite(options.decay_rate)) {
    ThrowInputError(kSource, "decay_rate", "must be finite and >= 0", FormatNumber(options.decay_rate));
  }
  if (!(effort_bound > 0.0) || !std::isfinite(effort_bound)) {
    ThrowInputError(kSource, "effort_bound", "must be finite and > 0", FormatNumber(effort_bound));
  }
  const bool min_gamma = gamma_fixed < 0.0;
  if (!min_gamma && (!(gamma_fixed > 0.0) || !std::isfinite(gamma_fixed))) {
    ThrowInputError(kSource, "gamma", "must be finite and > 0 (or < 0 to minimise it)", FormatNumber(gamma_fixed));
  }
  if (!min_gamma && (!(y_cap > 0.0) || !std::isfinite(y_cap))) {
    ThrowInputError(kSource, "y_cap", "must be finite and > 0", FormatNumber(y_cap));
  }

  L2SynthesisLmi lmi;
  LmiProblem& problem = lmi.problem;
  const bool constant = basis.size() == 1;
  for (std::size_t k = 0; k < basis.size(); ++k) {
    const std::string suffix = constant ? "" : std::to_string(k);
    lmi.Y.push_back(problem.AddSymmetric("Y" + suffix, static_cast<int>(n)));
    lmi.W.push_back(problem.AddFull("W" + suffix, static_cast<int>(m), static_cast<int>(n)));
  }
  if (min_gamma) {
    lmi.gamma = problem.AddScalar("gamma");
  } else {
    lmi.t = problem.AddScalar("t");
  }
  auto identity = [](Eigen::Index size) { return Eigen::MatrixXd::Identity(size, size); };
  // t I in the margin form, nothing in the min-gamma form.
  auto margin_term = [&](Eigen::Index size) {
    return min_gamma ? LmiExpression(size, size) : problem.Scaled(lmi.t, identity(size));
  };
  // -gamma I: the variable, or the fixed value.
  auto gamma_term = [&](Eigen::Index size) {
    return min_gamma ? problem.Scaled(lmi.gamma, -identity(size)) : LmiExpression::Constant(-gamma_fixed * identity(size));
  };
  auto combination = [&](const std::vector<VariableId>& vars, const Eigen::VectorXd& w, Eigen::Index rows) {
    LmiExpression e(rows, n);
    for (std::size_t k = 0; k < basis.size(); ++k) {
      const double wk = w(static_cast<Eigen::Index>(k));
      if (wk != 0.0) e += wk * problem.Var(vars[k]);
    }
    return e;
  };
  const LmiRole role = LmiRole::kSampled;
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const Eigen::VectorXd& rho = samples[s];
    if (static_cast<std::size_t>(rho.size()) != basis.dims() || !rho.allFinite()) {
      ThrowInputError(kSource, "samples[" + std::to_string(s) + "]",
                      "must have " + std::to_string(basis.dims()) + " finite entries");
    }
    const std::string label = PointLabel(options.parameter_names, rho);
    const Eigen::VectorXd w = basis.Values(rho);
    const LmiExpression Y = combination(lmi.Y, w, n);
    const LmiExpression W = combination(lmi.W, w, m);
    if (!constant || s == 0) {
      const LmiRole bound_role = constant ? LmiRole::kRequired : role;
      const std::string at = constant ? "" : " at " + label;
      problem.AddLmi((min_gamma ? "Y >= 0" : "Y >= t I") + at, Y - margin_term(n), 0.0, bound_role);
      if (!min_gamma) {
        problem.AddLmi("Y <= cap I" + at, LmiExpression::Constant(y_cap * identity(n)) - Y, 0.0, bound_role);
      }
      // [[mu^2 I, W], [W', Y]] >= 0 scaled by diag(I/mu, I) on both sides:
      // the same set, with entries of the size of Y (CSDP stopped at
      // "partial success" on the unscaled form with mu = 1e3).
      const LmiExpression Wmu = (1.0 / effort_bound) * W;
      const LmiExpression effort =
          LmiExpression::Block({{LmiExpression::Constant(identity(m)), Wmu}, {Wmu.Transposed(), Y}});
      problem.AddLmi("effort" + at, effort - margin_term(m + n), 0.0, bound_role);
    }
    const Eigen::MatrixXd a = A.Evaluate(rho), bu = Bu.Evaluate(rho), b = channel.B->Evaluate(rho),
                          c = channel.C->Evaluate(rho), d = channel.D->Evaluate(rho), du = channel.Du->Evaluate(rho);
    if (!a.allFinite() || !bu.allFinite() || !b.allFinite() || !c.allFinite() || !d.allFinite() || !du.allFinite()) {
      ThrowInputError(kSource, "A, Bu, B, C, D, Du", "non-finite entry at " + label);
    }
    const LmiExpression BW = bu * W;
    const LmiExpression Z = c * Y - du * W;  // C_cl Y
    for (const Eigen::VectorXd& v : rate_vertices) {
      if (static_cast<std::size_t>(v.size()) != basis.dims() || !v.allFinite()) {
        ThrowInputError(kSource, "rate_vertices", "each must have " + std::to_string(basis.dims()) + " finite entries");
      }
      const Eigen::VectorXd rate = basis.RateDerivatives(rho, v);
      const LmiExpression S = YFormLyapunovBlock(problem, a, Y, BW, options.decay_rate, rate, lmi.Y);
      const LmiExpression H = LmiExpression::Block({{S, LmiExpression::Constant(b), Z.Transposed()},
                                                    {LmiExpression::Constant(b.transpose()), gamma_term(mw),
                                                     LmiExpression::Constant(d.transpose())},
                                                    {Z, LmiExpression::Constant(d), gamma_term(p)}});
      const std::string name = "bounded real at " + label + (v.size() > 0 ? ", " + RateLabel(v) : "");
      problem.AddLmi(name, -H - margin_term(n + mw + p), 0.0,
                     constant && samples.size() == 1 ? LmiRole::kRequired : role);
    }
  }
  if (min_gamma) {
    MinimiseScalar(problem, lmi.gamma);
  } else {
    AddMarginObjective(problem, lmi.t, 1.0);
  }
  return lmi;
}

L2Design SolveL2Design(const MatrixFunction& A, const MatrixFunction& Bu, const L2Channel& channel,
                       const LyapunovBasis& basis, const std::vector<Eigen::VectorXd>& samples,
                       const std::vector<Eigen::VectorXd>& rate_vertices, const LyapunovLmiOptions& options,
                       double effort_bound, double slack, LmiSolver& solver, const LmiSolveOptions& solve,
                       const VerdictOptions& verdict) {
  if (!(slack > 0.0) || !std::isfinite(slack)) ThrowInputError(kSource, "slack", "must be finite and > 0", FormatNumber(slack));
  L2Design design;
  const L2SynthesisLmi first =
      BuildL2SynthesisLmi(A, Bu, channel, basis, samples, rate_vertices, options, effort_bound, -1.0, 0.0);
  const LmiSolution s1 = solver.Solve(first.problem, solve);
  ++design.solves;
  design.solver = s1.solver;
  // Its optimum is on the boundary of the set (not strictly feasible, so
  // not verifiable as it stands); it only sets gamma_c, and the design at
  // gamma_c is verified. Whenever no verified design comes out, the
  // homogeneous stability problem decides: a strict bounded real
  // inequality contains the strict Lyapunov one, so when no (Y, W) of the
  // class stabilises the samples (a verified certificate, strong where the
  // min-gamma problem's would only be weak: its infimum is approached as
  // gamma grows without bound), the class certifies no L2 bound. (A loop
  // whose unstable mode neither w nor z sees has a finite gain that no
  // Y > 0 certifies.)
  auto undecided = [&](const std::string& reason) {
    LyapunovLmiOptions feasibility_options = options;
    feasibility_options.form = LyapunovLmiOptions::Form::kFeasibility;
    const StateFeedbackLmi stability =
        BuildStateFeedbackLmi(A, Bu, basis, samples, rate_vertices, feasibility_options, effort_bound);
    const LmiSolution s = solver.Solve(stability.problem, solve);
    ++design.solves;
    const VerdictReport v = Verify(stability.problem, s, verdict);
    if (v.verdict == Verdict::kInfeasible) {
      design.verdict = Verdict::kInfeasible;
      design.lmi_verdict = v;
      design.summary = "infeasible: no state feedback of the class makes the loop stable at the samples with a "
                       "Lyapunov certificate Y > 0, so the class certifies no L2 bound (" + v.summary + ")";
    } else {
      design.verdict = Verdict::kUnknown;
      design.summary = "unknown: " + reason + " (stability problem: " + v.summary + ")";
    }
    return design;
  };
  if (s1.status != SolverStatus::kSolved || s1.x.size() != first.problem.num_scalars()) {
    design.lmi_verdict = Verify(first.problem, s1, verdict);
    return undecided("the min-gamma problem was not solved (" + s1.raw_status + ")");
  }
  // The larger of the point's gamma and the solver's dual bound: the point
  // may violate the LMIs by the solver's tolerance, and the optimum of an
  // H-infinity problem is sensitive to that (CSDP on x' = -x + w + u: its
  // point violates the bounded real LMI by 1.5e-5 and has gamma 2.6e-5
  // below the optimum 1/sqrt(2); its dual bound is within 1e-9 of it).
  design.gamma_lmi = s1.x(first.problem.variable(first.gamma).offset);
  if (std::isfinite(s1.dual_objective)) design.gamma_lmi = std::max(design.gamma_lmi, s1.dual_objective);
  double y_max = 1e-9;
  for (const Eigen::VectorXd& rho : samples) {
    const Eigen::VectorXd w = basis.Values(rho);
    Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(A.rows(), A.rows());
    for (std::size_t k = 0; k < basis.size(); ++k) {
      Y += w(static_cast<Eigen::Index>(k)) * first.problem.VariableValue(first.Y[k], s1.x);
    }
    y_max = std::max(y_max, SmallestSymmetricEigenvalue(Y).largest);
  }
  if (!(design.gamma_lmi >= 0.0) || !std::isfinite(design.gamma_lmi) || !std::isfinite(y_max)) {
    return undecided("the min-gamma problem returned gamma " + FormatNumber(design.gamma_lmi));
  }
  design.gamma_design = design.gamma_lmi * (1.0 + slack) + 1e-12;
  const L2SynthesisLmi second = BuildL2SynthesisLmi(A, Bu, channel, basis, samples, rate_vertices, options,
                                                    effort_bound, design.gamma_design, 100.0 * y_max);
  LmiSolution s2 = solver.Solve(second.problem, solve);
  ++design.solves;
  const double t_star =
      s2.x.size() == second.problem.num_scalars() ? s2.x(second.problem.variable(second.t).offset) : std::nan("");
  if (!(t_star > 0.0)) {
    return undecided("no strictly feasible design at gamma " + FormatNumber(design.gamma_design) + " (margin " +
                     FormatNumber(t_star) + ")");
  }
  s2.x(second.problem.variable(second.t).offset) = 0.5 * t_star;
  design.lmi_verdict = Verify(second.problem, s2, verdict);
  if (design.lmi_verdict.verdict != Verdict::kFeasible) {
    return undecided("the design at gamma " + FormatNumber(design.gamma_design) + " was not verified (" +
                     design.lmi_verdict.summary + ")");
  }
  design.verdict = Verdict::kFeasible;
  design.margin = t_star;
  for (VariableId v : second.Y) design.Y.push_back(second.problem.VariableValue(v, s2.x));
  for (VariableId v : second.W) design.W.push_back(second.problem.VariableValue(v, s2.x));
  std::ostringstream out;
  out << "min gamma at the samples " << FormatNumber(design.gamma_lmi) << " (" << s1.raw_status << "); design at gamma "
      << FormatNumber(design.gamma_design) << ", margin t* " << FormatNumber(t_star) << " (verified at t*/2)";
  design.summary = out.str();
  return design;
}

}  // namespace lpv
