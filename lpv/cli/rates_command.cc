// `lpv rates FILE|PLANT [--table T.json] [--classes 'C1;C2;...'] [--nodes 0,0.5,1]
//  [--tol T] [--solver ipopt|csdp] [--csv FILE] [--json]`: for each Lyapunov class the
// largest certified rate bound, and the smallest rate bound at which the
// falsifier finds a destabilising schedule (lpv::RateBrackets). Classes are
// separated by ';' (basis functions contain commas); default constant,
// affine, poly:2. A registered plant (`lesson`) brackets the interpolated
// loop of its design table at --nodes; FILE
// with --table the closed loop A - Bu K of the file's plant and the gain
// table as the runtime interpolates it (as `lpv certify FILE --table`).
//
// --json prints "classes" [{"lyapunov", "certified" (the largest certified
// rate bound, a number, null when none), "rate_independent" (true when the
// class's verdict does not depend on the rate, a constant P: then every rate
// is certified, "certified" being the largest tried), "not_certified" (number
// or null), "evaluations"}],
// "falsified" (null when none found), "not_falsified", "growth_rate" (at the
// falsified rate), "trajectory" (its schedule's corners), "consistent",
// "falsify_history" [{"rate", "found", "growth_rate", "seconds"}],
// "summary". --csv writes the history of both searches: search, class,
// rate, outcome, value (margin or growth rate), seconds.
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "lpv/analysis/closed_loop.h"
#include "lpv/schedule/gain_table.h"
#include "lpv/cli/certify_support.h"
#include "lpv/cli/commands.h"
#include "lpv/cli/number_parsing.h"
#include "lpv/cli/option_parser.h"
#include "lpv/cli/output_path.h"
#include "lpv/core/error.h"
#include "lpv/falsify/rate_brackets.h"
#include "lpv/model/problem_file.h"
#include "lpv/plant/plant_workflows.h"

namespace lpv::cli {

namespace {

const std::string& Usage() {
  static const std::string usage = UsageText(Command("rates"));
  return usage;
}

std::vector<LyapunovClass> ParseClasses(const std::string& text) {
  std::vector<LyapunovClass> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = text.find(';', start);
    const std::string item = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    out.push_back(LyapunovClass::Parse(item, "rates --classes"));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

void WriteHistory(const std::string& path, const RateBracketReport& r) {
  std::ofstream out(path);
  if (!out) ThrowInputError(path, "--csv", "cannot be written");
  out.precision(12);
  out << "search,class,rate,outcome,value,seconds\n";
  for (const SearchResult& s : r.certified) {
    for (const SearchEvaluation& e : s.history) {
      out << "certify," << s.best.lyapunov.ToString() << "," << e.value << "," << VerdictName(e.verdict) << ","
          << e.margin << "," << e.seconds << "\n";
    }
  }
  for (const FalsifyEvaluation& e : r.falsify_history) {
    out << "falsify,," << e.rate << "," << (e.found ? "found" : "not_found") << "," << e.growth_rate << ","
        << e.seconds << "\n";
  }
  if (!out) ThrowInputError(path, "--csv", "write failed");
}

}  // namespace

int RunRates(const Args& args) {
  const ParsedOptions parsed(args, Command("rates"));
  parsed.RequirePositional(1, "FILE or PLANT");
  CheckOutputOptions(parsed, {"--csv"});
  RateBracketOptions options;
  options.progress = StderrProgress(parsed, "rates");
  if (auto text = parsed.Text("--classes")) options.classes = ParseClasses(*text);
  options.search.tolerance = parsed.Number("--tol").value_or(options.search.tolerance);
  options.tolerance = std::max(options.tolerance, options.search.tolerance);
  const std::string solver_name = parsed.Text("--solver").value_or("ipopt");
  std::unique_ptr<LmiSolver> solver = MakeNamedSolver(solver_name);
  const std::string subject = parsed.positional()[0];
  RateBracketReport r;
  std::string name = subject;
  const RegisteredPlant* plant = FindPlant(subject);
  if (plant && parsed.Has("--table")) {
    throw UsageError{"--table applies to a FILE only\n" + Usage()};
  }
  if (plant) {
    const std::vector<double> nodes = ParsePlantNodes(parsed, *plant, "rates " + plant->name);
    r = PlantRateBrackets(*plant, plant->design_table(nodes), plant->default_rate, *solver, options);
    name = "the " + plant->design_name;
  } else {
    if (parsed.Has("--nodes")) {
      throw UsageError{"--nodes applies to registered plants (" + PlantNameList() + ") only\n" + Usage()};
    }
    const LpvProblem problem = LoadProblemFile(subject);
    if (auto table_path = parsed.Text("--table")) {
      const GainTable table = GainTable::Load(*table_path);
      const MatrixFunctionPtr closed = ClosedLoopFunction(problem.model, table, subject);
      r = RateBrackets(*closed, problem.model.parameters(), *solver, options);
      name = "'" + problem.model.name() + "' with table " + *table_path;
    } else {
      r = RateBracketsModel(problem.model, *solver, options);
      name = "'" + problem.model.name() + "'";
    }
  }
  if (auto csv = parsed.Text("--csv")) WriteHistory(*csv, r);
  if (parsed.Flag("--json")) {
    using Json = nlohmann::ordered_json;
    Json j;
    Json classes = Json::array();
    for (const SearchResult& s : r.certified) {
      Json c;
      c["lyapunov"] = s.best.lyapunov.ToString();
      // A number or null, always (issue 24 item 9): a constant P certified
      // at every rate reports the largest rate tried and rate_independent.
      c["certified"] = s.has_certified ? Json(s.certified) : Json(nullptr);
      c["rate_independent"] = s.has_certified && s.rate_independent;
      c["not_certified"] = s.has_not_certified ? Json(s.not_certified) : Json(nullptr);
      c["evaluations"] = s.evaluations;
      classes.push_back(c);
    }
    j["classes"] = classes;
    j["falsified"] = r.has_falsified ? Json(r.falsified) : Json(nullptr);
    j["not_falsified"] = r.has_not_falsified ? Json(r.not_falsified) : Json(nullptr);
    j["growth_rate"] = r.has_falsified ? Json(r.falsified_report.growth_rate) : Json(nullptr);
    Json trajectory = Json::array();
    for (Eigen::Index k = 0; r.has_falsified && k < r.falsified_report.trajectory.rows(); ++k) {
      const Eigen::VectorXd row = r.falsified_report.trajectory.row(k).transpose();
      trajectory.push_back(std::vector<double>(row.data(), row.data() + row.size()));
    }
    j["trajectory"] = trajectory;
    j["consistent"] = r.consistent;
    Json history = Json::array();
    for (const FalsifyEvaluation& e : r.falsify_history) {
      history.push_back({{"rate", e.rate}, {"found", e.found}, {"growth_rate", e.growth_rate}, {"seconds", e.seconds}});
    }
    j["falsify_history"] = history;
    j["summary"] = r.summary;
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::cout << "rates of " << name << ": " << r.summary << "\n";
  for (const SearchResult& s : r.certified) std::cout << "  " << s.best.lyapunov.ToString() << ": " << s.summary << "\n";
  if (r.has_falsified) std::cout << "  falsifying schedule: " << r.falsified_report.summary << "\n";
  return 0;
}

}  // namespace lpv::cli
