// `lpv simulate PLANT [--nodes LIST | --table T.json] [--integrator rk4|cvode]
//  [--dt DT] [--duration T] [--csv FILE] [--json] [--rtol 1e-8] [--atol 1e-10]`
// (docs/formats.md): runs a registered plant's scenario (`lesson`: the
// lesson's §10 loop, dt 0.002 s, 40 s) through the lpv runtime and prints
// its metrics; with --table, with that gain table (for the lesson one axis
// rho, K 1 x 2, Kr 1 x 1, e.g. from `lpv synthesize lesson --table-out`)
// instead of the plant's design.
//
// Exit status 0 whenever the simulation ran, also when the integration
// failed part-way (then `status` is integration_failed, with the failure
// time, and the metrics cover the samples completed); 2 for bad input or
// usage (an option given twice, too many samples, a CSV file that cannot be
// created); 1 for internal failures.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "lpv/cli/certify_support.h"
#include "lpv/cli/commands.h"
#include "lpv/cli/option_parser.h"
#include "lpv/cli/output_path.h"
#include "lpv/cli/number_parsing.h"
#include "lpv/core/error.h"
#include "lpv/schedule/gain_table.h"
#include "lpv/sim/closed_loop_simulator.h"
#include "lpv/sim/csv_writer.h"
#include "lpv/sim/cvode_factory.h"
#include "lpv/sim/rk4_integrator.h"
#include "lpv/plant/registered_plant.h"

namespace lpv::cli {

namespace {

// Largest number of samples N + 1 of a run: bounds the run time (about 6 s
// with RK4, several minutes with CVODE).
constexpr double kMaxSamples = 5e7;
// Largest number of samples with --csv: the trace and the CSV table take
// about 224 bytes per sample in memory (1.1 GB at this bound) and the file
// about 170 bytes per row.
constexpr double kMaxCsvSamples = 5e6;

// Shortest round-trip text of a number without exponent surprises
// ("40.0", "0.002"), as nlohmann-json prints it.
std::string Text(double value) { return nlohmann::json(value).dump(); }

struct SimulateArgs {
  const RegisteredPlant* plant = nullptr;
  std::string source;  ///< "simulate lesson", for messages
  PlantSimulationRequest scenario;
  std::string integrator = "rk4";
  std::optional<double> rtol;
  std::optional<double> atol;
  std::string csv_path;
  bool json = false;
};


SimulateArgs Parse(const Args& args) {
  const ParsedOptions options(args, Command("simulate"));
  if (options.positional().empty()) throw UsageError{"missing plant name (known: " + PlantNameList() + ")"};
  SimulateArgs parsed;
  parsed.plant = FindPlant(options.positional()[0]);
  if (!parsed.plant) {
    throw UsageError{"unknown plant '" + options.positional()[0] + "' (known: " + PlantNameList() + ")"};
  }
  options.RequirePositional(1, "the plant name");
  const RegisteredPlant& plant = *parsed.plant;
  parsed.source = "simulate " + plant.name;
  const std::string& source = parsed.source;
  parsed.scenario.nodes = ParsePlantNodes(options, plant, source);
  parsed.scenario.dt = plant.default_dt;
  parsed.scenario.duration = plant.default_duration;
  parsed.json = options.Flag("--json");
  if (auto text = options.Text("--integrator")) parsed.integrator = *text;
  if (auto dt = options.Number("--dt")) parsed.scenario.dt = *dt;
  if (auto duration = options.Number("--duration")) parsed.scenario.duration = *duration;
  if (auto csv = options.Text("--csv")) {
    if (csv->empty()) throw UsageError{"--csv needs a file name"};
    parsed.csv_path = *csv;
    CheckOutputPath(parsed.csv_path, "--csv");
  }
  if (auto table = options.Text("--table")) {
    parsed.scenario.table = std::make_shared<const GainTable>(GainTable::Load(*table));
  }
  parsed.rtol = options.Number("--rtol");
  parsed.atol = options.Number("--atol");
  if (parsed.scenario.table && options.Has("--nodes")) {
    throw UsageError{"--nodes and --table exclude each other (the table has its nodes)"};
  }
  if (parsed.scenario.dt > parsed.scenario.duration) {
    ThrowInputError(source, "--dt", "must not exceed --duration " + Text(parsed.scenario.duration),
                    Text(parsed.scenario.dt));
  }
  // N = llround(T / dt) intervals, N + 1 samples (the lesson's loop).
  const double samples = std::round(parsed.scenario.duration / parsed.scenario.dt) + 1.0;
  const bool csv = !parsed.csv_path.empty();
  const double max_samples = csv ? kMaxCsvSamples : kMaxSamples;
  if (samples > max_samples) {
    char count[64];
    std::snprintf(count, sizeof(count), "%.0f", samples);
    ThrowInputError(source, "--dt",
                    "with --duration " + Text(parsed.scenario.duration) + " gives " + count +
                        " samples, more than the " + FormatNumber(max_samples) + " allowed" +
                        (csv ? " with --csv" : "") + " (use a larger --dt or a shorter --duration)",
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
    ThrowInputError(args.source, option, "must be positive (and rtol < 1)", Text(value));
  }
  return MakeCvodeIntegrator(*cvode);
}

// Time of the last sample t_N = N dt of the run asked for [s].
double FinalTime(const SimulateArgs& args) {
  SimulationOptions options;
  options.dt = args.scenario.dt;
  options.duration = args.scenario.duration;
  return options.final_time();
}

// Start of the interval whose integration failed [s].
double FailureTime(const SimulateArgs& args, const SimulationResult& result) {
  return static_cast<double>(result.failed_sample) * args.scenario.dt;
}

// The gains of node i of the table that ran, named as the output shows them:
// the axes (rho), then K row-major (k1, k2, ... for one input; k<row>_<col>
// otherwise), then Kr (kr for one entry; kr<row>_<col> otherwise).
std::vector<std::pair<std::string, double>> NodeGains(const GainTable& table, std::size_t i) {
  std::vector<std::pair<std::string, double>> out;
  const Eigen::VectorXd rho = table.grid().Point(i);
  for (std::size_t j = 0; j < table.grid().dims(); ++j) {
    out.emplace_back(table.grid().axis(j).name, rho(static_cast<Eigen::Index>(j)));
  }
  const GainNode& node = table.node(i);
  for (Eigen::Index r = 0; r < node.K.rows(); ++r) {
    for (Eigen::Index c = 0; c < node.K.cols(); ++c) {
      out.emplace_back(node.K.rows() == 1 ? "k" + std::to_string(c + 1)
                                          : "k" + std::to_string(r + 1) + "_" + std::to_string(c + 1),
                       node.K(r, c));
    }
  }
  for (Eigen::Index r = 0; r < node.Kr.rows(); ++r) {
    for (Eigen::Index c = 0; c < node.Kr.cols(); ++c) {
      out.emplace_back(node.Kr.size() == 1 ? std::string("kr")
                                           : "kr" + std::to_string(r + 1) + "_" + std::to_string(c + 1),
                       node.Kr(r, c));
    }
  }
  return out;
}

void PrintHuman(const SimulateArgs& args, const PlantSimulation& run, const Integrator& integrator) {
  const SimulationResult& result = run.result;
  std::printf("%s: integrator %s, dt %s s, duration %s s, final time %s s, %zu samples\n",
              args.plant->title.c_str(), args.integrator.c_str(), Text(args.scenario.dt).c_str(),
              Text(args.scenario.duration).c_str(), Text(FinalTime(args)).c_str(), result.metrics.samples);
  if (result.status == SimulationStatus::kCompleted) {
    std::printf("Status: completed\n");
  } else {
    std::printf("Status: integration_failed in the interval starting at t = %s s (%s%s%s); "
                "metrics over the %zu samples completed\n",
                Text(FailureTime(args, result)).c_str(), ToString(result.integration_status),
                *integrator.last_solver_message() != '\0' ? ": " : "",
                integrator.last_solver_message(), result.metrics.samples);
  }
  for (std::size_t i = 0; i < run.table->grid().size(); ++i) {
    const std::vector<std::pair<std::string, double>> gains = NodeGains(*run.table, i);
    const std::size_t axes = run.table->grid().dims();
    std::printf("node");
    for (std::size_t k = 0; k < gains.size(); ++k) {
      std::printf("%s%s=%.6f", k == 0 ? " " : (k == axes ? ": " : ", "), gains[k].first.c_str(), gains[k].second);
    }
    std::printf("\n");
  }
  const TrackingMetrics& m = result.metrics;
  std::printf("RMS tracking error: %.6f\n", m.rms_error);
  std::printf("Peak absolute error: %.6f\n", m.peak_error);
  std::printf("Peak absolute control: %.6f\n", m.peak_control);
  std::printf("Saturation time: %.6f s\n", m.saturation_time);
  std::printf("Schedule clamped to the table grid: %.6f s\n", m.schedule_clamped_time);
  std::printf("Schedule rate limited: %.6f s\n", m.rate_limited_time);
  std::printf("Schedule clamped to the envelope: %.6f s\n", m.envelope_clamped_time);
  std::printf("Schedule holding last valid value: %.6f s\n", m.holding_time);
}

nlohmann::json ToJson(const SimulateArgs& args, const CvodeOptions& cvode, const PlantSimulation& run,
                      const Integrator& integrator) {
  const SimulationResult& result = run.result;
  nlohmann::json out;
  out["problem"] = args.plant->name;
  out["integrator"] = args.integrator;
  if (args.integrator == "cvode") {
    out["rtol"] = cvode.rtol;
    out["atol"] = cvode.atol;
  }
  out["dt"] = args.scenario.dt;
  out["duration"] = args.scenario.duration;
  out["final_time"] = FinalTime(args);
  out["samples"] = result.metrics.samples;
  if (result.status == SimulationStatus::kCompleted) {
    out["status"] = "completed";
  } else {
    out["status"] = "integration_failed";
    out["failure_time"] = FailureTime(args, result);
    out["integration_status"] = ToString(result.integration_status);
    out["solver_message"] = integrator.last_solver_message();
  }
  nlohmann::json nodes = nlohmann::json::array();
  for (std::size_t i = 0; i < run.table->grid().size(); ++i) {
    nlohmann::json node = nlohmann::json::object();
    for (const auto& [name, value] : NodeGains(*run.table, i)) node[name] = value;
    nodes.push_back(node);
  }
  out["nodes"] = nodes;
  const TrackingMetrics& m = result.metrics;
  out["rms_error"] = m.rms_error;
  out["peak_error"] = m.peak_error;
  out["peak_control"] = m.peak_control;
  out["saturation_time"] = m.saturation_time;
  out["schedule_clamped_time"] = m.schedule_clamped_time;
  out["rate_limited_time"] = m.rate_limited_time;
  out["envelope_clamped_time"] = m.envelope_clamped_time;
  out["holding_time"] = m.holding_time;
  out["integrator_stats"] = {{"intervals", result.integrator_stats.intervals},
                             {"steps", result.integrator_stats.steps},
                             {"rhs_evaluations", result.integrator_stats.rhs_evaluations},
                             {"jacobian_evaluations", result.integrator_stats.jacobian_evaluations}};
  if (!args.csv_path.empty()) out["csv"] = args.csv_path;
  return out;
}

// Runs the scenario and writes the CSV to the already opened `csv` (when
// csv_path is set); prints the results.
int RunAndReport(const SimulateArgs& parsed, const CvodeOptions& cvode, Integrator& integrator,
                 std::ofstream& csv) {
  const PlantSimulation run = parsed.plant->simulate(parsed.scenario, integrator);
  const SimulationResult& result = run.result;
  if (result.status != SimulationStatus::kCompleted) {
    const std::string message = integrator.last_solver_message();
    std::cerr << "lpv simulate: integration failed in the interval starting at t = "
              << Text(FailureTime(parsed, result)) << " s: " << ToString(result.integration_status)
              << (message.empty() ? "" : ": " + message)
              << " (status integration_failed; metrics over the samples completed)\n";
  }
  if (!parsed.csv_path.empty()) {
    // The samples recorded, also on failure (up to the failed interval).
    WriteCsv(csv, parsed.plant->trace_csv(result.trace), 12);
    csv.close();
    if (!csv) ThrowInputError(parsed.source, "--csv", "error while writing the file", parsed.csv_path);
  }
  if (parsed.json) {
    std::cout << ToJson(parsed, cvode, run, integrator).dump(2) << "\n";
  } else {
    PrintHuman(parsed, run, integrator);
    if (!parsed.csv_path.empty()) std::printf("Wrote %s\n", parsed.csv_path.c_str());
  }
  return 0;
}

}  // namespace

int RunSimulate(const Args& args) {
  SimulateArgs parsed = Parse(args);
  parsed.scenario.record = !parsed.csv_path.empty();
  CvodeOptions cvode;
  std::unique_ptr<Integrator> integrator = MakeIntegrator(parsed, &cvode);

  // The run keeps the sampled loop's N = llround(T / dt): say so when the
  // last sample is not at T.
  const double duration = parsed.scenario.duration;
  const double final_time = FinalTime(parsed);
  if (std::abs(final_time - duration) > 1e-9 * std::max(1.0, duration)) {
    std::cerr << "lpv simulate: warning: --duration " << Text(duration)
              << " is not a multiple of --dt " << Text(parsed.scenario.dt)
              << ": the run has N = llround(duration / dt) = "
              << static_cast<unsigned long long>(std::llround(duration / parsed.scenario.dt))
              << " intervals and ends at t = " << Text(final_time) << " s\n";
  }

  // Open the CSV file before simulating, so that a bad path costs no run.
  std::ofstream csv;
  if (!parsed.csv_path.empty()) {
    csv.open(parsed.csv_path);
    if (!csv) {
      ThrowInputError(parsed.source, "--csv", "cannot create the file for writing", parsed.csv_path);
    }
  }
  try {
    return RunAndReport(parsed, cvode, *integrator, csv);
  } catch (...) {
    if (!parsed.csv_path.empty()) {  // do not leave an empty or partial file behind
      csv.close();
      std::remove(parsed.csv_path.c_str());
    }
    throw;
  }
}

}  // namespace lpv::cli
