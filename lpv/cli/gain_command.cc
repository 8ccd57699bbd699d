// `lpv gain FILE [--lyapunov constant|affine|poly:G|basis:F1,F2,...] [--polya D]
//  [--solver ipopt|csdp] [--max-cells N] [--table TABLE.json] [--json]`: a
// certified upper bound gamma on the induced L2 gain w -> z of an
// lpv-problem/1 file over its parameter set at its rate bounds
// (lpv::L2GainModel, bounded real lemma); with --table, of the closed loop
// u = -K(rho) x (A - Bu K, B, C - Du K, D; K as the runtime interpolates
// the table). --refinement-steps N (0..40, default 3): slack-bisection
// steps after a cell-refinement certificate (each a whole-set check; vertex
// guarantees bisect to 1e-6 relative regardless).
//
// --json prints "verdict", "gamma" (null unless feasible), "gamma_lmi" (the
// LMI optimum at the samples), "guarantee", "lyapunov", "frozen", "rounds",
// "solves", "samples", "summary", and "certificate" (CertificateJson) when
// feasible, "file", "table" (with --table). Exit status 0 whatever the verdict; 2 for bad usage or input.
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "lpv/analysis/certify_json.h"
#include "lpv/analysis/closed_loop.h"
#include "lpv/analysis/l2_gain.h"
#include "lpv/analysis/matrix_function.h"
#include "lpv/core/error.h"
#include "lpv/cli/certify_support.h"
#include "lpv/cli/commands.h"
#include "lpv/cli/option_parser.h"
#include "lpv/model/problem_file.h"

namespace lpv::cli {

namespace {

}  // namespace

int RunGain(const Args& args) {
  // --quiet: gain prints no progress; accepted as by every long-running command.
  const ParsedOptions parsed(args, Command("gain"));
  parsed.RequirePositional(1, "FILE");
  const CertifySetup setup = ParseCertifySetup(parsed);
  L2GainOptions options;
  options.lyapunov = setup.options.lyapunov;
  options.whole_set = setup.options.whole_set;
  options.polya_order = setup.options.polya_order;
  if (auto steps = parsed.Integer("--refinement-steps")) options.refinement_tighten_steps = static_cast<int>(*steps);
  const std::string& path = parsed.positional()[0];
  const LpvProblem problem = LoadProblemFile(path);
  std::unique_ptr<LmiSolver> solver = MakeNamedSolver(setup.solver);
  const std::optional<std::string> table_path = parsed.Text("--table");
  L2GainReport report;
  if (table_path) {
    // The closed loop with u = -K(rho) x: A - Bu K, B, C - Du K, D, K as the
    // runtime interpolates the table (the gain lpv synthesize --l2 certifies).
    const LpvModel& model = problem.model;
    if (!model.has_b() || !model.has_c()) {
      ThrowInputError(path, "B, C", "the L2 gain w -> z needs B (disturbance input) and C (performance output)");
    }
    const TableLoop loop = LoadTableLoop(model, path, *table_path);
    const std::size_t d = model.parameters().size();
    const auto p = static_cast<Eigen::Index>(model.n_outputs());
    const MatrixFunctionPtr c = MakeFunction(model.c(), d);
    const MatrixFunctionPtr c_closed =
        model.has_du() ? ClosedLoopOutput(c, MakeFunction(model.du(), d), loop.gain) : c;
    const MatrixFunctionPtr dw =
        model.has_d() ? MakeFunction(model.d(), d)
                      : MakeConstantFunction(Eigen::MatrixXd::Zero(p, static_cast<Eigen::Index>(model.n_disturbances())), d);
    report = L2Gain(*loop.closed, *MakeFunction(model.b(), d), *c_closed, *dw, model.parameters(), *solver, options);
  } else {
    report = L2GainModel(problem.model, *solver, options);
  }
  if (parsed.Flag("--json")) {
    using Json = nlohmann::ordered_json;
    Json j;
    j["verdict"] = VerdictName(report.verdict);
    j["gamma"] = report.verdict == Verdict::kFeasible ? Json(report.gamma) : Json(nullptr);
    j["gamma_lmi"] = std::isfinite(report.gamma_lmi) ? Json(report.gamma_lmi) : Json(nullptr);
    j["guarantee"] = CertificateGuaranteeName(report.guarantee);
    j["lyapunov"] = report.lyapunov.ToString();
    j["frozen"] = report.frozen.stable ? "stable" : "unstable";
    j["rounds"] = report.rounds;
    j["solves"] = report.solves;
    j["solver"] = report.solver;
    j["solver_status"] = SolverStatusName(report.solver_status);
    j["samples"] = report.samples.size();
    j["cells"] = report.whole_set.cells;
    j["lmi_check"] = report.lmi_verdict.summary;
    j["summary"] = report.summary;
    if (report.verdict == Verdict::kFeasible) j["certificate"] = CertificateJson(report.basis, report.P);
    j["file"] = path;
    if (table_path) j["table"] = *table_path;
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::cout << "gain '" << problem.model.name() << (table_path ? "' with table '" + *table_path : std::string()) << "': " << report.summary << "\n";
  if (report.verdict == Verdict::kFeasible) {
    std::cout << "  ||z||_2 <= " << report.gamma << " ||w||_2 for every admissible parameter trajectory"
              << " (LMI optimum at the " << report.samples.size() << " sample points: " << report.gamma_lmi << ")\n";
  }
  std::cout << "  LMI check: " << report.lmi_verdict.summary << "\n";
  if (report.whole_set.cells > 0) std::cout << "  whole set: " << report.whole_set.summary << "\n";
  return 0;
}

}  // namespace lpv::cli
