#include "lpv/synthesis/synthesis.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "lpv/analysis/closed_loop.h"
#include "lpv/analysis/frozen_analysis.h"
#include "lpv/analysis/lyapunov_lmi.h"
#include "lpv/analysis/sample_points.h"
#include "lpv/analysis/symmetric_eigen.h"
#include "lpv/core/error.h"
#include "lpv/synthesis/polytopic_synthesis.h"
#include "lpv/synthesis/state_feedback_lmi.h"

namespace lpv {

namespace {

// "0.5, 2" for a node.
std::string NodeText(const Eigen::VectorXd& rho) {
  std::string out;
  for (Eigen::Index i = 0; i < rho.size(); ++i) out += (i > 0 ? ", " : "") + FormatNumber(rho(i));
  return out;
}

constexpr const char* kSource = "synthesis";

Eigen::MatrixXd Combine(const LyapunovBasis& basis, const std::vector<Eigen::MatrixXd>& coefficients,
                        const Eigen::VectorXd& rho) {
  const Eigen::VectorXd w = basis.Values(rho);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(coefficients.front().rows(), coefficients.front().cols());
  for (std::size_t k = 0; k < coefficients.size(); ++k) out += w(static_cast<Eigen::Index>(k)) * coefficients[k];
  return out;
}

Eigen::MatrixXd CombineDerivative(const LyapunovBasis& basis, const std::vector<Eigen::MatrixXd>& coefficients,
                                  const Eigen::VectorXd& rho, std::size_t j) {
  const Eigen::VectorXd w = basis.Derivatives(rho, j);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(coefficients.front().rows(), coefficients.front().cols());
  for (std::size_t k = 0; k < coefficients.size(); ++k) out += w(static_cast<Eigen::Index>(k)) * coefficients[k];
  return out;
}

// Node axes subdivided `s` times.
std::vector<std::vector<double>> Refined(const std::vector<std::vector<double>>& axes, int s) {
  std::vector<std::vector<double>> out;
  for (const std::vector<double>& a : axes) {
    std::vector<double> r;
    for (std::size_t i = 0; i + 1 < a.size(); ++i) {
      for (int k = 0; k < s; ++k) r.push_back(a[i] + (a[i + 1] - a[i]) * k / s);
    }
    r.push_back(a.back());
    out.push_back(r);
  }
  return out;
}

// The stability design (state_feedback_lmi.h): the margin form, or when
// that gives no verified point the homogeneous feasibility form. Sets the
// report's Y, W, margin and LMI verdict; false when the report is final
// (infeasible or unknown, with its summary).
bool StabilityDesign(const MatrixFunction& A, const MatrixFunction& Bu, const std::vector<Eigen::VectorXd>& rates,
                     LyapunovLmiOptions lmi_options, LmiSolver& solver, const SynthesisOptions& options,
                     SynthesisReport* report) {
  StateFeedbackLmi lmi = BuildStateFeedbackLmi(A, Bu, report->basis, report->nodes, rates, lmi_options,
                                               options.effort_bound, options.region);
  LmiSolution solution = solver.Solve(lmi.problem, options.solve);
  ++report->solves;
  report->solver = solution.solver;
  const bool solved = solution.x.size() == lmi.problem.num_scalars();
  const double t_star = solved ? solution.x(lmi.problem.variable(lmi.t).offset) : std::numeric_limits<double>::quiet_NaN();
  if (solved && t_star > 0.0) {
    // Verify at half the margin (a strictly feasible point with room).
    solution.x(lmi.problem.variable(lmi.t).offset) = 0.5 * t_star;
    report->lmi_verdict = Verify(lmi.problem, solution, options.verdict);
    report->margin = t_star;
  }
  if (report->lmi_verdict.verdict == Verdict::kFeasible) {
    report->effort_bound_met = true;
    for (VariableId v : lmi.Y) report->Y.push_back(lmi.problem.VariableValue(v, solution.x));
    for (VariableId v : lmi.W) report->W.push_back(lmi.problem.VariableValue(v, solution.x));
  } else {
    // The homogeneous feasibility form decides whether any controller of
    // the class exists at the samples (whatever its gains); when one does,
    // its Y and W are the design.
    lmi_options.form = LyapunovLmiOptions::Form::kFeasibility;
    const StateFeedbackLmi feasibility =
        BuildStateFeedbackLmi(A, Bu, report->basis, report->nodes, rates, lmi_options, 1e3, options.region);
    const LmiSolution s = solver.Solve(feasibility.problem, options.solve);
    ++report->solves;
    report->lmi_verdict = Verify(feasibility.problem, s, options.verdict);
    report->margin = 0.0;
    if (report->lmi_verdict.verdict != Verdict::kFeasible) {
      report->verdict = report->lmi_verdict.verdict == Verdict::kInfeasible ? Verdict::kInfeasible : Verdict::kUnknown;
      std::ostringstream out;
      out << (report->verdict == Verdict::kInfeasible ? "infeasible: no state feedback of the class stabilises the samples ("
                                                     : "unknown: the synthesis LMI was not solved (")
          << report->lmi_verdict.summary << ")";
      report->summary = out.str();
      return false;
    }
    for (VariableId v : feasibility.Y) report->Y.push_back(feasibility.problem.VariableValue(v, s.x));
    for (VariableId v : feasibility.W) report->W.push_back(feasibility.problem.VariableValue(v, s.x));
  }
  return true;
}

// The L2 design (l2_synthesis_lmi.h); false when the report is final.
bool L2DesignStep(const MatrixFunction& A, const MatrixFunction& Bu, const L2Channel& channel,
                  const std::vector<Eigen::VectorXd>& rates, const LyapunovLmiOptions& lmi_options, LmiSolver& solver,
                  const SynthesisOptions& options, SynthesisReport* report) {
  const L2Design design = SolveL2Design(A, Bu, channel, report->basis, report->nodes, rates, lmi_options,
                                        options.effort_bound, options.l2_slack, solver, options.solve, options.verdict);
  report->solves += design.solves;
  report->solver = design.solver;
  report->lmi_verdict = design.lmi_verdict;
  report->l2.gamma_lmi = design.gamma_lmi;
  report->l2.gamma_design = design.gamma_design;
  if (design.verdict != Verdict::kFeasible) {
    report->verdict = design.verdict;
    report->summary = design.summary;
    return false;
  }
  report->margin = design.margin;
  report->effort_bound_met = true;
  report->Y = design.Y;
  report->W = design.W;
  return true;
}

}  // namespace

void SynthesisOptions::Check() const {
  if (!(decay_rate >= 0.0) || !std::isfinite(decay_rate)) ThrowInputError(kSource, "decay", "must be finite and >= 0", FormatNumber(decay_rate));
  if (!(condition_bound > 1.0) || !std::isfinite(condition_bound)) {
    ThrowInputError(kSource, "condition_bound", "must be finite and > 1", FormatNumber(condition_bound));
  }
  if (!(effort_bound > 0.0) || !std::isfinite(effort_bound)) {
    ThrowInputError(kSource, "effort_bound", "must be finite and > 0", FormatNumber(effort_bound));
  }
  if (!(region.min_damping >= 0.0 && region.min_damping < 1.0)) {
    ThrowInputError(kSource, "min_damping", "must be in [0, 1)", FormatNumber(region.min_damping));
  }
  if (!(region.max_frequency > 0.0)) {
    ThrowInputError(kSource, "max_frequency", "must be > 0", FormatNumber(region.max_frequency));
  }
  if (!(l2_slack > 0.0) || !std::isfinite(l2_slack)) ThrowInputError(kSource, "l2_slack", "must be finite and > 0", FormatNumber(l2_slack));
  if (l2 && region.active()) {
    ThrowInputError(kSource, "region", "a pole region is not combined with an L2 design (not implemented); drop one of them");
  }
  if (polya_order < 0 || polya_order > 8) ThrowInputError(kSource, "polya_order", "must be in 0..8", std::to_string(polya_order));
  if (min_axis_samples < 2 || min_axis_samples > 1000) ThrowInputError(kSource, "min_axis_samples", "must be in 2..1000");
  if (dense_subdivisions < 1 || dense_subdivisions > 1000) ThrowInputError(kSource, "dense_subdivisions", "must be in 1..1000");
}

SynthesisReport SynthesizeModel(const LpvModel& model, LmiSolver& solver, const SynthesisOptions& options) {
  options.Check();
  const std::string source = "LPV model '" + model.name() + "'";
  if (!model.has_bu()) ThrowInputError(source, "Bu", "synthesis needs the control input matrix Bu");
  if (model.scheduling() == LpvModel::Scheduling::kSimplex) return SynthesizePolytope(model, solver, options);
  const std::size_t d = model.parameters().size();
  L2Channel channel;
  if (options.l2) {
    if (!model.has_b() || !model.has_c()) {
      ThrowInputError(source, model.has_b() ? "C" : "B", "an L2 design needs the channel w -> z: B and C (D, Du optional)");
    }
    const Eigen::Index p = static_cast<Eigen::Index>(model.n_outputs());
    channel.B = MakeFunction(model.b(), d);
    channel.C = MakeFunction(model.c(), d);
    channel.D = model.has_d() ? MakeFunction(model.d(), d)
                              : MakeConstantFunction(Eigen::MatrixXd::Zero(p, static_cast<Eigen::Index>(model.n_disturbances())), d);
    channel.Du = model.has_du() ? MakeFunction(model.du(), d)
                                : MakeConstantFunction(Eigen::MatrixXd::Zero(p, static_cast<Eigen::Index>(model.n_inputs())), d);
  }
  return Synthesize(MakeFunction(model.a(), d), MakeFunction(model.bu(), d), model.parameters(), model.states(),
                    model.inputs(), model.name(), solver, options, options.l2 ? &channel : nullptr);
}

SynthesisReport Synthesize(const MatrixFunctionPtr& A, const MatrixFunctionPtr& Bu, const ParameterSet& parameters,
                           const SignalList& states, const SignalList& inputs, const std::string& name,
                           LmiSolver& solver, const SynthesisOptions& options, const L2Channel* channel) {
  options.Check();
  if (options.l2) {
    if (channel == nullptr || !channel->B || !channel->C || !channel->D || !channel->Du) {
      ThrowInputError(kSource, "channel", "an L2 design needs the channel w -> z (B, C, D, Du)");
    }
    for (const MatrixFunctionPtr& f : {channel->B, channel->C, channel->D, channel->Du}) {
      if (f->dims() != parameters.size()) ThrowInputError(kSource, "channel", "B, C, D, Du must be functions of the parameters");
    }
  }
  const std::size_t d = parameters.size();
  if (A->dims() != d || Bu->dims() != d || A->rows() != A->cols() || Bu->rows() != A->rows()) {
    ThrowInputError(kSource, "A, Bu", "need A n x n and Bu n x m over the parameters");
  }
  const Eigen::Index n = A->rows(), m = Bu->cols();
  if (static_cast<Eigen::Index>(states.size()) != n || static_cast<Eigen::Index>(inputs.size()) != m) {
    ThrowInputError(kSource, "states, inputs", "need one signal per state and per input");
  }
  const bool tracking = options.tracked_output.size() > 0;
  if (tracking && (options.tracked_output.rows() != m || options.tracked_output.cols() != n ||
                   !options.tracked_output.allFinite() ||
                   static_cast<Eigen::Index>(options.references.size()) != m)) {
    ThrowInputError(kSource, "tracked_output", "must be a finite m x n matrix (m inputs) with m references");
  }
  SynthesisReport report;
  report.basis = MakeLyapunovBasis(options.lyapunov, parameters);
  const std::vector<Eigen::VectorXd> rates = RateVertices(report.basis, parameters);
  std::vector<MatrixFunctionPtr> shaping{A, Bu};
  if (options.l2) shaping.insert(shaping.end(), {channel->B, channel->C, channel->D, channel->Du});
  report.node_axes = SampleAxes(parameters, MergedBreakpoints(shaping, d), options.min_axis_samples);
  report.l2.requested = options.l2;
  report.nodes = ProductPoints(report.node_axes);
  const std::vector<std::string> names = parameters.Names();

  LyapunovLmiOptions lmi_options;
  lmi_options.decay_rate = options.decay_rate;
  lmi_options.condition_bound = options.condition_bound;
  lmi_options.parameter_names = names;
  const bool designed = options.l2 ? L2DesignStep(*A, *Bu, *channel, rates, lmi_options, solver, options, &report)
                                    : StabilityDesign(*A, *Bu, rates, lmi_options, solver, options, &report);
  if (!designed) return report;
  // K at the nodes.
  std::vector<GainNode> gains;
  for (const Eigen::VectorXd& rho : report.nodes) {
    const Eigen::MatrixXd Y = Combine(report.basis, report.Y, rho), W = Combine(report.basis, report.W, rho);
    const Eigen::MatrixXd K = Y.transpose().partialPivLu().solve(W.transpose()).transpose();  // W Y^-1
    report.K.push_back(K);
    GainNode node;
    node.K = K;
    if (tracking) {
      // Unit DC gain r -> C x of x' = (A - Bu K) x + Bu Kr r.
      const Eigen::MatrixXd b = Bu->Evaluate(rho);
      const Eigen::FullPivLU<Eigen::MatrixXd> loop(b * K - A->Evaluate(rho));
      const Eigen::MatrixXd x = loop.isInvertible() ? Eigen::MatrixXd(loop.solve(b)) : Eigen::MatrixXd();
      const Eigen::MatrixXd dc = loop.isInvertible() ? Eigen::MatrixXd(options.tracked_output * x)
                                                     : Eigen::MatrixXd();
      const Eigen::FullPivLU<Eigen::MatrixXd> lu(dc);
      // Singular relative to its entries' sizes, not only when exactly so: a
      // DC gain that is zero in exact arithmetic comes out as rounding
      // (1e-17, e.g. with FMA kernels), whose inverse is no feedforward.
      // dc_ij = C_i x_j is at most |C_i| |x_j|; scaled by those (so that
      // outputs and inputs in different units do not matter), its smallest
      // singular value must exceed 1e-9.
      bool singular = !loop.isInvertible() || !dc.allFinite() || !lu.isInvertible();
      if (!singular) {
        const Eigen::VectorXd rows = options.tracked_output.rowwise().norm();
        const Eigen::VectorXd cols = x.colwise().norm().transpose();
        singular = !(rows.minCoeff() > 0.0) || !(cols.minCoeff() > 0.0);
        if (!singular) {
          const Eigen::MatrixXd scaled = rows.cwiseInverse().asDiagonal() * dc * cols.cwiseInverse().asDiagonal();
          singular = !(Eigen::JacobiSVD<Eigen::MatrixXd>(scaled).singularValues().minCoeff() > 1e-9);
        }
      }
      if (singular) {
        ThrowInputError(kSource, "tracked_output", "the frozen loop's DC gain to the tracked output is singular at " +
                                                       PointLabel(names, rho));
      }
      node.Kr = lu.inverse();
    } else {
      node.Kr = Eigen::MatrixXd::Zero(K.rows(), 0);
    }
    node.x_trim = Eigen::VectorXd::Zero(K.cols());
    node.u_trim = Eigen::VectorXd::Zero(K.rows());
    gains.push_back(std::move(node));
  }
  std::vector<GridAxis> axes;
  for (std::size_t j = 0; j < d; ++j) axes.push_back({names[j], parameters[j].unit(), report.node_axes[j]});
  report.table = std::make_shared<const GainTable>(name + " (synthesised)", 1,
                                                   RectilinearGrid(std::move(axes), "synthesis nodes"), states, inputs,
                                                   tracking ? options.references : SignalList(), std::move(gains));
  double largest_gain = 0.0;
  for (const Eigen::MatrixXd& K : report.K) largest_gain = std::max(largest_gain, Eigen::JacobiSVD<Eigen::MatrixXd>(K).singularValues()(0));
  if (report.margin > 0.0) {
    double y_max = 0.0;
    for (const Eigen::VectorXd& rho : report.nodes) {
      y_max = std::max(y_max, SmallestSymmetricEigenvalue(Combine(report.basis, report.Y, rho)).largest);
    }
    if (y_max > 0.0) report.design_decay_rate = options.decay_rate + report.margin / (2.0 * y_max);
  }
  // Dense check of the design, with P = Y^-1 and K = W Y^-1 pointwise.
  report.dense.worst_abscissa = -std::numeric_limits<double>::infinity();
  report.dense.worst_margin = std::numeric_limits<double>::infinity();
  for (const Eigen::VectorXd& rho : ProductPoints(Refined(report.node_axes, options.dense_subdivisions))) {
    const Eigen::MatrixXd Y = Combine(report.basis, report.Y, rho), W = Combine(report.basis, report.W, rho);
    // Y >= I holds at the nodes only: between them check it, and that
    // everything is finite, before inverting.
    const double y_min = SmallestSymmetricEigenvalue(Y).value;
    if (!(y_min > 0.0) || !Y.allFinite() || !W.allFinite()) {
      ++report.dense.points;
      report.dense.worst_margin = -std::numeric_limits<double>::infinity();
      if (options.l2) report.l2.dense_margin = -std::numeric_limits<double>::infinity();
      report.dense.worst_point = rho;
      continue;
    }
    const Eigen::MatrixXd P = Y.inverse();
    const Eigen::MatrixXd Acl = A->Evaluate(rho) - Bu->Evaluate(rho) * W * P;
    ++report.dense.points;
    double abscissa = Eigen::EigenSolver<Eigen::MatrixXd>(Acl, false).eigenvalues().real().maxCoeff();
    if (!std::isfinite(abscissa)) abscissa = std::numeric_limits<double>::infinity();
    if (abscissa > report.dense.worst_abscissa) {
      report.dense.worst_abscissa = abscissa;
      report.dense.worst_point = rho;
    }
    if (Acl.allFinite()) {
      for (const Mode& mode : Modes(Acl)) {
        report.dense.worst_damping = std::min(report.dense.worst_damping, mode.damping);
        report.dense.largest_frequency = std::max(report.dense.largest_frequency, mode.natural_frequency);
      }
    }
    for (const Eigen::VectorXd& v : rates) {
      Eigen::MatrixXd Ydot = Eigen::MatrixXd::Zero(Y.rows(), Y.cols());
      for (std::size_t j = 0; j < d; ++j) {
        if (v(static_cast<Eigen::Index>(j)) != 0.0 && report.basis.depends[j]) {
          Ydot += v(static_cast<Eigen::Index>(j)) * CombineDerivative(report.basis, report.Y, rho, j);
        }
      }
      const Eigen::MatrixXd Pdot = -P * Ydot * P;
      const Eigen::MatrixXd M = -(Acl.transpose() * P + P * Acl + Pdot + 2.0 * options.decay_rate * P);
      const double margin = SmallestSymmetricEigenvalue(M).value;
      report.dense.worst_margin = std::isfinite(margin) ? std::min(report.dense.worst_margin, margin)
                                                        : -std::numeric_limits<double>::infinity();
      if (options.l2) {
        // The bounded real lemma of the designed loop with P = Y^-1 at gamma_c.
        const double g = report.l2.gamma_design;
        const Eigen::MatrixXd b = channel->B->Evaluate(rho), d_w = channel->D->Evaluate(rho);
        const Eigen::MatrixXd Ccl = channel->C->Evaluate(rho) - channel->Du->Evaluate(rho) * W * P;
        const Eigen::Index mw = b.cols(), p = Ccl.rows();
        Eigen::MatrixXd H(n + mw + p, n + mw + p);
        H << -M, P * b, Ccl.transpose(), b.transpose() * P, -g * Eigen::MatrixXd::Identity(mw, mw), d_w.transpose(),
            Ccl, d_w, -g * Eigen::MatrixXd::Identity(p, p);
        const double l2_margin = H.allFinite() ? SmallestSymmetricEigenvalue(-H).value : -std::numeric_limits<double>::infinity();
        report.l2.dense_margin = std::isnan(report.l2.dense_margin) ? l2_margin : std::min(report.l2.dense_margin, l2_margin);
      }
    }
  }
  report.dense.passed = report.dense.worst_abscissa < -options.decay_rate + 1e-12 && report.dense.worst_margin > 0.0;
  // The pole region, by eigenvalues: at the nodes, and for the tabulated
  // loop between them.
  if (options.region.active()) {
    RegionCheck& rc = report.region;
    rc.checked = true;
    const MatrixFunctionPtr K_table = GainFunction(*report.table);
    for (const Eigen::VectorXd& rho : ProductPoints(Refined(report.node_axes, options.dense_subdivisions))) {
      for (const Mode& mode : Modes(A->Evaluate(rho) - Bu->Evaluate(rho) * K_table->Evaluate(rho))) {
        rc.table_worst_damping = std::min(rc.table_worst_damping, mode.damping);
        rc.table_largest_frequency = std::max(rc.table_largest_frequency, mode.natural_frequency);
      }
    }
    for (std::size_t k = 0; k < report.nodes.size(); ++k) {
      const Eigen::VectorXd& rho = report.nodes[k];
      for (const Mode& mode : Modes(A->Evaluate(rho) - Bu->Evaluate(rho) * report.K[k])) {
        rc.node_worst_damping = std::min(rc.node_worst_damping, mode.damping);
        rc.node_largest_frequency = std::max(rc.node_largest_frequency, mode.natural_frequency);
      }
    }
    rc.passed = rc.node_worst_damping >= options.region.min_damping - 1e-9 &&
                rc.node_largest_frequency <= options.region.max_frequency * (1.0 + 1e-9);
  }
  // The loop the runtime runs, certified independently.
  CertifyOptions certify = options.certify;
  certify.lyapunov = options.lyapunov;
  certify.decay_rate = options.decay_rate;
  const MatrixFunctionPtr closed = ClosedLoopFunction(A, Bu, GainFunction(*report.table));
  report.closed_loop = Certify(*closed, parameters, solver, certify);
  report.solves += report.closed_loop.solves;
  report.verdict = report.closed_loop.verdict;
  if (options.l2) {
    // Its L2 gain, with C_cl = C - Du K_table, by the analysis (its own P).
    const MatrixFunctionPtr K_table = GainFunction(*report.table);
    const MatrixFunctionPtr c_closed = ClosedLoopOutput(channel->C, channel->Du, K_table);
    L2GainOptions gain = options.l2_gain;
    gain.lyapunov = options.lyapunov;
    report.l2.certified = L2Gain(*closed, *channel->B, *c_closed, *channel->D, parameters, solver, gain);
    report.solves += report.l2.certified.solves;
    if (report.l2.certified.verdict != Verdict::kFeasible && report.verdict == Verdict::kFeasible) {
      report.verdict = Verdict::kUnknown;
    }
  }
  std::ostringstream out;
  out << VerdictName(report.verdict) << ": K at " << report.nodes.size() << " nodes (" << options.lyapunov.ToString()
      << " Y, W; "
      << (options.l2 ? "design decay rate " + FormatNumber(report.design_decay_rate) + " 1/s at the nodes with |u| <= " +
                           FormatNumber(options.effort_bound) + " on x' Y^-1 x <= 1"
          : report.effort_bound_met ? "design decay rate " + FormatNumber(report.design_decay_rate) +
                                          " 1/s at the nodes with ||K|| <= " + FormatNumber(options.effort_bound)
                                                : std::string("no verified margin-form design (effort bound or pole region too tight?): "
                                                              "feasibility-form design without effort bound"))
      << ", largest ||K|| " << FormatNumber(largest_gain) << "); dense check of A - Bu W Y^-1 with P = Y^-1 at "
      << report.dense.points << " points: " << (report.dense.passed ? "passed" : "FAILED") << " (worst abscissa "
      << FormatNumber(report.dense.worst_abscissa) << " 1/s, worst margin " << FormatNumber(report.dense.worst_margin)
      << ")";
  if (report.region.checked) {
    out << "; pole region at the nodes " << (report.region.passed ? "met" : "NOT MET") << " (damping >= "
        << FormatNumber(report.region.node_worst_damping) << ", |lambda| <= " << FormatNumber(report.region.node_largest_frequency)
        << " rad/s; tabulated loop between nodes: damping >= " << FormatNumber(report.region.table_worst_damping)
        << ", |lambda| <= " << FormatNumber(report.region.table_largest_frequency) << " rad/s)";
  }
  if (options.l2) {
    out << "; L2: min gamma at the nodes " << FormatNumber(report.l2.gamma_lmi) << ", designed for "
        << FormatNumber(report.l2.gamma_design) << " (dense check of the bounded real lemma with P = Y^-1: margin "
        << FormatNumber(report.l2.dense_margin) << "), tabulated loop's certified gain "
        << (report.l2.certified.verdict == Verdict::kFeasible ? FormatNumber(report.l2.certified.gamma)
                                                              : std::string("none (") + report.l2.certified.summary + ")");
  }
  out << "; the tabulated loop as the runtime interpolates it: " << report.closed_loop.summary;
  if (options.l2) {
    // An unpenalised control direction (Du(rho) of column rank < m at a
    // node; an absent Du is 0) makes the L2 problem a cheap-control one:
    // its infimum is approached as ||K|| grows without bound, so the design
    // is whatever the solver's stopping point gives (issue 24 item 9).
    for (std::size_t k = 0; k < report.nodes.size(); ++k) {
      const Eigen::MatrixXd du = channel->Du->Evaluate(report.nodes[k]);
      const Eigen::MatrixXd c = channel->C->Evaluate(report.nodes[k]);
      Eigen::Index rank = 0;
      if (du.size() > 0) {
        const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(du).singularValues();
        const double scale = std::max({1.0, sv(0), c.size() > 0 ? c.norm() : 0.0});
        for (Eigen::Index i = 0; i < sv.size(); ++i) rank += sv(i) > 1e-12 * scale ? 1 : 0;
      }
      if (rank < m) {
        std::ostringstream w;
        w << "the control input" << (m > 1 ? "s are" : " is") << " not penalised in z at rho = ["
          << NodeText(report.nodes[k]) << "] (Du has rank " << rank << " < " << m
          << " there; an absent Du is 0): min gamma is then approached as ||K|| grows without bound (largest ||K|| "
          << FormatNumber(largest_gain) << " here, set by where the solver stopped); give Du, the control penalty "
          << "in z = C x + D w + Du u, for a design that means something";
        report.warnings.push_back(w.str());
        break;
      }
    }
  }
  for (const std::string& w : report.warnings) out << "; WARNING: " << w;
  report.summary = out.str();
  return report;
}

}  // namespace lpv
