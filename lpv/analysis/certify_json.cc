#include "lpv/analysis/certify_json.h"

#include <cmath>

namespace lpv {

nlohmann::ordered_json NumberOrNull(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

namespace {

using Json = nlohmann::ordered_json;

Json PointJson(const FrozenPointReport& p) {
  Json j;
  j["label"] = p.label;
  if (!p.weights.empty()) {
    // A point of a polytope: its support only (vertex numbers from 1).
    Json weights = Json::array();
    for (const auto& [i, w] : p.weights) weights.push_back({{"vertex", i + 1}, {"weight", w}});
    j["weights"] = weights;
  } else {
    j["rho"] = VectorJson(p.rho);
  }
  j["spectral_abscissa"] = NumberOrNull(p.spectral_abscissa);
  j["min_damping"] = NumberOrNull(p.min_damping);
  Json modes = Json::array();
  for (const Mode& m : p.modes) {
    modes.push_back({{"re", NumberOrNull(m.eigenvalue.real())},
                     {"im", NumberOrNull(m.eigenvalue.imag())},
                     {"damping", NumberOrNull(m.damping)},
                     {"natural_frequency", NumberOrNull(m.natural_frequency)}});
  }
  j["modes"] = modes;
  return j;
}

}  // namespace

Json MatrixJson(const Eigen::MatrixXd& m) {
  Json rows = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    Json row = Json::array();
    for (Eigen::Index k = 0; k < m.cols(); ++k) row.push_back(m(i, k));
    rows.push_back(row);
  }
  return rows;
}

Json VectorJson(const Eigen::VectorXd& v) {
  Json list = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) list.push_back(v(i));
  return list;
}

Json CertificateJson(const LyapunovBasis& basis, const std::vector<Eigen::MatrixXd>& P) {
  Json certificate;
  certificate["basis"] = basis.exponents;
  if (!basis.functions.empty()) {
    Json functions = Json::array();
    for (const BasisFunction& f : basis.functions) functions.push_back(f.text);
    certificate["functions"] = functions;  // terms after the monomials, in the parameters' units
    if (basis.mix.size() > 0) {
      // The terms are phi = mix f + shift (conditioned combinations).
      certificate["mix"] = MatrixJson(basis.mix);
      certificate["shift"] = VectorJson(basis.shift);
      // The same P as coefficients of 1 and of each f_i, for reading.
      Json user = Json::array();
      for (const Eigen::MatrixXd& m : basis.UserForm(P)) user.push_back(MatrixJson(m));
      certificate["P_user_form"] = user;
    }
  }
  certificate["offset"] = VectorJson(basis.offset);
  certificate["scale"] = VectorJson(basis.scale);
  Json matrices = Json::array();
  for (const Eigen::MatrixXd& m : P) matrices.push_back(MatrixJson(m));
  certificate["P"] = matrices;
  return certificate;
}

Json ScalingJson(const ProblemScaling& scaling) {
  Json j;
  j["time_scale"] = scaling.time_scale;
  j["state_scale"] = VectorJson(scaling.state_scale);
  j["reference_rate"] = scaling.reference_rate;
  return j;
}

Json CertifyReportJson(const CertifyReport& report, double decay) {
  Json j;
  j["verdict"] = VerdictName(report.verdict);
  j["certified_decay_rate"] = report.certified_decay_rate;
  j["scale_free_margin"] = report.scale_free_margin;
  j["margin"] = report.margin;
  j["frozen"] = report.frozen.stable ? "stable" : "unstable";
  j["guarantee"] = CertificateGuaranteeName(report.guarantee);
  j["lyapunov"] = report.lyapunov.ToString();
  j["decay"] = decay;
  j["marginal"] = report.marginal;
  j["condition_ratio"] = NumberOrNull(report.condition_ratio);
  if (report.marginal) j["marginal_decay_rate"] = report.marginal_decay_rate;
  j["scaling"] = ScalingJson(report.scaling);
  j["p_min"] = report.p_min;
  j["p_max"] = report.p_max;
  j["lmi_margin"] = NumberOrNull(report.lmi_margin);
  j["rounds"] = report.rounds;
  j["solves"] = report.solves;
  j["solver"] = report.solver;
  j["solver_status"] = SolverStatusName(report.solver_status);
  j["solve_seconds"] = report.solve_seconds;
  j["samples"] = report.samples.size();
  if (report.bernstein_coefficients > 0) j["bernstein_coefficients"] = report.bernstein_coefficients;
  Json rates = Json::array();
  for (const Eigen::VectorXd& v : report.rate_vertices) rates.push_back(VectorJson(v));
  j["rate_vertices"] = rates;
  Json ws;
  ws["outcome"] = report.whole_set.cells > 0 ? WholeSetOutcomeName(report.whole_set.outcome) : "not run";
  ws["cells"] = report.whole_set.cells;
  ws["certified_cells"] = report.whole_set.certified_cells;
  ws["summary"] = report.whole_set.summary;
  j["whole_set"] = ws;
  Json frozen;
  frozen["points"] = report.frozen.points;
  frozen["subdivisions"] = report.frozen.subdivisions;
  frozen["worst_abscissa"] = PointJson(report.frozen.worst_abscissa);
  frozen["worst_damping"] = PointJson(report.frozen.worst_damping);
  Json nodes = Json::array();
  for (const FrozenPointReport& p : report.frozen.nodes) nodes.push_back(PointJson(p));
  frozen["nodes"] = nodes;
  Json unstable = Json::array();
  for (const FrozenPointReport& p : report.frozen.unstable) unstable.push_back(p.label);
  frozen["unstable"] = unstable;
  frozen["unstable_points"] = report.frozen.unstable_points;
  j["frozen_check"] = frozen;
  if (report.verdict == Verdict::kFeasible || report.marginal) {
    j["certificate"] = CertificateJson(report.basis, report.P);
    if (report.has_rate_slack) {
      Json q = Json::array(), z = Json::array(), x = Json::array();
      for (const Eigen::MatrixXd& m : report.rate_slack.Q) q.push_back(MatrixJson(m));
      for (const Eigen::MatrixXd& m : report.rate_slack.Z) z.push_back(MatrixJson(m));
      for (const auto& xj : report.rate_slack.X) {
        Json row = Json::array();
        for (const Eigen::MatrixXd& m : xj) row.push_back(MatrixJson(m));
        x.push_back(row);
      }
      j["certificate"]["rate_slack"] = {{"nu", report.rate_slack.nu}, {"Q", q}, {"Z", z}, {"X", x}};
    }
  }
  if (report.verdict == Verdict::kInfeasible) {
    // What the certificate excludes: every P of the class (scaled to P >= I,
    // -Vdot >= I at the samples, in the scale-free form) with coefficients
    // of norm below this: every condition ratio below it.
    j["infeasibility_radius"] = NumberOrNull(report.lmi_verdict.certificate.certified_radius);
    if (!report.infeasibility_certificate.empty()) {
      // The certificate itself, of the feasibility form of the class at the
      // samples in the scaled problem (basis as for a P, no P).
      Json c = CertificateJson(report.basis, {});
      c.erase("P");
      Json z = Json::array();
      for (const Eigen::MatrixXd& m : report.infeasibility_certificate) z.push_back(MatrixJson(m));
      c["Z"] = z;
      j["infeasibility_certificate"] = c;
    }
  }
  if (!report.note.empty()) j["note"] = report.note;
  j["lmi_check"] = report.lmi_verdict.summary;
  j["summary"] = report.summary;
  return j;
}

}  // namespace lpv
