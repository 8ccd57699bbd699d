#include "lpv/synthesis/state_feedback_lmi.h"

#include <cmath>

#include "lpv/core/error.h"

namespace lpv {

namespace {
constexpr const char* kSource = "synthesis LMI";
}  // namespace

StateFeedbackLmi BuildStateFeedbackLmi(const MatrixFunction& A, const MatrixFunction& Bu, const LyapunovBasis& basis,
                                       const std::vector<Eigen::VectorXd>& samples,
                                       const std::vector<Eigen::VectorXd>& rate_vertices,
                                       const LyapunovLmiOptions& options, double effort_bound,
                                       const PoleRegion& region) {
  if (samples.empty()) ThrowInputError(kSource, "samples", "no sample points");
  if (rate_vertices.empty()) ThrowInputError(kSource, "rate_vertices", "no rate vertices");
  if (A.rows() != A.cols() || A.rows() < 1 || Bu.rows() != A.rows() || Bu.cols() < 1) {
    ThrowInputError(kSource, "A, Bu", "need A n x n and Bu n x m with n, m >= 1");
  }
  if (A.dims() != basis.dims() || Bu.dims() != basis.dims()) {
    ThrowInputError(kSource, "A, Bu", "must be functions of the basis' parameters");
  }
  if (!(options.decay_rate >= 0.0) || !std::isfinite(options.decay_rate)) {
    ThrowInputError(kSource, "decay_rate", "must be finite and >= 0", FormatNumber(options.decay_rate));
  }
  if (!(options.condition_bound > 1.0) || !std::isfinite(options.condition_bound)) {
    ThrowInputError(kSource, "condition_bound", "must be finite and > 1", FormatNumber(options.condition_bound));
  }
  if (!(effort_bound > 0.0) || !std::isfinite(effort_bound)) {
    ThrowInputError(kSource, "effort_bound", "must be finite and > 0", FormatNumber(effort_bound));
  }
  if (!(region.min_damping >= 0.0 && region.min_damping < 1.0)) {
    ThrowInputError(kSource, "min_damping", "must be in [0, 1)", FormatNumber(region.min_damping));
  }
  if (!(region.max_frequency > 0.0)) {
    ThrowInputError(kSource, "max_frequency", "must be > 0 (inf: none)", FormatNumber(region.max_frequency));
  }
  const bool margin = options.form == LyapunovLmiOptions::Form::kMargin;
  const int n = static_cast<int>(A.rows()), m = static_cast<int>(Bu.cols());
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  StateFeedbackLmi lmi;
  LmiProblem& problem = lmi.problem;
  const bool constant = basis.size() == 1;
  for (std::size_t k = 0; k < basis.size(); ++k) {
    const std::string suffix = constant ? "" : std::to_string(k);
    lmi.Y.push_back(problem.AddSymmetric("Y" + suffix, n));
    lmi.W.push_back(problem.AddFull("W" + suffix, m, n));
  }
  if (margin) lmi.t = problem.AddScalar("t");
  auto combination = [&](const std::vector<VariableId>& vars, const Eigen::VectorXd& w, int rows) {
    LmiExpression e(rows, n);
    for (std::size_t k = 0; k < basis.size(); ++k) {
      const double wk = w(static_cast<Eigen::Index>(k));
      if (wk != 0.0) e += wk * problem.Var(vars[k]);
    }
    return e;
  };
  const double upper = options.condition_bound;
  const std::string lower_name = "Y >= I", upper_name = "Y <= kappa I";
  if (constant) {
    problem.AddLmi(lower_name, problem.Var(lmi.Y[0]) - LmiExpression::Constant(I));
    if (margin) problem.AddLmi(upper_name, LmiExpression::Constant(upper * I) - problem.Var(lmi.Y[0]));
  }
  const LmiRole role = LmiRole::kSampled;
  double largest = 0.0;
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const Eigen::VectorXd& rho = samples[s];
    if (static_cast<std::size_t>(rho.size()) != basis.dims() || !rho.allFinite()) {
      ThrowInputError(kSource, "samples[" + std::to_string(s) + "]", "must have " + std::to_string(basis.dims()) + " finite entries");
    }
    const std::string label = PointLabel(options.parameter_names, rho);
    const Eigen::VectorXd w = basis.Values(rho);
    const LmiExpression Y = combination(lmi.Y, w, n);
    const LmiExpression W = combination(lmi.W, w, m);
    if (!constant) {
      problem.AddLmi(lower_name + " at " + label, Y - LmiExpression::Constant(I), 0.0, role);
      if (margin) problem.AddLmi(upper_name + " at " + label, LmiExpression::Constant(upper * I) - Y, 0.0, role);
    }
    if (margin && (!constant || s == 0)) {
      // [[mu^2 I, W], [W', Y]] >= 0.
      const LmiExpression effort = LmiExpression::Block(
          {{LmiExpression::Constant(effort_bound * effort_bound * Eigen::MatrixXd::Identity(m, m)), W},
           {W.Transposed(), Y}});
      problem.AddLmi(constant ? std::string("effort") : "effort at " + label, effort, 0.0,
                     constant ? LmiRole::kRequired : role);
    }
    const Eigen::MatrixXd a = A.Evaluate(rho), b = Bu.Evaluate(rho);
    if (!a.allFinite() || !b.allFinite()) ThrowInputError(kSource, "A, Bu", "non-finite entry at " + label);
    largest = std::max(largest, a.norm());
    const LmiExpression BW = b * W;
    if (region.active()) {
      // A_cl Y = A Y - Bu W at this sample; the region LMIs F < 0 as -F.
      const LmiExpression AclY = a * Y - BW;
      const LmiExpression S = AclY + AclY.Transposed(), D = AclY - AclY.Transposed();
      auto add_region = [&](const std::string& name, LmiExpression F) {
        const int size = static_cast<int>(F.rows());
        LmiExpression G = -F;
        if (margin) G -= problem.Scaled(lmi.t, Eigen::MatrixXd::Identity(size, size));
        problem.AddLmi(name + " at " + label, G, margin ? 0.0 : 1.0, role);
      };
      if (region.min_damping > 0.0) {
        const double c = region.min_damping, sn = std::sqrt(1.0 - c * c);
        add_region("damping", LmiExpression::Block({{sn * S, c * D}, {-c * D, sn * S}}));
      }
      if (std::isfinite(region.max_frequency)) {
        const double r = region.max_frequency;
        add_region("frequency", LmiExpression::Block({{-r * Y, AclY}, {AclY.Transposed(), -r * Y}}));
      }
    }
    for (const Eigen::VectorXd& v : rate_vertices) {
      if (static_cast<std::size_t>(v.size()) != basis.dims() || !v.allFinite()) {
        ThrowInputError(kSource, "rate_vertices", "each must have " + std::to_string(basis.dims()) + " finite entries");
      }
      const Eigen::VectorXd rate = basis.RateDerivatives(rho, v);
      LmiExpression N = -YFormLyapunovBlock(problem, a, Y, BW, options.decay_rate, rate, lmi.Y);
      if (margin) N -= problem.Scaled(lmi.t, I);
      const std::string name = "synthesis at " + label + (v.size() > 0 ? ", " + RateLabel(v) : "");
      problem.AddLmi(name, N, margin ? 0.0 : 1.0, constant && samples.size() == 1 ? LmiRole::kRequired : role);
    }
  }
  if (margin) {
    AddMarginObjective(problem, lmi.t, 2.0 * largest + 2.0 * options.decay_rate + 1.0);
  }
  return lmi;
}

LmiExpression YFormLyapunovBlock(const LmiProblem& problem, const Eigen::MatrixXd& a, const LmiExpression& Y,
                                 const LmiExpression& BW, double decay, const Eigen::VectorXd& rate,
                                 const std::vector<VariableId>& Y_terms) {
  LmiExpression S = a * Y + Y * a.transpose() - BW - BW.Transposed() + (2.0 * decay) * Y;
  for (std::size_t k = 0; k < Y_terms.size(); ++k) {
    const double r = rate(static_cast<Eigen::Index>(k));
    if (r != 0.0) S -= r * problem.Var(Y_terms[k]);
  }
  return S;
}

}  // namespace lpv
