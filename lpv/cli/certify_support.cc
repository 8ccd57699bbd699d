#include "lpv/cli/certify_support.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "lpv/analysis/closed_loop.h"
#include "lpv/cli/number_parsing.h"
#include "lpv/core/error.h"
#include "lpv/core/input_file.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/ipopt_solver.h"

namespace lpv::cli {

namespace {

std::string Fixed(double x, int digits = 4) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*g", digits, x);
  return buffer;
}

void PrintPoint(std::ostream& out, const char* what, const FrozenPointReport& p) {
  out << "  " << what << ": " << p.label << ": spectral abscissa " << Fixed(p.spectral_abscissa)
      << " 1/s, min damping " << Fixed(p.min_damping) << "\n";
}

}  // namespace

CertifySetup ParseCertifySetup(const ParsedOptions& parsed) {
  CertifySetup setup;
  if (auto text = parsed.Text("--lyapunov")) {
    setup.options.lyapunov = LyapunovClass::Parse(*text, "command line");
  }
  if (auto v = parsed.Number("--decay")) setup.options.decay_rate = *v;
  if (auto v = parsed.Number("--condition-bound")) setup.options.condition_bound = *v;
  if (auto v = parsed.Integer("--max-cells")) setup.options.whole_set.max_cells = *v;
  if (auto v = parsed.Integer("--polya")) setup.options.polya_order = static_cast<int>(*v);
  if (auto v = parsed.Integer("--max-scalars")) setup.options.max_lmi_scalars = *v;
  if (parsed.Flag("--no-nested")) setup.options.nested_classes = false;
  if (auto text = parsed.Text("--whole-set")) {
    if (*text == "polya") {
      setup.options.box_conditions = CertifyOptions::BoxConditions::kPolya;
    } else if (*text != "refinement") {
      throw UsageError{"--whole-set must be refinement or polya (got '" + *text + "')"};
    }
  }
  if (auto text = parsed.Text("--rate-term")) {
    if (*text == "vertices") {
      setup.options.simplex_rate_term = CertifyOptions::SimplexRateTerm::kVertices;
    } else if (*text == "slack") {
      setup.options.simplex_rate_term = CertifyOptions::SimplexRateTerm::kSlack;
    } else if (*text != "auto") {
      throw UsageError{"--rate-term must be auto, vertices or slack (got '" + *text + "')"};
    }
  }
  if (auto text = parsed.Text("--solver")) {
    if (*text != "ipopt" && *text != "csdp") {
      throw UsageError{"--solver must be ipopt or csdp (got '" + *text + "')"};
    }
    setup.solver = *text;
  }
  return setup;
}

std::string CommandLine(const std::string& command, const Args& args) {
  std::string line = "lpv " + command;
  for (const std::string& a : args) line += " " + a;
  return line;
}

TableLoop LoadTableLoop(const LpvModel& model, const std::string& model_path, const std::string& table_path) {
  TableLoop loop;
  loop.bytes = ReadInputFile(table_path, "gain table file");
  loop.table = std::make_shared<const GainTable>(GainTable::FromJson(loop.bytes, table_path));
  loop.closed = ClosedLoopFunction(model, *loop.table, model_path);
  loop.gain = GainFunction(*loop.table);
  return loop;
}

std::unique_ptr<LmiSolver> MakeNamedSolver(const std::string& name) {
  if (name == "ipopt") return MakeIpoptSolver();
  if (name == "csdp") return MakeCsdpSolver();
  throw UsageError{"unknown solver '" + name + "' (ipopt or csdp)"};
}

namespace {

nlohmann::ordered_json Finite(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

}  // namespace

nlohmann::ordered_json LoopMarginsJson(const LoopMargins& m) {
  return {{"closed_loop_stable", m.closed_loop_stable},
          {"open_loop_unstable_poles", m.open_loop_unstable_poles},
          {"gain_margin", Finite(m.gain_margin)},
          {"lower_gain_margin", m.lower_gain_margin},
          {"upper_gain_margin", Finite(m.upper_gain_margin)},
          {"lower_gain_margin_db", Finite(m.lower_gain_margin_db)},
          {"upper_gain_margin_db", Finite(m.upper_gain_margin_db)},
          {"gain_margin_frequency", m.gain_margin_frequency},
          {"phase_margin_deg", Finite(m.phase_margin_deg)},
          {"phase_margin_frequency", m.phase_margin_frequency},
          {"disk_margin", m.disk_margin},
          {"disk_lower_gain", m.disk_lower_gain},
          {"disk_upper_gain", Finite(m.disk_upper_gain)},
          {"disk_phase_margin_deg", m.disk_phase_margin_deg},
          {"disk_margin_frequency", Finite(m.disk_margin_frequency)}};
}

nlohmann::ordered_json TableMarginJson(const TableMarginReport& r) {
  return {{"min_gain_margin", Finite(r.min_gain_margin)},
          {"worst_gain_at", r.worst_gain.label},
          {"max_lower_gain_margin", r.max_lower_gain_margin},
          {"min_upper_gain_margin", Finite(r.min_upper_gain_margin)},
          {"min_phase_margin_deg", Finite(r.min_phase_margin_deg)},
          {"worst_phase_at", r.worst_phase.label},
          {"min_disk_margin", Finite(r.min_disk_margin)},
          {"worst_disk_at", r.worst_disk.label},
          {"unstable_points", r.unstable_points},
          {"points", r.points}};
}

void PrintCertifyReport(std::ostream& out, const std::string& name, const CertifyReport& report,
                        double decay) {
  out << "certify '" << name << "': " << VerdictName(report.verdict) << (report.marginal ? " (marginal)" : "")
      << "\n";
  out << "  Lyapunov class " << report.lyapunov.ToString() << " (" << report.basis.size()
      << " matrix term" << (report.basis.size() == 1 ? "" : "s") << "), decay rate " << decay
      << " 1/s, " << report.rate_vertices.size()
      << (report.rate_vertices.size() == 1 ? " rate vertex" : " rate vertices") << "\n";
  out << "  guarantee: " << CertificateGuaranteeName(report.guarantee) << " (" << report.method << ")\n";
  const bool balanced = !(report.scaling.state_scale.array() == 1.0).all();
  if (report.verdict == Verdict::kFeasible) {
    out << "  certified decay rate of |x|: " << Fixed(report.certified_decay_rate, 6) << " 1/s (scale-free "
        << Fixed(report.scale_free_margin, 6) << ": per unit of A's rate " << Fixed(report.scaling.reference_rate, 6)
        << " 1/s)\n";
    out << "  margin " << Fixed(report.margin, 6) << " 1/s (lambda_min of -(A'P + PA + 2aP + dP/dt), "
        << Fixed(report.p_min, 4) << " I <= P <= " << Fixed(report.p_max, 4) << " I"
        << (balanced ? ", in the balanced states z = D^-1 x" : "") << "), condition ratio "
        << Fixed(report.condition_ratio, 4) << "\n";
  }
  if (!report.note.empty()) out << "  " << (report.marginal ? "marginal: " : "note: ") << report.note << "\n";
  if (report.marginal && report.note.empty()) {
    out << "  marginal: a P passed the whole-set check (decay rate " << Fixed(report.marginal_decay_rate, 6)
        << " 1/s), but its condition ratio " << Fixed(report.condition_ratio, 4) << " is above the resolution "
        << Fixed(kStabilityResolution, 4) << " of the infeasibility certificates\n";
  }
  out << "  LMI: ";
  if (report.bernstein_coefficients > 0 && report.verdict != Verdict::kInfeasible) {
    out << report.bernstein_coefficients << " Bernstein coefficient conditions (no sampling)";
  } else {
    out << report.samples.size() << " sample point" << (report.samples.size() == 1 ? "" : "s");
  }
  out << ", " << report.rounds << " round" << (report.rounds == 1 ? "" : "s") << ", "
      << report.solves << " solve" << (report.solves == 1 ? "" : "s") << " (" << report.solver
      << ", " << Fixed(report.solve_seconds, 3) << " s)";
  // No margin when no LMI was solved (a constant A's Lyapunov equation).
  if (std::isfinite(report.lmi_margin)) out << ", last margin t* " << Fixed(report.lmi_margin, 6);
  out << "\n";
  out << "  LMI check: " << report.lmi_verdict.summary << "\n";
  if (report.whole_set.cells > 0) out << "  whole set: " << report.whole_set.summary << "\n";
  if (report.frozen.stable) {
    out << "  frozen: stable at all " << report.frozen.points << " points of the dense set\n";
  } else {
    out << "  frozen: UNSTABLE at " << report.frozen.unstable_points << " of the " << report.frozen.points
        << " points of the dense set\n";
  }
  PrintPoint(out, "worst abscissa", report.frozen.worst_abscissa);
  PrintPoint(out, "worst damping", report.frozen.worst_damping);
  // The modes at the nodes (eigenvalue, damping ratio, natural frequency).
  constexpr std::size_t kShownNodes = 12;
  for (std::size_t i = 0; i < report.frozen.nodes.size() && i < kShownNodes; ++i) {
    const FrozenPointReport& p = report.frozen.nodes[i];
    out << "  modes at " << p.label << ":";
    for (const Mode& m : p.modes) {
      if (m.eigenvalue.imag() < 0.0) continue;  // one of each conjugate pair
      out << " " << Fixed(m.eigenvalue.real());
      if (m.eigenvalue.imag() > 0.0) out << " +- " << Fixed(m.eigenvalue.imag()) << "i";
      out << " (zeta " << Fixed(m.damping, 3) << ", wn " << Fixed(m.natural_frequency) << " rad/s)";
    }
    out << "\n";
  }
  if (report.frozen.nodes.size() > kShownNodes) {
    out << "  (modes at " << report.frozen.nodes.size() - kShownNodes << " more nodes in --json)\n";
  }
}

std::vector<double> ParsePlantNodes(const ParsedOptions& parsed, const RegisteredPlant& plant,
                                    const std::string& command) {
  const std::optional<std::string> text = parsed.Text("--nodes");
  if (!text) return plant.default_nodes;
  std::vector<double> nodes = ParseNumberList(command, "--nodes", *text);
  plant.validate_nodes(nodes, command + ": --nodes '" + *text + "'");
  return nodes;
}

}  // namespace lpv::cli
