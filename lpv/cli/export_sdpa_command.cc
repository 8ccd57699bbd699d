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
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "lpv/analysis/quadratic_stability.h"
#include "lpv/cli/commands.h"
#include "lpv/cli/number_parsing.h"
#include "lpv/core/error.h"
#include "lpv/lmi/sdpa_export.h"
#include "lpv/model/problem_file.h"

namespace lpv::cli {

namespace {

constexpr const char* kUsage =
    "usage: lpv export-sdpa FILE OUT [--decay A] [--condition-bound K] [--json]";

struct ExportSdpaArgs {
  std::string path;
  std::string output;
  QuadraticStabilityOptions options;
  bool json = false;
};

// Parses the whole of `text` as a finite double; UsageError naming `option`.
double ParseNumber(const std::string& option, const std::string& text) {
  const std::optional<double> value = ParseFiniteNumber(text);
  if (!value) throw UsageError{option + ": not a finite number (got '" + text + "'; " + kUsage + ")"};
  return *value;
}

ExportSdpaArgs Parse(const Args& args) {
  ExportSdpaArgs parsed;
  std::vector<std::string> positional;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string option = args[i];
    if (option.size() < 2 || option[0] != '-') {
      positional.push_back(option);
      continue;
    }
    std::optional<std::string> value;
    const std::size_t equals = option.find('=');
    if (option.rfind("--", 0) == 0 && equals != std::string::npos) {
      value = option.substr(equals + 1);
      option = option.substr(0, equals);
    }
    if (option != "--json" && option != "--decay" && option != "--condition-bound") {
      throw UsageError{"unknown option '" + args[i] + "' (" + kUsage + ")"};
    }
    // A repeated option would silently override the first value.
    if (!seen.insert(option).second) throw UsageError{option + " given more than once"};
    if (option == "--json") {
      if (value) throw UsageError{"--json takes no value (got '" + *value + "')"};
      parsed.json = true;
      continue;
    }
    if (!value) {
      if (i + 1 >= args.size()) throw UsageError{option + " needs a value (" + kUsage + ")"};
      value = args[++i];
    }
    const double number = ParseNumber(option, *value);
    if (option == "--decay") {
      if (number < 0.0) throw UsageError{"--decay must be >= 0 (1/s) (got '" + *value + "')"};
      parsed.options.decay_rate = number;
    } else {
      if (!(number > 1.0)) {
        throw UsageError{"--condition-bound must be > 1 (got '" + *value + "')"};
      }
      parsed.options.condition_bound = number;
    }
  }
  if (positional.size() < 2) {
    throw UsageError{std::string(positional.empty() ? "missing FILE and OUT" : "missing OUT") +
                     " (" + kUsage + ")"};
  }
  if (positional.size() > 2) {
    throw UsageError{"unexpected argument '" + positional[2] + "' (" + kUsage + ")"};
  }
  parsed.path = positional[0];
  parsed.output = positional[1];
  return parsed;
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
