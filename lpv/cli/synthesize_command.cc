// `lpv synthesize FILE [--lyapunov C] [--decay A] [--effort MU] [--damping Z]
//  [--max-frequency W] [--l2] [--table-out T.json] [--solver ipopt|csdp] [--json]`: LPV state feedback u = -K(rho) x for an
// lpv-problem/1 file with Bu (lpv::SynthesizeModel): the synthesis LMI at
// the nodes, K tabulated there, a dense check of the design with P = Y^-1,
// and the certification of the loop the runtime will run (the table
// interpolated). `lpv synthesize PLANT` is a registered plant end to end
// (synthesize_plant.cc; `lesson`). --table-out writes the gain table for the runtime (and for
// `lpv certify FILE --table T.json`); --evidence DIR packages the
// tabulated loop's certificate with the model and the table (lpv verify DIR
// re-checks it). --l2 designs for the smallest bound
// on the induced L2 gain w -> z (z = C x + D w + Du u; the file's B and C,
// D and Du zero when absent) instead of the stability margin, and
// certifies the tabulated loop's gain (lpv::SynthesisOptions::l2).
//
// A polytopic model gets vertex gains K(alpha) = sum alpha_i K_i with a
// constant Y (lpv/synthesis/polytopic_synthesis.h; --polya D for a
// polytopic Bu) and no table.
//
// --json prints "verdict" (of the tabulated loop's certification), "K"
// ([{"rho": [...], "K": [[...]]}] per node; for a polytope [{"vertex": i,
// "alpha": [...], "K": [[...]]}] per vertex), "gain_function" (box models:
// {"Y": {...}, "W": {...}}, each {"basis", "offset", "scale", "P": [M_k]} as
// a certificate's, Y(rho) = sum_k phi_k(rho) M_k, likewise W, and K(rho) =
// W(rho) Y(rho)^-1), "margin" (the synthesis LMI's
// t*), "lmi_check", "dense_check" {"passed", "points", "worst_abscissa",
// "worst_margin", "worst_damping", "largest_frequency"}, "region" (with --damping or --max-frequency: "passed",
// "node_worst_damping", "node_largest_frequency", "table_worst_damping",
// "table_largest_frequency"), "closed_loop" (the certification's summary),
// "l2" (with --l2: "gamma_lmi" (min gamma at the nodes), "gamma_design",
// "dense_margin", "verdict" and "gamma" of the tabulated loop's L2
// certification (gamma null when not certified), "guarantee"), "solves",
// "warnings" (strings, also on stderr: with --l2, a control input not
// penalised by Du), "summary". Exit status 0 whatever the verdict; 2 for bad usage or input.
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "lpv/analysis/certify_json.h"
#include "lpv/analysis/evidence.h"
#include "lpv/core/input_file.h"
#include "lpv/cli/certify_support.h"
#include "lpv/cli/commands.h"
#include "lpv/cli/option_parser.h"
#include "lpv/cli/output_path.h"
#include "lpv/core/error.h"
#include "lpv/core/text_table.h"
#include "lpv/model/problem_file.h"
#include "lpv/synthesis/synthesis.h"

namespace lpv::cli {

namespace {

const std::string& Usage() {
  static const std::string usage = UsageText(Command("synthesize"));
  return usage;
}

}  // namespace

SynthesisOptions ParseSynthesisOptions(const ParsedOptions& parsed, double default_decay) {
  SynthesisOptions options;
  if (auto c = parsed.Text("--lyapunov")) options.lyapunov = LyapunovClass::Parse(*c, "synthesize --lyapunov");
  options.decay_rate = parsed.Number("--decay").value_or(default_decay);
  options.effort_bound = parsed.Number("--effort").value_or(options.effort_bound);
  options.region.min_damping = parsed.Number("--damping").value_or(0.0);
  if (auto d = parsed.Integer("--polya")) options.polya_order = static_cast<int>(*d);
  options.region.max_frequency =
      parsed.Number("--max-frequency").value_or(std::numeric_limits<double>::infinity());
  return options;
}

nlohmann::ordered_json RegionJson(const RegionCheck& region) {
  return {{"passed", region.passed},
          {"node_worst_damping", region.node_worst_damping},
          {"node_largest_frequency", region.node_largest_frequency},
          {"table_worst_damping", region.table_worst_damping},
          {"table_largest_frequency", region.table_largest_frequency}};
}

// Every row of K at up to kShownNodes nodes, one line per node and input,
// aligned: the node's coordinates (or vertex), the input, a column per state.
void PrintGains(std::ostream& out, const SynthesisReport& r, const LpvModel& model, bool polytope) {
  constexpr std::size_t kShownNodes = 12;
  if (r.K.empty()) return;
  std::vector<std::string> header;
  if (polytope) {
    header.push_back("vertex");
  } else {
    for (const std::string& name : model.parameters().Names()) header.push_back("at " + name);
  }
  header.push_back("input");
  for (const Signal& x : model.states().signals()) header.push_back(x.name);
  std::vector<TextTable::Align> align(header.size(), TextTable::Align::kRight);
  align[header.size() - model.n_states() - 1] = TextTable::Align::kLeft;
  TextTable table(header, align);
  for (std::size_t k = 0; k < r.K.size() && k < kShownNodes; ++k) {
    for (Eigen::Index i = 0; i < r.K[k].rows(); ++i) {
      std::vector<std::string> row;
      if (polytope) {
        row.push_back(std::to_string(k + 1));
      } else {
        for (Eigen::Index j = 0; j < r.nodes[k].size(); ++j) row.push_back(TextTable::Number(r.nodes[k](j)));
      }
      row.push_back(model.inputs()[static_cast<std::size_t>(i)].name);
      for (Eigen::Index j = 0; j < r.K[k].cols(); ++j) row.push_back(TextTable::Number(r.K[k](i, j)));
      table.AddRow(row);
    }
  }
  out << "  K (u = -K x) at the " << (polytope ? "vertices" : "nodes") << ":\n";
  table.Print(out, "    ");
  if (r.K.size() > kShownNodes) {
    out << "  (" << r.K.size() - kShownNodes << " more " << (polytope ? "vertices" : "nodes")
        << "; --json or --table-out for all)\n";
  }
}

int RunSynthesize(const Args& args) {
  const ParsedOptions parsed(args, Command("synthesize"));
  CheckOutputOptions(parsed, {"--table-out"}, {"--evidence"});
  parsed.RequirePositional(1, "FILE or PLANT");
  if (const RegisteredPlant* plant = FindPlant(parsed.positional()[0])) {
    if (parsed.Flag("--l2")) throw UsageError{"--l2 needs a problem file with the channel w -> z (B, C)\n" + Usage()};
    if (parsed.Has("--evidence")) {
      throw UsageError{"--evidence applies to problem files (for a registered plant: save the table with --table-out "
                       "and run lpv certify on it)\n" + Usage()};
    }
    if (parsed.Has("--polya")) throw UsageError{"--polya applies to polytopic problem files\n" + Usage()};
    return RunSynthesizePlant(parsed, *plant);
  }
  if (parsed.Has("--nodes") || parsed.Has("--rate")) {
    throw UsageError{"--nodes and --rate apply to registered plants (" + PlantNameList() + ") only\n" + Usage()};
  }
  SynthesisOptions options = ParseSynthesisOptions(parsed, 0.0);
  options.l2 = parsed.Flag("--l2");
  std::unique_ptr<LmiSolver> solver = MakeNamedSolver(parsed.Text("--solver").value_or("ipopt"));
  const std::string file = parsed.positional()[0];
  const std::string bytes = ReadInputFile(file, "problem file");
  const LpvProblem problem = ParseProblem(bytes, file);
  const bool polytope = problem.model.scheduling() == LpvModel::Scheduling::kSimplex;
  if (parsed.Has("--polya") && !polytope) {
    throw UsageError{"--polya applies to polytopic models (" + file + " is over a parameter box)\n" + Usage()};
  }
  if (parsed.Has("--evidence") && polytope) {
    ThrowInputError(file, "--evidence", "not implemented for polytopic models (vertex gains have no gain table to package)");
  }
  if (parsed.Has("--evidence") && options.l2) {
    ThrowInputError(file, "--evidence",
                    "not implemented with --l2 (the package holds a stability certificate; certify the gain with lpv gain)");
  }
  const SynthesisReport r = SynthesizeModel(problem.model, *solver, options);
  for (const std::string& w : r.warnings) std::cerr << "lpv synthesize: warning: " << file << ": " << w << "\n";
  if (auto dir = parsed.Text("--evidence")) {
    // The tabulated loop's certificate, re-verifiable by `lpv verify DIR`
    // from the copied model and table alone.
    if (!r.table) {
      std::cerr << "lpv synthesize: no evidence written to " << *dir << ": the synthesis produced no controller\n";
    } else {
      EvidenceRequest request;
      request.command = CommandLine("synthesize", args);
      request.subject = "file+table";
      request.files.push_back({"model.json", bytes});
      request.files.push_back({"table.json", r.table->ToJson()});
      request.settings = {{"solver", r.closed_loop.solver},
                          {"synthesis", {{"lyapunov", options.lyapunov.ToString()},
                                         {"decay", options.decay_rate},
                                         {"effort_bound", options.effort_bound},
                                         {"margin", r.margin}}}};
      request.subject_data = {{"path", file}, {"name", problem.model.name()}};
      CertifyOptions used = options.certify;
      used.lyapunov = options.lyapunov;
      used.decay_rate = options.decay_rate;
      WriteEvidence(*dir, request, r.closed_loop, used, problem.model.parameters(), r.closed_loop.axes, 0);
    }
  }
  if (auto out = parsed.Text("--table-out")) {
    if (!r.table) {
      ThrowInputError(*out, "--table-out",
                      polytope
                          ? "no table: a polytopic model has vertex gains K(alpha) = sum alpha_i K_i, not a rectilinear table"
                          : "no table: the synthesis did not produce a controller");
    }
    r.table->Save(*out);
  }
  if (parsed.Flag("--json")) {
    using Json = nlohmann::ordered_json;
    Json j;
    j["verdict"] = VerdictName(r.verdict);
    Json K = Json::array();
    for (std::size_t k = 0; k < r.K.size(); ++k) {
      if (polytope) {
        K.push_back({{"vertex", k + 1}, {"alpha", VectorJson(r.nodes[k])}, {"K", MatrixJson(r.K[k])}});
      } else {
        K.push_back({{"rho", VectorJson(r.nodes[k])}, {"K", MatrixJson(r.K[k])}});
      }
    }
    j["K"] = K;
    j["margin"] = r.margin;
    j["design_decay_rate"] = r.design_decay_rate;
    j["certified_decay_rate"] = r.closed_loop.certified_decay_rate;
    if (!polytope && !r.Y.empty()) {
      // K(rho) = W(rho) Y(rho)^-1 between the nodes as the synthesis
      // designed it (the table interpolates K itself).
      j["gain_function"] = {{"Y", CertificateJson(r.basis, r.Y)}, {"W", CertificateJson(r.basis, r.W)}};
    }
    j["lmi_check"] = r.lmi_verdict.summary;
    j["dense_check"] = {{"passed", r.dense.passed}, {"points", r.dense.points}, {"worst_abscissa", r.dense.worst_abscissa},
                        {"worst_margin", NumberOrNull(r.dense.worst_margin)}, {"worst_damping", r.dense.worst_damping},
                        {"largest_frequency", r.dense.largest_frequency}};
    j["closed_loop"] = r.closed_loop.summary;
    if (r.region.checked) j["region"] = RegionJson(r.region);
    if (r.l2.requested) {
      j["l2"] = {{"gamma_lmi", NumberOrNull(r.l2.gamma_lmi)},
                 {"gamma_design", NumberOrNull(r.l2.gamma_design)},
                 {"dense_margin", NumberOrNull(r.l2.dense_margin)},
                 {"verdict", VerdictName(r.l2.certified.verdict)},
                 {"gamma", NumberOrNull(r.l2.certified.gamma)},
                 {"guarantee", CertificateGuaranteeName(r.l2.certified.guarantee)}};
    }
    j["solves"] = r.solves;
    j["summary"] = r.summary;
    j["warnings"] = r.warnings;
    j["file"] = file;
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::cout << "synthesize '" << problem.model.name() << "': " << r.summary << "\n";
  PrintGains(std::cout, r, problem.model, polytope);
  return 0;
}

}  // namespace lpv::cli
