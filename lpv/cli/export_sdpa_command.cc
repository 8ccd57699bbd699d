// `lpv export-sdpa FILE OUT [--decay A] [--condition-bound K] [--json]`:
// loads an lpv-problem/1 file (lpv::LoadProblemFile, as `validate` does),
// takes the constant-Lyapunov points of its A (lpv::ConstantLyapunovPoints),
// builds the quadratic-stability LMI (lpv::BuildQuadraticStabilityLmi) and
// writes it to OUT in SDPA sparse format (lpv::SaveSdpaSparse), for any SDP
// solver to solve: the optimum of the SDPA problem is -t*.
//
// Prints one line: "<N> points, n = <n>, guarantee <whole-set |
// grid-points-only>, wrote <OUT>"; with --json one object with the keys
//   "points" (N), "n", "guarantee", "output", "decay", "condition_bound",
//   "point_names".
// Bad usage, a malformed file, an A the points cannot be taken for or an
// unwritable OUT exit with status 2 (message on stderr).
#include <iostream>
#include <nlohmann/json.hpp>
#include <limits>
#include <string>
#include <vector>

#include "lpv/analysis/quadratic_stability.h"
#include "lpv/cli/commands.h"
#include "lpv/cli/option_parser.h"
#include "lpv/cli/output_path.h"
#include "lpv/core/error.h"
#include "lpv/lmi/sdpa_export.h"
#include "lpv/model/problem_file.h"

namespace lpv::cli {

namespace {

const std::string& Usage() {
  static const std::string usage = UsageText(Command("export-sdpa"));
  return usage;
}

struct ExportSdpaArgs {
  std::string path;
  std::string output;
  QuadraticStabilityOptions options;
  bool json = false;
};

ExportSdpaArgs Parse(const Args& args) {
  const ParsedOptions parsed(args, Command("export-sdpa"));
  if (parsed.positional().size() == 2) CheckOutputPath(parsed.positional()[1], "OUT");
  if (parsed.positional().empty()) throw UsageError{std::string("missing FILE and OUT (") + Usage() + ")"};
  parsed.RequirePositional(2, "OUT");
  ExportSdpaArgs result;
  result.path = parsed.positional()[0];
  result.output = parsed.positional()[1];
  result.json = parsed.Flag("--json");
  if (auto v = parsed.Number("--decay")) result.options.decay_rate = *v;
  if (auto v = parsed.Number("--condition-bound")) result.options.condition_bound = *v;
  return result;
}

}  // namespace

int RunExportSdpa(const Args& args) {
  const ExportSdpaArgs parsed = Parse(args);
  const LpvProblem problem = LoadProblemFile(parsed.path);
  const FrozenPointSet points = ConstantLyapunovPoints(problem.model, problem.source);
  const QuadraticStabilityLmi lmi = BuildQuadraticStabilityLmi(points, parsed.options);
  SaveSdpaSparse(lmi.problem, parsed.output);
  const std::size_t n = problem.model.n_states();
  const char* guarantee = PointGuaranteeName(points.guarantee);
  if (parsed.json) {
    nlohmann::ordered_json j;
    j["points"] = points.points.size();
    j["n"] = n;
    j["guarantee"] = guarantee;
    j["output"] = parsed.output;
    j["decay"] = parsed.options.decay_rate;
    j["condition_bound"] = parsed.options.condition_bound;
    j["point_names"] = lmi.point_names;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << points.points.size() << (points.points.size() == 1 ? " point" : " points")
              << ", n = " << n << ", guarantee " << guarantee << ", wrote " << parsed.output
              << "\n";
  }
  return 0;
}

}  // namespace lpv::cli
