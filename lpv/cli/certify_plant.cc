// `lpv certify PLANT [--nodes LIST | --table T.json] [--rate NU]
//  [--lyapunov C] [--no-search] [certify options] [--json]` for a registered
// plant (lpv/plant/registered_plant.h; `lesson`: the lesson's example, §4.1,
// §5.1, §6): the plant's design table at the nodes (or the user's table over
// the same plant), the true interpolated closed loop A(rho) - Bu(rho) K(rho)
// (K interpolated as the runtime does, cross terms included), certified over
// the envelope at |rho'| <= rate (default the plant's rate bound), for each
// Lyapunov class (constant, affine, poly:2 unless --lyapunov names one),
// with the largest certified rate of each class (lpv::Search, unless
// --no-search), the frozen modes at the nodes and the loop-at-input margins
// (lpv::CertifyPlantTable).
#include <cmath>
#include <iostream>
#include <optional>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "lpv/analysis/certify.h"
#include "lpv/analysis/certify_json.h"
#include "lpv/analysis/closed_loop.h"
#include "lpv/core/error.h"
#include "lpv/core/text_table.h"
#include "lpv/analysis/evidence.h"
#include "lpv/analysis/search.h"
#include "lpv/analysis/table_certification.h"
#include "lpv/analysis/table_loop_certification.h"
#include "lpv/cli/certify_support.h"
#include "lpv/cli/number_parsing.h"
#include "lpv/plant/plant_workflows.h"

namespace lpv::cli {

namespace {

using Json = nlohmann::ordered_json;

}  // namespace

int RunCertifyPlant(const ParsedOptions& parsed, const Args& args, const RegisteredPlant& plant) {
  const std::string source = "certify " + plant.name;
  std::vector<double> nodes = ParsePlantNodes(parsed, plant, source);
  const double rate = parsed.Number("--rate").value_or(plant.default_rate);
  const CertifySetup setup = ParseCertifySetup(parsed);
  if (setup.options.box_conditions == CertifyOptions::BoxConditions::kPolya) {
    throw UsageError{"--whole-set polya needs a polynomial A; the loop of " + plant.description +
                     " (with an interpolated gain table) is certified by the cell refinement"};
  }
  std::vector<LyapunovClass> classes;
  if (parsed.Has("--lyapunov")) {
    classes.push_back(setup.options.lyapunov);
  } else {
    for (const char* c : {"constant", "affine", "poly:2"}) classes.push_back(LyapunovClass::Parse(c));
  }
  const bool search = !parsed.Flag("--no-search");

  // The plant's design table at the nodes, or a table of the user's over
  // the same plant (as `lpv simulate PLANT --table`).
  std::optional<GainTable> given;
  if (auto path = parsed.Text("--table")) {
    if (parsed.Has("--nodes")) throw UsageError{"--nodes and --table exclude each other (the table has its nodes)"};
    given = GainTable::Load(*path);
    nodes = PlantTableNodes(plant, *given, *path);
  }
  const GainTable table = given ? *given : plant.design_table(nodes);
  const ParameterSet parameters = plant.parameters(rate, nodes);
  std::unique_ptr<LmiSolver> solver = MakeNamedSolver(setup.solver);
  TableLoopCertificationOptions loop_options;
  loop_options.certify = setup.options;
  loop_options.classes = classes;
  loop_options.search_rates = search;
  const TableLoopCertificationReport loop = CertifyPlantTable(plant, table, rate, *solver, loop_options);
  const std::vector<TableLoopClassResult>& results = loop.classes;
  const TableMarginReport& margins = loop.margins;
  const CertifyReport& first = results.front().report;
  if (auto dir = parsed.Text("--evidence")) {
    // The package records the first class's certificate at the rate bound.
    EvidenceRequest request;
    request.command = CommandLine("certify", args);
    request.subject = plant.name;
    request.files.push_back({"table.json", table.ToJson()});
    request.settings = {{"solver", first.solver}};
    request.subject_data = {{"nodes", nodes}, {"rate", rate}};
    CertifyOptions options = setup.options;
    options.lyapunov = first.lyapunov;
    WriteEvidence(*dir, request, first, options, parameters, first.axes, 0);
  }

  if (parsed.Flag("--json")) {
    Json j;
    j["problem"] = plant.name;
    j["nodes"] = nodes;
    j["rate"] = rate;
    j["verdict"] = VerdictName(first.verdict);
    j["margin"] = first.margin;
    j["frozen"] = first.frozen.stable ? "stable" : "unstable";
    Json list = Json::array();
    for (const TableLoopClassResult& r : results) {
      Json c;
      c["lyapunov"] = r.report.lyapunov.ToString();
      c["verdict"] = VerdictName(r.report.verdict);
      c["margin"] = r.report.margin;
      c["guarantee"] = CertificateGuaranteeName(r.report.guarantee);
      c["certified_decay_rate"] = r.report.certified_decay_rate;
      c["seconds"] = r.report.solve_seconds;
      if (r.searched) {
        c["max_rate"] = r.search.has_certified ? Json(r.search.certified) : Json(nullptr);
        c["bracket"] = Json::array({r.search.has_certified ? Json(r.search.certified) : Json(nullptr),
                                    r.search.has_not_certified ? Json(r.search.not_certified) : Json(nullptr)});
        c["evaluations"] = r.search.evaluations;
        c["rate_independent"] = r.search.rate_independent;
      }
      list.push_back(c);
    }
    j["classes"] = list;
    Json node_list = Json::array();
    for (std::size_t i = 0; i < first.frozen.nodes.size(); ++i) {
      const FrozenPointReport& p = first.frozen.nodes[i];
      Json n;
      n["rho"] = p.rho(0);
      n["damping"] = p.min_damping;
      n["natural_frequency"] = p.modes.front().natural_frequency;
      n["spectral_abscissa"] = p.spectral_abscissa;
      if (i < margins.nodes.size()) {
        n["gain_margin"] = NumberOrNull(margins.nodes[i].margins[0].gain_margin);
        n["phase_margin_deg"] = NumberOrNull(margins.nodes[i].margins[0].phase_margin_deg);
        n["margins"] = LoopMarginsJson(margins.nodes[i].margins[0]);
      }
      node_list.push_back(n);
    }
    j["node_modes"] = node_list;
    j["loop_margins"] = TableMarginJson(margins);
    j["certificate"] = CertifyReportJson(first, setup.options.decay_rate);
    std::cout << j.dump() << "\n";
    return 0;
  }

  std::cout << source << ": nodes";
  for (double n : nodes) std::cout << " " << n;
  std::cout << ", |" << parameters[0].name() << "'| <= " << rate << " 1/s, " << parameters[0].name() << " in ["
            << parameters[0].min() << ", " << parameters[0].max() << "]\n"
            << "  closed loop A(rho) - Bu(rho) K(rho), K interpolated over the nodes as the runtime does\n";
  std::ostringstream at;
  at << "at |rho'| <= " << rate;
  std::cout << loop.FullReport(at.str());
  return 0;
}

}  // namespace lpv::cli
