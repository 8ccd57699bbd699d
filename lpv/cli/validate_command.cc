// `lpv validate FILE [--json]`: loads an lpv-problem/1 file with every check
// of docs/formats.md (lpv::LoadProblemFile) and prints what it holds: the name,
// the parameters (range, nominal, rate bound, grid) or the simplex, the
// signals and each matrix's form and size.
//
// --json prints one object with the keys
//   "name", "source", "format", "scheduling" ("parameters" | "simplex"),
//   "parameters": [{"name", "unit", "min", "max", "nominal",
//                   "rate": "unbounded" | 0 | nu | [lo, hi], "grid": [...],
//                   "grid_given": bool}],
//   "simplex": {"vertices": N, "rate": "unbounded" | nu}   (polytopes only),
//   "states", "disturbances", "inputs", "outputs": [{"name", "unit"}],
//   "form": {"A": "constant" | "polynomial" | "polytopic" | "gridded", ...},
//   "matrices": {"A": {"form", "rows", "cols", and "terms" (monomials),
//                      "degree", "vertices" or "grid_points" by form}, ...}.
// An lpv-nonlinear/1 file (lpv/falsify/nonlinear_problem_file.h) prints its
// states, parameters, f and the linearisation at the nominal point (--json:
// "valid", "format", "name", "parameters", "states", "f",
// "linearisation_at_nominal").
// An lpv-plant/1 file (lpv/model/plant_file.h) prints its signals with
// units and limits, tables and f (--json: "valid", "format", "name",
// "parameters", "states", "inputs", "outputs" [{"name", "unit", "min",
// "max"}], "constants", "tables" [{"name", "axes", "points",
// "extrapolation"}], "f").
// An lpv-gain-table/1 file prints its grid, signal counts and nodes (--json:
// "valid", "format", "name", "version", "grid": [{"name", "unit",
// "points"}], "states", "inputs", "references", "nodes"); an lpv-campaign/1
// file its scenario and runs (--json: "valid", "format", "name", "scenario",
// "runs", "transitions", "monte_carlo", "faults", "criteria"), its model
// and table loaded and matched as `lpv campaign` does.
// Any other lpv format (results, evidence) is named as such and refused.
// A malformed file throws lpv::InputError (exit status 2, message on stderr).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "lpv/campaign/campaign.h"
#include "lpv/cli/commands.h"
#include "lpv/cli/option_parser.h"
#include "lpv/core/error.h"
#include "lpv/core/input_file.h"
#include "lpv/core/internal/json_text.h"
#include "lpv/falsify/nonlinear_problem_file.h"
#include "lpv/model/plant_file.h"
#include "lpv/model/problem_file.h"
#include "lpv/schedule/gain_table.h"

namespace lpv::cli {

namespace {

using Json = nlohmann::ordered_json;

struct ValidateArgs {
  std::string path;
  bool json = false;
};

ValidateArgs ParseValidateArgs(const Args& args) {
  const ParsedOptions options(args, Command("validate"));
  options.RequirePositional(1, "FILE");
  ValidateArgs parsed;
  parsed.path = options.positional()[0];
  parsed.json = options.Flag("--json");
  return parsed;
}

std::vector<std::string> ParameterNames(const LpvModel& model) {
  return model.parameters().Names();
}

Json RateJson(const RateBound& rate) {
  switch (rate.kind()) {
    case RateBoundKind::kUnbounded:
      return "unbounded";
    case RateBoundKind::kZero:
      return 0;
    case RateBoundKind::kSymmetric:
      return rate.upper();
    case RateBoundKind::kInterval:
      break;
  }
  return Json::array({rate.lower(), rate.upper()});
}

Json SignalsJson(const SignalList& signals) {
  Json list = Json::array();
  for (const Signal& s : signals.signals()) list.push_back({{"name", s.name}, {"unit", s.unit}});
  return list;
}

std::string SignalsText(const SignalList& signals) {
  if (signals.empty()) return "-";
  std::string text;
  for (const Signal& s : signals.signals()) {
    if (!text.empty()) text += ", ";
    text += s.name + (s.unit.empty() ? "" : " [" + s.unit + "]");
  }
  return text;
}

std::string ListText(const std::vector<double>& values) {
  std::string text = "[";
  for (std::size_t i = 0; i < values.size(); ++i) text += (i ? ", " : "") + FormatNumber(values[i]);
  return text + "]";
}

// The matrices the model has, in file order.
std::vector<std::pair<std::string, const ParameterMatrix*>> Matrices(const LpvModel& m) {
  std::vector<std::pair<std::string, const ParameterMatrix*>> list = {{"A", &m.a()}};
  if (m.has_b()) list.emplace_back("B", &m.b());
  if (m.has_c()) list.emplace_back("C", &m.c());
  if (m.has_d()) list.emplace_back("D", &m.d());
  if (m.has_bu()) list.emplace_back("Bu", &m.bu());
  if (m.has_du()) list.emplace_back("Du", &m.du());
  return list;
}

std::vector<std::string> TermNames(const ParameterMatrix& matrix,
                                   const std::vector<std::string>& names) {
  std::vector<std::string> terms;
  for (const PolynomialTerm& t : matrix.terms()) terms.push_back(MonomialName(t.exponents, names));
  return terms;
}

Json MatrixJson(const ParameterMatrix& matrix, const std::vector<std::string>& names) {
  Json j = {{"form", FormName(matrix.form())}, {"rows", matrix.rows()}, {"cols", matrix.cols()}};
  switch (matrix.form()) {
    case ParameterMatrix::Form::kConstant:
      break;
    case ParameterMatrix::Form::kPolynomial:
      j["terms"] = TermNames(matrix, names);
      j["degree"] = matrix.Degree();
      break;
    case ParameterMatrix::Form::kPolytopic:
      j["vertices"] = matrix.n_vertices();
      break;
    case ParameterMatrix::Form::kGridded:
      j["grid_points"] = matrix.matrices().size();
      break;
  }
  return j;
}

std::string MatrixText(const ParameterMatrix& matrix, const std::vector<std::string>& names) {
  std::string text = std::to_string(matrix.rows()) + "x" + std::to_string(matrix.cols()) + " " +
                     FormName(matrix.form());
  switch (matrix.form()) {
    case ParameterMatrix::Form::kConstant:
      break;
    case ParameterMatrix::Form::kPolynomial: {
      std::string terms;
      for (const std::string& t : TermNames(matrix, names))
        terms += (terms.empty() ? "" : ", ") + t;
      text += " (degree " + std::to_string(matrix.Degree()) + "; terms " + terms + ")";
      break;
    }
    case ParameterMatrix::Form::kPolytopic:
      text += " (" + std::to_string(matrix.n_vertices()) + " vertices)";
      break;
    case ParameterMatrix::Form::kGridded:
      text += " (" + std::to_string(matrix.matrices().size()) + " grid points)";
      break;
  }
  return text;
}

void PrintJson(const LpvProblem& problem, std::ostream& out) {
  const LpvModel& m = problem.model;
  const std::vector<std::string> names = ParameterNames(m);
  Json j;
  j["name"] = m.name();
  j["source"] = problem.source;
  j["format"] = "lpv-problem/1";
  const bool simplex = m.scheduling() == LpvModel::Scheduling::kSimplex;
  j["scheduling"] = simplex ? "simplex" : "parameters";
  Json parameters = Json::array();
  for (const Parameter& p : m.parameters().parameters()) {
    parameters.push_back({{"name", p.name()},
                          {"unit", p.unit()},
                          {"min", p.min()},
                          {"max", p.max()},
                          {"nominal", p.nominal()},
                          {"rate", RateJson(p.rate())},
                          {"grid", p.grid()},
                          {"grid_given", p.has_grid()}});
  }
  j["parameters"] = parameters;
  if (simplex) j["simplex"] = {{"vertices", m.n_vertices()}, {"rate", RateJson(m.simplex_rate())}};
  j["states"] = SignalsJson(m.states());
  j["disturbances"] = SignalsJson(m.disturbances());
  j["inputs"] = SignalsJson(m.inputs());
  j["outputs"] = SignalsJson(m.outputs());
  Json forms = Json::object();
  Json matrices = Json::object();
  for (const auto& [field, matrix] : Matrices(m)) {
    forms[field] = FormName(matrix->form());
    matrices[field] = MatrixJson(*matrix, names);
  }
  j["form"] = forms;
  j["matrices"] = matrices;
  out << j.dump() << "\n";
}

void PrintText(const LpvProblem& problem, std::ostream& out) {
  const LpvModel& m = problem.model;
  const std::vector<std::string> names = ParameterNames(m);
  out << "problem: " << m.name() << "\n";
  out << "source: " << problem.source << " (lpv-problem/1, valid)\n";
  if (m.scheduling() == LpvModel::Scheduling::kSimplex) {
    out << "scheduling: unit simplex with " << m.n_vertices() << " vertices, rate "
        << m.simplex_rate().ToString() << "\n";
  } else if (m.parameters().empty()) {
    out << "scheduling: none (all matrices constant)\n";
  } else {
    out << "parameters (" << m.parameters().size() << "):\n";
    for (const Parameter& p : m.parameters().parameters()) {
      out << "  " << p.name() << (p.unit().empty() ? "" : " [" + p.unit() + "]") << ": range ["
          << FormatNumber(p.min()) << ", " << FormatNumber(p.max()) << "], nominal "
          << FormatNumber(p.nominal()) << ", rate " << p.rate().ToString() << ", grid "
          << ListText(p.grid()) << (p.has_grid() ? "" : " (default)") << "\n";
    }
  }
  out << "states (" << m.n_states() << "): " << SignalsText(m.states()) << "\n";
  out << "disturbances (" << m.n_disturbances() << "): " << SignalsText(m.disturbances()) << "\n";
  out << "inputs (" << m.n_inputs() << "): " << SignalsText(m.inputs()) << "\n";
  out << "outputs (" << m.n_outputs() << "): " << SignalsText(m.outputs()) << "\n";
  out << "matrices:\n";
  for (const auto& [field, matrix] : Matrices(m)) {
    out << "  " << field << ": " << MatrixText(*matrix, names) << "\n";
  }
}

}  // namespace

// An lpv-nonlinear/1 file: its parameters, states, f and linearisation at
// the nominal point.
int ValidateNonlinear(const NonlinearProblem& p, bool json) {
  const Eigen::MatrixXd a = p.linearisation->Evaluate(p.parameters.empty() ? Eigen::VectorXd() : p.parameters.Nominal());
  std::vector<std::string> f;
  std::vector<std::string> variables = p.states;
  for (const std::string& q : p.parameters.Names()) variables.push_back(q);
  for (const std::string& u : p.inputs) variables.push_back(u);
  for (const std::string& c : p.constant_names) variables.push_back(c);
  for (const Expression& e : p.f) f.push_back(e.ToString(variables));
  if (json) {
    nlohmann::ordered_json j;
    j["valid"] = true;
    j["format"] = "lpv-nonlinear/1";
    j["name"] = p.name;
    j["parameters"] = p.parameters.Names();
    j["states"] = p.states;
    j["inputs"] = p.inputs;
    j["f"] = f;
    std::vector<std::vector<double>> rows;
    for (Eigen::Index r = 0; r < a.rows(); ++r) {
      rows.emplace_back();
      for (Eigen::Index c = 0; c < a.cols(); ++c) rows.back().push_back(a(r, c));
    }
    j["linearisation_at_nominal"] = rows;
    std::cout << j.dump() << "\n";
    return 0;
  }
  if (p.inputs.empty()) {
    std::cout << "valid lpv-nonlinear/1 '" << p.name << "': " << p.states.size() << " states, " << p.parameters.size()
              << " parameters; x' = f(x, rho) with f(0, rho) = 0; linearisation at the nominal point:\n" << a << "\n";
  } else {
    std::cout << "valid lpv-nonlinear/1 '" << p.name << "': " << p.states.size() << " states, " << p.parameters.size()
              << " parameters, " << p.inputs.size()
              << " inputs (an open-loop plant); x' = f(x, rho, u) with f(0, rho, 0) = 0; df/dx at the nominal point:\n"
              << a << "\n";
  }
  return 0;
}

// An lpv-plant/1 file: its signals, tables and f (every check of
// ParsePlantFile).
int ValidatePlant(const NonlinearPlant& p, bool json) {
  const std::vector<std::string> variables = p.Variables();
  const auto bound = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); };
  const auto signals = [&](const std::vector<PlantVariable>& list) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const PlantVariable& v : list) {
      out.push_back({{"name", v.name}, {"unit", v.unit}, {"min", bound(v.min)}, {"max", bound(v.max)}});
    }
    return out;
  };
  if (json) {
    nlohmann::ordered_json j;
    j["valid"] = true;
    j["format"] = "lpv-plant/1";
    j["name"] = p.name;
    j["parameters"] = p.parameters.Names();
    j["states"] = signals(p.states);
    j["inputs"] = signals(p.inputs);
    nlohmann::ordered_json outputs = nlohmann::ordered_json::array();
    for (const PlantOutput& o : p.outputs) outputs.push_back({{"name", o.name}, {"unit", o.unit}});
    j["outputs"] = outputs;
    j["constants"] = p.constant_names;
    nlohmann::ordered_json tables = nlohmann::ordered_json::array();
    for (const LookupTablePtr& t : p.tables) {
      std::vector<std::size_t> points;
      for (std::size_t k = 0; k < t->dims(); ++k) points.push_back(t->breakpoints(k).size());
      tables.push_back({{"name", t->name()}, {"axes", t->dims()}, {"points", points},
                        {"extrapolation", t->extrapolation() == LookupTable::Extrapolation::kLinear ? "linear" : "clamp"}});
    }
    j["tables"] = tables;
    std::vector<std::string> f;
    for (const Expression& e : p.f) f.push_back(e.ToString(variables));
    j["f"] = f;
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::cout << "valid lpv-plant/1 '" << p.name << "': " << p.n_states() << " states, " << p.n_inputs() << " inputs, "
            << p.n_outputs() << " outputs, " << p.parameters.size() << " parameters, " << p.constant_names.size()
            << " constants, " << p.tables.size() << " tables\n";
  const auto print = [](const char* what, const std::vector<PlantVariable>& list) {
    for (const PlantVariable& v : list) {
      std::cout << "  " << what << " " << v.name << (v.unit.empty() ? "" : " [" + v.unit + "]");
      if (std::isfinite(v.min) || std::isfinite(v.max)) std::cout << " in [" << v.min << ", " << v.max << "]";
      std::cout << "\n";
    }
  };
  print("state", p.states);
  print("input", p.inputs);
  for (const PlantOutput& o : p.outputs) std::cout << "  output " << o.name << (o.unit.empty() ? "" : " [" + o.unit + "]") << "\n";
  for (const LookupTablePtr& t : p.tables) {
    std::cout << "  table " << t->name() << ":";
    for (std::size_t k = 0; k < t->dims(); ++k) std::cout << (k == 0 ? " " : " x ") << t->breakpoints(k).size();
    std::cout << " breakpoints, "
              << (t->extrapolation() == LookupTable::Extrapolation::kLinear ? "linear" : "clamped")
              << " extrapolation\n";
  }
  return 0;
}

// An lpv-gain-table/1 file: its grid, signals and nodes (every check of
// GainTable::FromJson).
int ValidateGainTable(const GainTable& t, bool json) {
  const std::size_t n = t.n_states(), m = t.n_inputs(), p = t.n_references();
  if (json) {
    nlohmann::ordered_json j;
    j["valid"] = true;
    j["format"] = "lpv-gain-table/1";
    j["name"] = t.name();
    j["version"] = t.version();
    nlohmann::ordered_json axes = nlohmann::ordered_json::array();
    for (const GridAxis& a : t.grid().axes()) axes.push_back({{"name", a.name}, {"unit", a.unit}, {"points", a.points}});
    j["grid"] = axes;
    j["states"] = n;
    j["inputs"] = m;
    j["references"] = p;
    j["nodes"] = t.nodes().size();
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::cout << "valid lpv-gain-table/1 '" << t.name() << "' version " << t.version() << ": " << t.nodes().size()
            << " nodes, K " << m << " x " << n << (p > 0 ? ", Kr " + std::to_string(m) + " x " + std::to_string(p) : "")
            << "\n";
  for (const GridAxis& a : t.grid().axes()) {
    std::cout << "  axis " << a.name << (a.unit.empty() ? "" : " [" + a.unit + "]") << ": " << a.points.size()
              << " points from " << a.points.front() << " to " << a.points.back() << "\n";
  }
  return 0;
}

// An lpv-campaign/1 file: every check of ParseCampaign (a model scenario's
// model and table are loaded and matched too).
int ValidateCampaign(const Campaign& c, bool json) {
  std::size_t kinds[3] = {0, 0, 0};
  for (const CampaignRun& r : c.runs) {
    kinds[r.kind == "transition" ? 0 : r.kind == "monte_carlo" ? 1 : 2] += 1;
  }
  if (json) {
    nlohmann::ordered_json j;
    j["valid"] = true;
    j["format"] = "lpv-campaign/1";
    j["name"] = c.name;
    j["scenario"] = c.scenario;
    j["runs"] = c.runs.size();
    j["transitions"] = kinds[0];
    j["monte_carlo"] = kinds[1];
    j["faults"] = kinds[2];
    j["criteria"] = c.criteria;
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::cout << "valid lpv-campaign/1 '" << c.name << "' (" << c.scenario << " scenario): " << c.runs.size()
            << " runs (" << kinds[0] << " transitions, " << kinds[1] << " Monte Carlo, " << kinds[2]
            << " faults), " << c.criteria.size() << " pass criteria, dt " << c.dt << " s, duration " << c.duration
            << " s\n";
  return 0;
}

// The "format" of a document, or "" (the problem loader then says what is
// wrong with it).
std::string FormatTag(const std::string& text, const std::string& source) {
  const nlohmann::json doc = internal::ParseJsonText(text, source);
  if (!doc.is_object()) return "";
  const auto it = doc.find("format");
  return it != doc.end() && it->is_string() ? it->get<std::string>() : "";
}

int RunValidate(const Args& args) {
  const ValidateArgs parsed = ParseValidateArgs(args);
  const std::string text = ReadInputFile(parsed.path, "problem file");
  const std::string format = FormatTag(text, parsed.path);
  if (format == "lpv-nonlinear/1") return ValidateNonlinear(ParseNonlinearProblem(text, parsed.path), parsed.json);
  if (format == "lpv-plant/1") return ValidatePlant(ParsePlantFile(text, parsed.path), parsed.json);
  if (format == "lpv-gain-table/1") return ValidateGainTable(GainTable::FromJson(text, parsed.path), parsed.json);
  if (format == "lpv-campaign/1") {
    const std::string base = std::filesystem::path(parsed.path).parent_path().string();
    return ValidateCampaign(ParseCampaign(text, parsed.path, base), parsed.json);
  }
  const LpvProblem problem = ParseProblem(text, parsed.path);
  if (parsed.json) {
    PrintJson(problem, std::cout);
  } else {
    PrintText(problem, std::cout);
  }
  return 0;
}

}  // namespace lpv::cli
