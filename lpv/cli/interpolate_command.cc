// `lpv interpolate FILE --table T.json [--lyapunov C] [--decay A]
//  [--subdivisions S] [--samples Q] [--no-falsify] [--table-out OUT.json]
//  [--solver ipopt|csdp] [--json]`: stability-preserving interpolation of a
// gain table for an lpv-problem/1 plant with Bu (lpv::InterpolateTable):
// nodal Lyapunov matrices Y_c with W_c = K_c Y_c found by an LMI, K = W Y^-1
// tabulated on the node axes refined S times, and both the given table
// (plain linear interpolation of K) and the refined one certified as the
// runtime interpolates them, with their dense frozen checks and (unless
// --no-falsify) the falsifier's worst periodic schedule at the file's rates.
// --table-out writes the refined table (for the runtime, and for `lpv certify
// FILE --table OUT.json`) when it is certified.
//
// --json prints "verdict" (the refined table's certificate), "level"
// ("rate-bounded", "frozen" or "none"), "lmi_check", "lmi_form" ("margin",
// "feasibility" or null), "lmi_margin" (null unless the margin form's),
// "nodes" {"given", "refined"}, "node_deviation", "largest_gain" {"given",
// "refined"} (refined entries null without a refined table), and for
// "plain" and "preserved" (the latter only with a refined table):
// {"verdict", "margin", "guarantee", "frozen_stable", "worst_abscissa",
// "worst_point", "falsified", "growth_rate" (these two unless
// --no-falsify), "summary"}, then "solves", "summary", "file", "table".
// "stability_preserving", "findings" (what was and was not shown), "table_out"
// and "written". --table-out writes the refined table only when it is
// stability-preserving (its loop certified over the whole set at the file's
// rates); otherwise nothing is written and the exit status is 3.
// Exit status 0 when the command ran (and wrote what --table-out asked
// for); 3 when --table-out was given and no certified table could be
// written; 2 for bad usage or input.
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "lpv/analysis/certify_json.h"
#include "lpv/cli/certify_support.h"
#include "lpv/cli/commands.h"
#include "lpv/cli/option_parser.h"
#include "lpv/cli/output_path.h"
#include "lpv/core/error.h"
#include "lpv/model/problem_file.h"
#include "lpv/synthesis/gain_interpolation.h"

namespace lpv::cli {

namespace {

const std::string& Usage() {
  static const std::string usage = UsageText(Command("interpolate"));
  return usage;
}

nlohmann::ordered_json LoopJson(const CertifyReport& c, bool falsified, const FalsifyReport& f) {
  nlohmann::ordered_json j;
  j["verdict"] = VerdictName(c.verdict);
  j["margin"] = c.margin;
  j["guarantee"] = CertificateGuaranteeName(c.guarantee);
  j["frozen_stable"] = c.frozen.stable;
  j["worst_abscissa"] = c.frozen.worst_abscissa.spectral_abscissa;
  j["worst_point"] = VectorJson(c.frozen.worst_abscissa.rho);
  if (falsified) {
    j["falsified"] = f.found;
    j["growth_rate"] = f.growth_rate;
  }
  j["summary"] = c.summary;
  return j;
}

void PrintLoop(const char* name, const CertifyReport& c, bool falsified, const FalsifyReport& f) {
  std::cout << "  " << name << ": " << VerdictName(c.verdict) << " (" << CertificateGuaranteeName(c.guarantee)
            << "); frozen " << (c.frozen.stable ? "stable" : "UNSTABLE") << ", worst abscissa "
            << FormatNumber(c.frozen.worst_abscissa.spectral_abscissa) << " 1/s at " << c.frozen.worst_abscissa.label;
  if (falsified) {
    std::cout << "; falsifier: "
              << (f.found ? "destabilising schedule, growth " + FormatNumber(f.growth_rate) + " 1/s (CVODE)"
                          : "none found (best growth " + FormatNumber(f.growth_rate) + " 1/s)");
  }
  std::cout << "\n";
}

}  // namespace

int RunInterpolate(const Args& args) {
  const ParsedOptions parsed(args, Command("interpolate"));
  parsed.RequirePositional(1, "FILE");
  const std::optional<std::string> table_path = parsed.Text("--table");
  if (!table_path) throw UsageError{std::string("--table T.json is required\n") + Usage()};
  InterpolationOptions options;
  options.falsifier.progress = StderrProgress(parsed, "interpolate");
  if (auto c = parsed.Text("--lyapunov")) options.certify.lyapunov = LyapunovClass::Parse(*c, "interpolate --lyapunov");
  options.decay_rate = parsed.Number("--decay").value_or(0.0);
  options.table_subdivisions = static_cast<int>(parsed.Integer("--subdivisions").value_or(options.table_subdivisions));
  options.cell_samples = static_cast<int>(parsed.Integer("--samples").value_or(options.cell_samples));
  options.falsify = !parsed.Flag("--no-falsify");
  std::unique_ptr<LmiSolver> solver = MakeNamedSolver(parsed.Text("--solver").value_or("ipopt"));
  const std::string file = parsed.positional()[0];
  const LpvProblem problem = LoadProblemFile(file);
  const GainTable table = GainTable::Load(*table_path);
  const std::optional<std::string> table_out = parsed.Text("--table-out");
  if (table_out) CheckOutputPath(*table_out, "--table-out");
  const InterpolationReport r = InterpolateTable(problem.model, table, *solver, options);
  // Only a refined table certified over the whole set at the stated rates is
  // written: a table under that name is a claim.
  const bool write = table_out && r.stability_preserving;
  if (write) r.table->Save(*table_out);
  if (parsed.Flag("--json")) {
    nlohmann::ordered_json j;
    j["verdict"] = VerdictName(r.verdict);
    j["level"] = InterpolationLevelName(r.level);
    j["lmi_check"] = r.lmi_verdict.summary;
    j["lmi_form"] = r.lmi_form.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(r.lmi_form);
    j["lmi_margin"] = r.lmi_form == "margin" ? nlohmann::ordered_json(r.lmi_margin) : nlohmann::ordered_json(nullptr);
    const nlohmann::ordered_json none(nullptr);
    j["nodes"] = {{"given", table.grid().size()}, {"refined", r.table ? nlohmann::ordered_json(r.table->grid().size()) : none}};
    j["node_deviation"] = r.table ? nlohmann::ordered_json(r.node_deviation) : none;
    j["largest_gain"] = {{"given", r.largest_gain_given},
                         {"refined", r.table ? nlohmann::ordered_json(r.largest_gain_refined) : none}};
    j["plain"] = LoopJson(r.plain, r.falsified, r.plain_falsify);
    if (r.table) j["preserved"] = LoopJson(r.preserved, r.falsified, r.preserved_falsify);
    j["stability_preserving"] = r.stability_preserving;
    j["findings"] = r.findings;
    j["table_out"] = table_out ? nlohmann::ordered_json(*table_out) : none;
    j["written"] = write;
    j["solves"] = r.solves;
    j["summary"] = r.summary;
    j["file"] = file;
    j["table"] = *table_path;
    std::cout << j.dump() << "\n";
    return table_out && !write ? kExitNotCertified : 0;
  }
  std::cout << "interpolate '" << problem.model.name() << "' with table " << *table_path << ": "
            << VerdictName(r.verdict) << "\n  nodal Y: " << InterpolationLevelName(r.level) << " ("
            << r.lmi_verdict.summary << ")\n";
  PrintLoop("plain linear interpolation of K", r.plain, r.falsified, r.plain_falsify);
  if (r.table) {
    std::cout << "  refined K = W Y^-1 at " << r.table->grid().size() << " nodes (node gains kept to "
              << FormatNumber(r.node_deviation) << "; largest ||K|| " << FormatNumber(r.largest_gain_refined)
              << ", given " << FormatNumber(r.largest_gain_given) << ")\n";
    PrintLoop(r.stability_preserving ? "stability-preserving interpolation" : "refined table (NOT certified)",
              r.preserved, r.falsified, r.preserved_falsify);
  }
  std::cout << "  shown and not shown:\n";
  for (const std::string& f : r.findings) std::cout << "    - " << f << "\n";
  if (write) std::cout << "  wrote the stability-preserving table to " << *table_out << "\n";
  if (table_out && !write) {
    std::cerr << "lpv interpolate: " << *table_out
              << " not written: the refined table is not certified over the whole set at the stated rates\n";
    return kExitNotCertified;
  }
  return 0;
}

}  // namespace lpv::cli
