// `lpv trim PLANT.json [--trim-tol T] [--out MODEL.json] [--json]`: the trim family of an
// lpv-plant/1 file over its parameters' grid (lpv::TrimPlant with Ipopt):
// per node rho, the trim (x, u), the outputs y, the residual max |f|, the
// violation of the conditions and bounds, the iterations, the node it was
// warm-started from, and whether it converged. A node that did not converge
// is printed as such, never as a trim. --out writes the linearisation at
// the trims as a gridded lpv-problem/1 model with the trims
// (lpv::LinearisedProblemJson), only when every node converged: otherwise
// nothing is written and the exit status is 3.
//
// --json prints "plant", "parameters", "states", "inputs", "outputs"
// (names), "branch", "summary", "converged" (count), "nodes" [{"rho",
// "converged", "status", "x", "u", "y" (null entries when not converged),
// "residual", "violation", "iterations", "started_from" (a node index or
// null for the initial guess)}], and "out" (the path written, or null).
// Exit status 0 whenever the trims ran (also with nodes that did not
// converge, without --out); 3 when --out could not be written for want of
// trims; 2 for bad usage or input.
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lpv/cli/commands.h"
#include "lpv/cli/option_parser.h"
#include "lpv/cli/output_path.h"
#include "lpv/core/error.h"
#include "lpv/core/text_table.h"
#include "lpv/model/plant_file.h"
#include "lpv/trim/linearised_problem.h"
#include "lpv/trim/trim.h"

namespace lpv::cli {

namespace {

using Json = nlohmann::ordered_json;

Json Vector(const Eigen::VectorXd& v, bool valid) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(valid ? Json(v(i)) : Json(nullptr));
  return out;
}

std::vector<std::string> Names(const std::vector<PlantVariable>& list) {
  std::vector<std::string> out;
  for (const PlantVariable& v : list) out.push_back(v.name);
  return out;
}

}  // namespace

int RunTrim(const Args& args) {
  const ParsedOptions parsed(args, Command("trim"));
  parsed.RequirePositional(1, "PLANT.json");
  CheckOutputOptions(parsed, {"--out"});
  const NonlinearPlant plant = LoadPlantFile(parsed.positional()[0]);
  TrimOptions options;
  options.tolerance = parsed.Number("--trim-tol").value_or(options.tolerance);
  std::unique_ptr<NlpSolver> ipopt = MakeIpoptNlpSolver();
  const TrimReport r = TrimPlant(plant, *ipopt, options);
  // --out: the linearised model, only with a trim at every node.
  const std::optional<std::string> out = parsed.Text("--out");
  bool written = false;
  if (out && r.converged == r.nodes.size()) {
    const std::string text = LinearisedProblemJson(plant, r).dump(1) + "\n";
    std::ofstream file(*out, std::ios::binary | std::ios::trunc);
    file << text;
    file.close();
    if (!file) ThrowInputError(*out, "--out", "error while writing the model");
    written = true;
  }
  const int status = out && !written ? kExitNotCertified : 0;
  if (out && !written) {
    std::cerr << "lpv trim: " << *out << " not written: " << r.nodes.size() - r.converged << " of " << r.nodes.size()
              << " nodes have no trim\n";
  }
  if (parsed.Flag("--json")) {
    Json j;
    j["plant"] = plant.name;
    j["parameters"] = plant.parameters.Names();
    j["states"] = Names(plant.states);
    j["inputs"] = Names(plant.inputs);
    std::vector<std::string> outputs;
    for (const PlantOutput& o : plant.outputs) outputs.push_back(o.name);
    j["outputs"] = outputs;
    j["branch"] = r.branch;
    j["summary"] = r.summary;
    j["converged"] = r.converged;
    Json nodes = Json::array();
    for (const TrimNode& t : r.nodes) {
      nodes.push_back({{"rho", Vector(t.rho, true)}, {"converged", t.converged}, {"status", t.status},
                       {"x", Vector(t.x, t.converged)}, {"u", Vector(t.u, t.converged)},
                       {"y", Vector(t.y, t.converged)}, {"residual", t.residual}, {"violation", t.violation},
                       {"iterations", t.iterations},
                       {"started_from", t.started_from < 0 ? Json(nullptr) : Json(t.started_from)}});
    }
    j["nodes"] = nodes;
    j["out"] = written ? Json(*out) : Json(nullptr);
    std::cout << j.dump() << "\n";
    return status;
  }
  std::cout << "trim '" << plant.name << "': " << r.summary << "\n  " << r.branch << "\n";
  std::vector<std::string> header;
  for (const std::string& p : plant.parameters.Names()) header.push_back(p);
  for (const PlantVariable& v : plant.states) header.push_back(v.name);
  for (const PlantVariable& v : plant.inputs) header.push_back(v.name);
  for (const char* h : {"|f|", "iterations", "status"}) header.push_back(h);
  TextTable table(header);
  for (const TrimNode& t : r.nodes) {
    std::vector<std::string> row;
    for (Eigen::Index k = 0; k < t.rho.size(); ++k) row.push_back(TextTable::Number(t.rho(k)));
    for (Eigen::Index k = 0; k < t.x.size(); ++k) row.push_back(t.converged ? TextTable::Number(t.x(k)) : "-");
    for (Eigen::Index k = 0; k < t.u.size(); ++k) row.push_back(t.converged ? TextTable::Number(t.u(k)) : "-");
    row.push_back(TextTable::Number(t.residual, 2));
    row.push_back(std::to_string(t.iterations));
    row.push_back(t.status);
    table.AddRow(row);
  }
  table.Print(std::cout, "  ");
  if (written) std::cout << "Wrote " << *out << " (the linearisation at the trims, lpv-problem/1)\n";
  return status;
}

}  // namespace lpv::cli
