// `lpv certify FILE [--lyapunov constant|affine|poly:G|basis:F1,F2,...] [--decay A]
//  [--condition-bound K] [--solver ipopt|csdp] [--max-cells N] [--polya D]
//  [--table TABLE.json] [--evidence DIR] [--json]`:
// stability of dx/dt = A(rho) x over the whole parameter set of an
// lpv-problem/1 file at the file's rate bounds (lpv::CertifyModel); with
// --table, of the interpolated closed loop A - Bu K with the gain table's K
// (lpv::ClosedLoopFunction), plus the loop-at-input margins.
//
// Prints a report for people (verdict, guarantee, margin, frozen check,
// worst frozen points, LMI rounds); --json prints lpv::CertifyReportJson
// (keys "verdict", "margin", "frozen", ... as docs/formats.md lists).
// Exit status 0 whatever the verdict; 2 for bad usage or input.
#include <cmath>
#include <iostream>
#include <optional>
#include <memory>
#include <string>

#include "lpv/analysis/certify.h"
#include "lpv/analysis/certify_json.h"
#include "lpv/analysis/closed_loop.h"
#include "lpv/analysis/evidence.h"
#include "lpv/analysis/table_certification.h"
#include "lpv/core/input_file.h"
#include "lpv/cli/certify_support.h"
#include "lpv/cli/commands.h"
#include "lpv/cli/option_parser.h"
#include "lpv/cli/output_path.h"
#include "lpv/model/problem_file.h"
#include "lpv/schedule/gain_table.h"

namespace lpv::cli {

namespace {

const std::string& Usage() {
  static const std::string usage = UsageText(Command("certify"));
  return usage;
}

}  // namespace

int RunCertify(const Args& args) {
  // --quiet: certify prints no progress; accepted, as every long-running
  // command accepts it, so that scripts can pass it to all of them.
  const ParsedOptions parsed(args, Command("certify"));
  parsed.RequirePositional(1, "FILE");
  CheckOutputOptions(parsed, {}, {"--evidence"});
  if (const RegisteredPlant* plant = FindPlant(parsed.positional()[0])) return RunCertifyPlant(parsed, args, *plant);
  for (const char* plant_only : {"--nodes", "--rate", "--no-search"}) {
    if (parsed.Has(plant_only) || parsed.Flag(plant_only)) {
      throw UsageError{std::string(plant_only) + " is only for registered plants (" + PlantNameList() +
                       ", as 'lpv certify lesson') (" + Usage() + ")"};
    }
  }
  const CertifySetup setup = ParseCertifySetup(parsed);
  const std::string& path = parsed.positional()[0];
  const std::string bytes = ReadInputFile(path, "problem file");
  const LpvProblem problem = ParseProblem(bytes, path);
  std::unique_ptr<LmiSolver> solver = MakeNamedSolver(setup.solver);
  // With --table: the interpolated closed loop A - Bu K of the model and the
  // gain table, K evaluated as the runtime does (§5.1).
  const std::optional<std::string> table_path = parsed.Text("--table");
  std::string table_bytes;
  std::optional<TableMarginReport> margins;
  CertifyReport report;
  if (table_path) {
    if (setup.options.box_conditions == CertifyOptions::BoxConditions::kPolya) {
      throw UsageError{"--whole-set polya needs a polynomial A: a loop with a gain table (piecewise multilinear K) "
                       "is certified by the cell refinement"};
    }
    const TableLoop loop = LoadTableLoop(problem.model, path, *table_path);
    table_bytes = loop.bytes;
    report = Certify(*loop.closed, problem.model.parameters(), *solver, setup.options);
    const std::vector<std::string> names = problem.model.parameters().Names();
    const std::size_t d = problem.model.parameters().size();
    margins = AnalyseTableMargins(*MakeFunction(problem.model.a(), d), *MakeFunction(problem.model.bu(), d),
                                  *loop.gain, report.axes, names, setup.options.frozen);
  } else {
    report = CertifyModel(problem.model, *solver, setup.options);
  }
  if (auto dir = parsed.Text("--evidence")) {
    EvidenceRequest request;
    request.command = CommandLine("certify", args);
    request.subject = table_path ? "file+table" : "file";
    request.files.push_back({"model.json", bytes});
    if (table_path) request.files.push_back({"table.json", table_bytes});
    request.settings = {{"solver", report.solver}};
    request.subject_data = {{"path", path}, {"name", problem.model.name()}};
    WriteEvidence(*dir, request, report, setup.options, problem.model.parameters(), report.axes,
                  problem.model.n_vertices());
  }
  if (parsed.Flag("--json")) {
    nlohmann::ordered_json j = CertifyReportJson(report, setup.options.decay_rate);
    j["file"] = parsed.positional()[0];
    j["name"] = problem.model.name();
    if (margins) {
      j["table"] = *table_path;
      j["loop_margins"] = TableMarginJson(*margins);
      nlohmann::ordered_json nodes = nlohmann::ordered_json::array();
      for (const MarginPoint& p : margins->nodes) {
        nlohmann::ordered_json channels = nlohmann::ordered_json::array();
        for (const LoopMargins& m : p.margins) channels.push_back(LoopMarginsJson(m));
        nodes.push_back({{"at", p.label}, {"inputs", channels}});
      }
      j["loop_margins"]["nodes"] = nodes;
    }
    std::cout << j.dump() << "\n";
  } else {
    PrintCertifyReport(std::cout, problem.model.name() + (table_path ? " with table " + *table_path : ""), report,
                       setup.options.decay_rate);
    if (margins) {
      std::cout << "  " << TableMarginLine(*margins) << "\n";
      for (const MarginPoint& p : margins->nodes) {
        for (std::size_t i = 0; i < p.margins.size(); ++i) {
          std::cout << "    at " << p.label << ", input " << i << ": " << ChannelMarginText(p.margins[i]) << "\n";
        }
      }
    }
  }
  return 0;
}

}  // namespace lpv::cli
