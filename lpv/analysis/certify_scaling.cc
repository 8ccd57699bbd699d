#include "lpv/analysis/certify_scaling.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "lpv/analysis/sample_points.h"
#include "lpv/core/error.h"

namespace lpv {

namespace {

void ScaleFrozenPoint(double sigma, FrozenPointReport* p) {
  p->spectral_abscissa *= sigma;
  for (Mode& m : p->modes) {
    m.eigenvalue *= sigma;
    m.natural_frequency *= sigma;
  }
}

void ScaleFrozen(double sigma, FrozenAnalysis* f) {
  for (FrozenPointReport& p : f->nodes) ScaleFrozenPoint(sigma, &p);
  for (FrozenPointReport& p : f->unstable) ScaleFrozenPoint(sigma, &p);
  ScaleFrozenPoint(sigma, &f->worst_abscissa);
  ScaleFrozenPoint(sigma, &f->worst_damping);
}

std::string Plural(long n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

void WriteSummary(const CertifyReport& r, double resolution, CertifyReport* out) {
  std::ostringstream s;
  s << VerdictName(r.verdict) << (r.marginal ? " (marginal" : " (") << (r.marginal ? ", " : "")
    << (r.method.empty() ? r.lyapunov.ToString() + " P" : r.method) << ", "
    << CertificateGuaranteeName(r.guarantee) << ")";
  if (r.verdict == Verdict::kFeasible) {
    s << ": certified decay rate " << FormatNumber(r.certified_decay_rate) << " 1/s (scale-free "
      << FormatNumber(r.scale_free_margin) << "), margin " << FormatNumber(r.margin);
  } else if (r.marginal && !r.note.empty()) {
    s << ": " << r.note;
  } else if (r.marginal) {
    s << ": a Lyapunov function passed the whole-set check (decay rate " << FormatNumber(r.marginal_decay_rate)
      << " 1/s) but its condition ratio " << FormatNumber(r.condition_ratio) << " is above the resolution "
      << FormatNumber(resolution)
      << " of the infeasibility certificates: stable by a relative margin below 1/" << FormatNumber(resolution)
      << ", which double precision cannot tell from the boundary";
  } else if (r.verdict == Verdict::kInfeasible) {
    s << ": " << (r.note.empty() ? "" : r.note + ": ") << r.lmi_verdict.summary;
  } else if (!r.note.empty()) {
    s << ": " << r.note;
  }
  s << "; frozen " << (r.frozen.stable ? "stable" : "unstable") << " at " << r.frozen.points << " points; "
    << Plural(r.rounds, "round") << ", " << Plural(r.solves, "solve");
  out->summary = s.str();
}

}  // namespace

CertifyOptions ScaledCertifyOptions(const CertifyOptions& options, const ProblemScaling& scaling) {
  CertifyOptions scaled = options;
  scaled.decay_rate = options.decay_rate / scaling.time_scale;
  return scaled;
}

LpvModel ScaledStabilityModel(const LpvModel& model, const ProblemScaling& scaling) {
  const Eigen::Index n = static_cast<Eigen::Index>(model.n_states());
  const Eigen::VectorXd d = scaling.StateScale(n);
  const Eigen::VectorXd left = d.cwiseInverse() / scaling.time_scale;
  LpvModelData data;
  data.name = model.name();
  data.a = ScaleRowsAndColumns(model.a(), left, d);
  if (model.has_bu()) {
    data.bu = ScaleRowsAndColumns(model.bu(), left, Eigen::VectorXd::Ones(model.bu().cols()));
    data.inputs = model.inputs();
  }
  data.states = model.states();
  if (model.scheduling() == LpvModel::Scheduling::kSimplex) {
    if (model.simplex_rate().bounded()) data.simplex_rate = ScaleRate(model.simplex_rate(), scaling.time_scale);
  } else {
    data.parameters = ScaleRates(model.parameters(), scaling.time_scale);
  }
  return LpvModel(std::move(data), "scaled model '" + model.name() + "'");
}

ProblemScaling FunctionScaling(const MatrixFunction& A, const std::vector<Eigen::VectorXd>& points, bool balance) {
  std::vector<Eigen::MatrixXd> samples;
  samples.reserve(points.size());
  for (const Eigen::VectorXd& rho : points) samples.push_back(A.Evaluate(rho));
  return ComputeProblemScaling(samples, balance);
}

ProblemScaling ModelScaling(const LpvModel& model, const std::vector<std::vector<double>>& axes) {
  const ParameterMatrix& a = model.a();
  if (a.form() == ParameterMatrix::Form::kConstant) return ComputeProblemScaling({a.matrices().front()});
  if (a.form() == ParameterMatrix::Form::kPolytopic) return ComputeProblemScaling(a.matrices());
  std::vector<Eigen::MatrixXd> samples;
  for (const Eigen::VectorXd& rho : ProductPoints(axes)) samples.push_back(a.Evaluate(rho));
  for (const Eigen::VectorXd& rho : BoxCorners(model.parameters())) samples.push_back(a.Evaluate(rho));
  return ComputeProblemScaling(samples);
}

double LyapunovScalarNorm(const std::vector<Eigen::MatrixXd>& P) {
  // Relative to the largest entry, so that no square overflows.
  double top = 0.0;
  for (const Eigen::MatrixXd& p : P) top = std::max(top, p.cwiseAbs().maxCoeff());
  if (!(top > 0.0) || !std::isfinite(top)) return top;
  double sum = 0.0;
  for (const Eigen::MatrixXd& p : P) {
    for (Eigen::Index i = 0; i < p.rows(); ++i) {
      for (Eigen::Index j = i; j < p.cols(); ++j) sum += (p(i, j) / top) * (p(i, j) / top);
    }
  }
  return top * std::sqrt(sum);
}

void FinishCertifyReport(const ProblemScaling& scaling, const CertifyOptions& options, CertifyReport* r) {
  const double sigma = scaling.time_scale;
  const double resolution = options.verdict.min_certified_radius;
  r->scaling = scaling;
  r->condition_ratio = std::numeric_limits<double>::quiet_NaN();
  // A verified P above the normalisation P <= I (the feasibility form's
  // P >= I) is divided by its largest eigenvalue over the set, so that every
  // report has lambda_max(P) <= 1: P, the margin and p_min scale together
  // (the bounds rounded down, so that they stay rigorous), the decay rate and
  // the condition ratio do not change. The margin form's P (lambda_max at 1
  // up to the solver's tolerance) is left as it is.
  if (r->verdict == Verdict::kFeasible && r->p_max > 1.0 + 1e-6 && std::isfinite(r->p_max)) {
    const double factor = 1.0 / r->p_max;
    auto down = [](double x) { return std::nextafter(x, -std::numeric_limits<double>::infinity()); };
    {
      for (Eigen::MatrixXd& p : r->P) p *= factor;
      for (Eigen::MatrixXd& q : r->rate_slack.Q) q *= factor;
      for (Eigen::MatrixXd& z : r->rate_slack.Z) z *= factor;
      for (auto& xj : r->rate_slack.X) {
        for (Eigen::MatrixXd& x : xj) x *= factor;
      }
      r->margin = down(r->margin * factor);
      r->p_min = down(r->p_min * factor);
      r->p_max = 1.0;
      r->whole_set.margin = down(r->whole_set.margin * factor);
      r->whole_set.p_min = down(r->whole_set.p_min * factor);
      r->whole_set.p_max = 1.0;
    }
  }
  // The figures of a verified P, in the scaled problem: margin and the decay
  // rate there are in units of sigma.
  if (r->verdict == Verdict::kFeasible) {
    const double floor = std::min(r->p_min, r->margin);
    r->condition_ratio = floor > 0.0 ? LyapunovScalarNorm(r->P) / floor : std::numeric_limits<double>::infinity();
    const double decay = sigma * (options.decay_rate / sigma + r->margin / (2.0 * r->p_max));
    if (!(r->condition_ratio < resolution) && !r->lyapunov_equation) {
      r->marginal = true;
      r->marginal_decay_rate = decay;
      r->verdict = Verdict::kUnknown;
    } else {
      r->margin *= sigma;
      r->certified_decay_rate = decay;
    }
  }
  if (r->verdict != Verdict::kFeasible) {
    r->margin = 0.0;
    r->certified_decay_rate = 0.0;
    if (!r->marginal) {
      r->p_min = 0.0;
      r->p_max = 0.0;
    }
  }
  r->scale_free_margin = scaling.reference_rate > 0.0 ? r->certified_decay_rate / scaling.reference_rate : 0.0;
  // Back to the original problem.
  for (Eigen::MatrixXd& p : r->P) p = scaling.ToOriginalLyapunov(p);
  if (r->has_rate_slack) {
    r->rate_slack.nu *= sigma;
    // X_j, Q bound rates of change of P: like P in the states, and rates.
    for (Eigen::MatrixXd& q : r->rate_slack.Q) q = scaling.ToOriginalLyapunov(q);
    for (Eigen::MatrixXd& z : r->rate_slack.Z) z = scaling.ToOriginalLyapunov(z);
    for (auto& xj : r->rate_slack.X) {
      for (Eigen::MatrixXd& x : xj) x = scaling.ToOriginalLyapunov(x);
    }
  }
  for (Eigen::VectorXd& v : r->rate_vertices) v *= sigma;
  if (std::isfinite(r->lmi_margin)) r->lmi_margin *= sigma;
  ScaleFrozen(sigma, &r->frozen);
  WholeSetCheck& w = r->whole_set;
  if (w.cells > 0) {
    w.margin *= sigma;
    w.smallest_centre_value *= sigma;
    for (std::size_t k = 0; k < w.violation_values.size(); ++k) {
      // M's values are rates; P's (no rate vertex) are not.
      if (k < w.violation_rates.size() && w.violation_rates[k].size() > 0) w.violation_values[k] *= sigma;
    }
    for (Eigen::VectorXd& v : w.violation_rates) v *= sigma;
    if (w.outcome == WholeSetCheck::Outcome::kCertified) {
      w.summary = "certified over the whole box: " + Plural(w.cells, "cell") + ", margin >= " +
                  FormatNumber(w.margin) + ", P >= " + FormatNumber(w.p_min) + " I";
    }
  }
  WriteSummary(*r, resolution, r);
}

void RewriteCertifySummary(const CertifyOptions& options, CertifyReport* report) {
  WriteSummary(*report, options.verdict.min_certified_radius, report);
}

}  // namespace lpv
