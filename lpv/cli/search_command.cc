// `lpv search FILE --over rate|rate:NAME|range:NAME|decay [--tol T]
//  [--max-evaluations N] [--lyapunov ...] [--decay A] [--condition-bound K]
//  [--solver ipopt|csdp] [--max-cells N] [--table TABLE.json] [--json]`: the
// largest value for which `lpv certify` is feasible (lpv::SearchModel), as a
// bracket [certified, not certified]; with --table, of the closed loop
// A - Bu K with the table's K as the runtime interpolates it (lpv::Search),
// as `lpv certify FILE --table` certifies it.
//
// --json prints "max" (the certified end, null when none), "bracket"
// ([certified or null, not certified or null]), "evaluations", "over",
// "lyapunov", "history" ([{value, verdict, margin, seconds}]), "summary",
// "file", "table" (with --table) and "certificate" (lpv::CertifyReportJson at
// the certified end).
// Exit status 0 whatever the outcome; 2 for bad usage or input.
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "lpv/analysis/certify_json.h"
#include "lpv/analysis/search.h"
#include "lpv/cli/certify_support.h"
#include "lpv/cli/commands.h"
#include "lpv/cli/option_parser.h"
#include "lpv/cli/output_path.h"
#include "lpv/model/problem_file.h"

namespace lpv::cli {

namespace {

const std::string& Usage() {
  static const std::string usage = UsageText(Command("search"));
  return usage;
}

}  // namespace

int RunSearch(const Args& args) {
  const ParsedOptions parsed(args, Command("search"));
  parsed.RequirePositional(1, "FILE");
  const std::optional<std::string> over = parsed.Text("--over");
  if (!over) throw UsageError{std::string("missing --over (") + Usage() + ")"};
  const SearchTarget target = SearchTarget::Parse(*over, "command line");
  const CertifySetup setup = ParseCertifySetup(parsed);
  SearchOptions options;
  options.progress = StderrProgress(parsed, "search");
  options.certify = setup.options;
  if (auto v = parsed.Number("--tol")) options.tolerance = *v;
  if (auto v = parsed.Integer("--max-evaluations")) options.max_evaluations = static_cast<int>(*v);
  options.warm_start = !parsed.Flag("--no-warm-start");
  if (target.kind == SearchTarget::Kind::kDecay && parsed.Has("--decay")) {
    throw UsageError{"--decay cannot be given with --over decay"};
  }
  const LpvProblem problem = LoadProblemFile(parsed.positional()[0]);
  std::unique_ptr<LmiSolver> solver = MakeNamedSolver(setup.solver);
  // With --table: the closed loop A - Bu K with the table's K as the runtime
  // interpolates it, as `lpv certify --table` certifies it.
  const std::optional<std::string> table_path = parsed.Text("--table");
  SearchResult result;
  if (table_path) {
    if (setup.options.box_conditions == CertifyOptions::BoxConditions::kPolya) {
      throw UsageError{"--whole-set polya needs a polynomial A: a loop with a gain table (piecewise multilinear K) "
                       "is certified by the cell refinement"};
    }
    const TableLoop loop = LoadTableLoop(problem.model, parsed.positional()[0], *table_path);
    result = Search(*loop.closed, problem.model.parameters(), *solver, target, options);
  } else {
    result = SearchModel(problem.model, *solver, target, options);
  }

  if (parsed.Flag("--json")) {
    using Json = nlohmann::ordered_json;
    Json j;
    j["max"] = result.has_certified ? Json(result.certified) : Json(nullptr);
    j["bracket"] = Json::array({result.has_certified ? Json(result.certified) : Json(nullptr),
                                result.has_not_certified ? Json(result.not_certified) : Json(nullptr)});
    j["evaluations"] = result.evaluations;
    j["solves"] = result.solves;
    j["rate_independent"] = result.rate_independent;
    j["over"] = target.ToString();
    j["lyapunov"] = setup.options.lyapunov.ToString();
    Json history = Json::array();
    for (const SearchEvaluation& e : result.history) {
      history.push_back({{"value", e.value}, {"verdict", VerdictName(e.verdict)}, {"margin", e.margin},
                         {"seconds", e.seconds}, {"solves", e.solves}});
    }
    j["history"] = history;
    j["summary"] = result.summary;
    j["file"] = parsed.positional()[0];
    if (table_path) j["table"] = *table_path;
    j["certificate"] = CertifyReportJson(result.best, result.best.verdict == Verdict::kFeasible &&
                                                          target.kind == SearchTarget::Kind::kDecay
                                                      ? result.certified
                                                      : setup.options.decay_rate);
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::cout << "search '" << problem.model.name() << (table_path ? "' with table '" + *table_path : std::string()) << "' over " << target.ToString() << " ("
            << setup.options.lyapunov.ToString() << " P): " << result.summary << "\n";
  if (result.has_certified) {
    std::cout << "  largest certified: " << result.certified << "\n";
  } else {
    std::cout << "  no value tried was certified\n";
  }
  if (result.has_not_certified) {
    std::cout << "  smallest not certified: " << result.not_certified << "\n";
  }
  for (const SearchEvaluation& e : result.history) {
    std::cout << "    " << e.value << ": " << VerdictName(e.verdict) << " (" << e.seconds << " s)\n";
  }
  return 0;
}

}  // namespace lpv::cli
