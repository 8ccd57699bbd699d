// `lpv simulate lesson [--nodes 0,0.5,1] [--integrator rk4|cvode] [--dt 0.002]
//  [--duration 40] [--csv FILE] [--json] [--rtol 1e-8] [--atol 1e-10]`
// (FORMATS.md, "The lesson's example as a built-in"): runs the lesson's
// scenario through the lpv runtime and prints its metrics.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lpv/cli/commands.h"
#include "lpv/core/error.h"
#include "lpv/sim/csv_writer.h"
#include "lpv/sim/cvode_factory.h"
#include "lpv/sim/rk4_integrator.h"
#include "problems/lesson/lesson_scenario.h"

namespace lpv::cli {

namespace {

constexpr const char* kSource = "simulate lesson";

// Shortest round-trip text of a number without exponent surprises
// ("40.0", "0.002"), as nlohmann-json prints it.
std::string Text(double value) { return nlohmann::json(value).dump(); }

struct SimulateArgs {
  lesson::LessonScenarioOptions scenario;
  std::string integrator = "rk4";
  std::optional<double> rtol;
  std::optional<double> atol;
  std::string csv_path;
  bool json = false;
};

// Parses a whole string as a finite double; throws InputError naming `option`.
double ParseNumber(const std::string& option, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  if (text.empty() || end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
    ThrowInputError(kSource, option, "not a finite number", "'" + text + "'");
  }
  return value;
}

std::vector<double> ParseNodes(const std::string& text) {
  std::vector<double> nodes;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? comma : comma - start);
    if (item.empty()) {
      ThrowInputError(kSource, "--nodes", "empty entry in the comma-separated list",
                      "'" + text + "'");
    }
    nodes.push_back(ParseNumber("--nodes", item));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  lesson::ValidateLessonNodes(nodes, std::string(kSource) + ": --nodes '" + text + "'");
  return nodes;
}

SimulateArgs Parse(const Args& args) {
  if (args.empty()) throw UsageError{"missing problem name (known: lesson)"};
  if (args[0] != "lesson") {
    throw UsageError{"unknown problem '" + args[0] + "' (known: lesson)"};
  }
  SimulateArgs parsed;
  for (std::size_t i = 1; i < args.size(); ++i) {
    std::string option = args[i];
    std::optional<std::string> value;
    const std::size_t equals = option.find('=');
    if (option.rfind("--", 0) == 0 && equals != std::string::npos) {
      value = option.substr(equals + 1);
      option = option.substr(0, equals);
    }
    if (option == "--json") {
      if (value) throw UsageError{"--json takes no value (got '" + *value + "')"};
      parsed.json = true;
      continue;
    }
    const bool known = option == "--nodes" || option == "--integrator" || option == "--dt" ||
                       option == "--duration" || option == "--csv" || option == "--rtol" ||
                       option == "--atol";
    if (!known) throw UsageError{"unknown option '" + args[i] + "'"};
    if (!value) {
      if (i + 1 >= args.size()) throw UsageError{option + " needs a value"};
      value = args[++i];
    }
    if (option == "--nodes") {
      parsed.scenario.nodes = ParseNodes(*value);
    } else if (option == "--integrator") {
      if (*value != "rk4" && *value != "cvode") {
        ThrowInputError(kSource, "--integrator", "must be rk4 or cvode", "'" + *value + "'");
      }
      parsed.integrator = *value;
    } else if (option == "--dt") {
      parsed.scenario.dt = ParseNumber(option, *value);
      if (!(parsed.scenario.dt > 0.0)) {
        ThrowInputError(kSource, "--dt", "must be > 0", *value);
      }
    } else if (option == "--duration") {
      parsed.scenario.duration = ParseNumber(option, *value);
      if (!(parsed.scenario.duration > 0.0)) {
        ThrowInputError(kSource, "--duration", "must be > 0", *value);
      }
    } else if (option == "--csv") {
      if (value->empty()) throw UsageError{"--csv needs a file name"};
      parsed.csv_path = *value;
    } else if (option == "--rtol") {
      parsed.rtol = ParseNumber(option, *value);
    } else if (option == "--atol") {
      parsed.atol = ParseNumber(option, *value);
    }
  }
  if (parsed.scenario.dt > parsed.scenario.duration) {
    ThrowInputError(kSource, "--dt", "must not exceed --duration " + Text(parsed.scenario.duration),
                    Text(parsed.scenario.dt));
  }
  if (parsed.integrator != "cvode" && (parsed.rtol || parsed.atol)) {
    throw UsageError{std::string(parsed.rtol ? "--rtol" : "--atol") +
                     " applies only to --integrator cvode"};
  }
  return parsed;
}

std::unique_ptr<Integrator> MakeIntegrator(const SimulateArgs& args, CvodeOptions* cvode) {
  if (args.integrator == "rk4") return std::make_unique<Rk4Integrator>();
  if (args.rtol) cvode->rtol = *args.rtol;
  if (args.atol) cvode->atol = *args.atol;
  std::string error;
  if (!cvode->IsValid(&error)) {
    // Name the command-line option, not only the options struct field.
    const std::string option = error.find("rtol") != std::string::npos ? "--rtol" : "--atol";
    const double value = option == "--rtol" ? cvode->rtol : cvode->atol;
    ThrowInputError(kSource, option, "must be positive (and rtol < 1)", Text(value));
  }
  return MakeCvodeIntegrator(*cvode);
}

void PrintHuman(const SimulateArgs& args, const lesson::LessonScenario& scenario,
                const SimulationResult& result) {
  std::printf("lesson axis: integrator %s, dt %s s, duration %s s, %zu samples\n",
              args.integrator.c_str(), Text(args.scenario.dt).c_str(),
              Text(args.scenario.duration).c_str(), result.metrics.samples);
  for (const lesson::LessonNodeGains& node : scenario.node_gains()) {
    std::printf("node rho=%.6f: k1=%.6f, k2=%.6f, kr=%.6f\n", node.rho, node.k1, node.k2, node.kr);
  }
  std::printf("RMS tracking error: %.6f\n", result.metrics.rms_error);
  std::printf("Peak absolute error: %.6f\n", result.metrics.peak_error);
  std::printf("Peak absolute control: %.6f\n", result.metrics.peak_control);
  std::printf("Saturation time: %.6f s\n", result.metrics.saturation_time);
}

nlohmann::json ToJson(const SimulateArgs& args, const CvodeOptions& cvode,
                      const lesson::LessonScenario& scenario, const SimulationResult& result) {
  nlohmann::json out;
  out["problem"] = "lesson";
  out["integrator"] = args.integrator;
  if (args.integrator == "cvode") {
    out["rtol"] = cvode.rtol;
    out["atol"] = cvode.atol;
  }
  out["dt"] = args.scenario.dt;
  out["duration"] = args.scenario.duration;
  out["samples"] = result.metrics.samples;
  out["status"] =
      result.status == SimulationStatus::kCompleted ? "completed" : "integration_failed";
  nlohmann::json nodes = nlohmann::json::array();
  for (const lesson::LessonNodeGains& node : scenario.node_gains()) {
    nodes.push_back({{"rho", node.rho}, {"k1", node.k1}, {"k2", node.k2}, {"kr", node.kr}});
  }
  out["nodes"] = nodes;
  out["rms_error"] = result.metrics.rms_error;
  out["peak_error"] = result.metrics.peak_error;
  out["peak_control"] = result.metrics.peak_control;
  out["saturation_time"] = result.metrics.saturation_time;
  out["integrator_stats"] = {{"intervals", result.integrator_stats.intervals},
                             {"steps", result.integrator_stats.steps},
                             {"rhs_evaluations", result.integrator_stats.rhs_evaluations}};
  if (!args.csv_path.empty()) out["csv"] = args.csv_path;
  return out;
}

}  // namespace

int RunSimulate(const Args& args) {
  SimulateArgs parsed = Parse(args);
  parsed.scenario.record = !parsed.csv_path.empty();
  CvodeOptions cvode;
  std::unique_ptr<Integrator> integrator = MakeIntegrator(parsed, &cvode);
  lesson::LessonScenario scenario(parsed.scenario);
  const SimulationResult result = scenario.Run(*integrator);
  if (result.status != SimulationStatus::kCompleted) {
    std::cerr << "lpv simulate: integration failed at t = "
              << Text(static_cast<double>(result.failed_sample) * parsed.scenario.dt) << ": "
              << ToString(result.integration_status) << " " << integrator->last_solver_message()
              << "\n";
    if (parsed.json) std::cout << ToJson(parsed, cvode, scenario, result).dump(2) << "\n";
    return 1;
  }
  if (!parsed.csv_path.empty()) {
    WriteCsvFile(parsed.csv_path, lesson::LessonCsvTable(result.trace), 12);
  }
  if (parsed.json) {
    std::cout << ToJson(parsed, cvode, scenario, result).dump(2) << "\n";
  } else {
    PrintHuman(parsed, scenario, result);
    if (!parsed.csv_path.empty()) std::printf("Wrote %s\n", parsed.csv_path.c_str());
  }
  return 0;
}

}  // namespace lpv::cli
