// `lpv falsify FILE [--table T.json] [--rate NU] [--horizon T] [--waypoints K]
//  [--starts N] [--seed S] [--csv FILE] [--json]`: searches the admissible
// schedules of an lpv-problem/1 file (inside its parameter set, within its
// rate bounds or |rate| <= NU for every parameter or polytope weight) for one
// along which x' = A(rho(t)) x grows (lpv::FalsifyModel: optimised periodic
// schedules, confirmed with CVODE); with --table, of the closed loop
// x' = (A - Bu K)(rho(t)) x of the file's plant and the gain table as the
// runtime interpolates it.
//
// --json prints "found", "growth_rate" (1/s, the Floquet exponent by CVODE),
// "growth_rate_optimizer", "simulated_growth_rate", "period", "waypoints",
// "dwells", "multipliers" ([re, im] pairs), "trajectory" ([t, rho...] rows
// over the horizon, linear between rows; a switch is two rows with one t),
// "horizon", "coordinates", "evaluations", "starts", "seconds", "summary".
// --csv writes t, the coordinates, |x| and x at the same rows. Exit status 0
// whether or not a schedule is found; 2 for bad usage or input.
//
// `lpv falsify PLANT [--table T.json] [--rate NU] [--amplitudes A1,A2,...]
// ...`: a registered plant's nonlinear scheduled loop (`lesson`: the axis
// with its cubic term, the table's feedback with |u| <= 8; default table:
// the plant's design, default rate the plant's bound, 0.9 for the lesson)
// with rho(t) chosen by the search within |rho'| <= NU
// (lpv::FalsifyPlant: the schedule of the linearisation, then the
// nonlinear loop simulated from each amplitude; with --refine N, the
// schedule optimised on the nonlinear loop by N simulations per amplitude).
// --json prints "found", "growth_rate" (the largest nonlinear one),
// "amplitude", "runs" ([{amplitude, growth_rate (null when diverged),
// diverged, ok, refined, linearised_schedule_growth, evaluations}]),
// "linearised" (found, growth_rate, period, waypoints, dwells), "schedule"
// (period, waypoints, dwells of the largest growth's run), "trajectory" (its
// corners), "horizon", "seconds", "summary".
#include <cmath>
#include <iostream>
#include <memory>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "lpv/analysis/closed_loop.h"
#include "lpv/cli/commands.h"
#include "lpv/cli/option_parser.h"
#include "lpv/cli/output_path.h"
#include "lpv/analysis/certify_json.h"
#include "lpv/falsify/falsifier.h"
#include "lpv/falsify/nonlinear_falsifier.h"
#include "lpv/falsify/nonlinear_problem_file.h"
#include "lpv/core/input_file.h"
#include "lpv/model/problem_file.h"
#include "lpv/schedule/gain_table.h"
#include "lpv/sim/csv_writer.h"
#include "lpv/cli/number_parsing.h"
#include "lpv/plant/plant_workflows.h"

namespace lpv::cli {

namespace {

const std::string& Usage() {
  static const std::string usage = UsageText(Command("falsify"));
  return usage;
}

nlohmann::ordered_json Rows(const Eigen::MatrixXd& m) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

// Prints a nonlinear falsification (a registered plant's loop or a file's): --csv,
// --json or one line.
int ReportNonlinear(const ParsedOptions& parsed, const NonlinearFalsifyReport& r, double rate,
                    const std::string& title, const std::vector<std::string>& state_names) {
  if (const auto csv = parsed.Text("--csv")) {
    CsvTable out;
    out.header = {"t", "norm_x"};
    out.header.insert(out.header.end(), state_names.begin(), state_names.end());
    out.rows = r.states;
    WriteCsvFile(*csv, out, 15);
  }
  if (parsed.Flag("--json")) {
    using Json = nlohmann::ordered_json;
    Json j;
    j["found"] = r.found;
    j["growth_rate"] = NumberOrNull(r.growth_rate);
    j["amplitude"] = NumberOrNull(r.amplitude);
    Json runs = Json::array();
    for (const NonlinearRun& run : r.runs) {
      runs.push_back({{"amplitude", run.amplitude}, {"growth_rate", NumberOrNull(run.growth_rate)},
                      {"diverged", run.diverged}, {"ok", run.ok}, {"refined", run.refined},
                      {"linearised_schedule_growth", NumberOrNull(run.linearised_schedule_growth)},
                      {"evaluations", run.evaluations}});
    }
    j["runs"] = runs;
    const FalsifyReport& lin = r.linearised;
    Json w = Json::array();
    for (const Eigen::VectorXd& p : lin.schedule.waypoints) w.push_back(std::vector<double>(p.data(), p.data() + p.size()));
    j["linearised"] = {{"found", lin.found}, {"growth_rate", NumberOrNull(lin.growth_rate)},
                       {"period", lin.schedule.period}, {"waypoints", w}, {"dwells", lin.schedule.dwells}};
    Json sw = Json::array();
    for (const Eigen::VectorXd& p : r.schedule.waypoints) sw.push_back(std::vector<double>(p.data(), p.data() + p.size()));
    j["schedule"] = {{"period", r.schedule.period}, {"waypoints", sw}, {"dwells", r.schedule.dwells}};
    j["trajectory"] = Rows(r.trajectory.rows() > 0 ? r.trajectory : lin.trajectory);
    j["horizon"] = lin.horizon;
    j["rate"] = NumberOrNull(rate);
    j["seconds"] = r.seconds;
    j["summary"] = r.summary;
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::cout << title << ": " << r.summary << "\n";
  return 0;
}

NonlinearFalsifyOptions NonlinearOptions(const ParsedOptions& parsed, const FalsifyOptions& search) {
  NonlinearFalsifyOptions options;
  options.search = search;
  if (const auto text = parsed.Text("--amplitudes")) options.amplitudes = ParseNumberList("falsify", "--amplitudes", *text);
  options.refine_evaluations = static_cast<int>(parsed.Integer("--refine").value_or(0));
  return options;
}

// `lpv falsify PLANT ...`.
int RunFalsifyPlant(const ParsedOptions& parsed, FalsifyOptions search, const RegisteredPlant& plant) {
  if (std::isnan(search.rate)) search.rate = plant.default_rate;
  const NonlinearFalsifyOptions options = NonlinearOptions(parsed, search);
  std::shared_ptr<const GainTable> table;
  std::string subject = "the " + plant.design_name;
  if (const auto path = parsed.Text("--table")) {
    table = std::make_shared<const GainTable>(GainTable::Load(*path));
    subject = "table '" + *path + "'";
  } else {
    table = std::make_shared<const GainTable>(plant.design_table(plant.default_nodes));
  }
  const NonlinearFalsifyReport r = FalsifyPlant(plant, table, options);
  std::ostringstream title;
  title << "falsify " << plant.name << " (" << subject << ", |rho'| <= " << search.rate << ")";
  return ReportNonlinear(parsed, r, search.rate, title.str(), plant.state_names);
}

// `lpv falsify FILE ...` for an lpv-nonlinear/1 file.
int RunFalsifyNonlinearFile(const ParsedOptions& parsed, const NonlinearProblem& problem, const FalsifyOptions& search) {
  if (parsed.Has("--table")) throw UsageError{"--table applies to lpv-problem/1 files and registered plants\n" + Usage()};
  const NonlinearFalsifyOptions options = NonlinearOptions(parsed, search);
  const ScheduleSpace space = ScheduleSpace::FromParameters(problem.parameters, search.rate);
  const NonlinearFalsifyReport r = FalsifyNonlinear(problem.Loop(), space, options);
  return ReportNonlinear(parsed, r, search.rate, "falsify '" + problem.name + "' (nonlinear)", problem.states);
}

}  // namespace

int RunFalsify(const Args& args) {
  const ParsedOptions parsed(args, Command("falsify"));
  parsed.RequirePositional(1, "FILE or PLANT");
  CheckOutputOptions(parsed, {"--csv"});
  FalsifyOptions options;
  options.progress = StderrProgress(parsed, "falsify");
  options.rate = parsed.Number("--rate").value_or(std::numeric_limits<double>::quiet_NaN());
  options.horizon = parsed.Number("--horizon").value_or(0.0);
  options.max_waypoints = static_cast<int>(parsed.Integer("--waypoints").value_or(options.max_waypoints));
  options.random_starts = static_cast<int>(parsed.Integer("--starts").value_or(options.random_starts));
  options.seed = static_cast<std::uint64_t>(parsed.Integer("--seed").value_or(1));
  const std::string file = parsed.positional()[0];
  if (const RegisteredPlant* plant = FindPlant(file)) return RunFalsifyPlant(parsed, options, *plant);
  const std::string text = ReadInputFile(file, "problem file");
  if (IsNonlinearProblemText(text)) return RunFalsifyNonlinearFile(parsed, ParseNonlinearProblem(text, file), options);
  if (parsed.Has("--amplitudes") || parsed.Has("--refine")) {
    throw UsageError{"--amplitudes and --refine apply to nonlinear loops (registered plants, lpv-nonlinear/1 files) only\n" +
                     Usage()};
  }
  const LpvProblem problem = ParseProblem(text, file);
  std::string subject = problem.model.name();
  FalsifyReport r;
  if (const auto table_path = parsed.Text("--table")) {
    // The closed loop A - Bu K with K interpolated as the runtime does.
    const GainTable table = GainTable::Load(*table_path);
    const MatrixFunctionPtr closed = ClosedLoopFunction(problem.model, table, file);
    r = Falsify(*closed, ScheduleSpace::FromParameters(problem.model.parameters(), options.rate), options);
    subject += "' with table '" + *table_path;
  } else {
    r = FalsifyModel(problem.model, options);
  }
  if (const auto csv = parsed.Text("--csv")) {
    CsvTable table;
    table.header.push_back("t");
    for (const std::string& name : r.space.names) table.header.push_back(name);
    table.header.push_back("norm_x");
    for (std::size_t i = 0; i < problem.model.n_states(); ++i) table.header.push_back("x" + std::to_string(i));
    const Eigen::Index rows = std::min(r.trajectory.rows(), r.states.rows());
    table.rows.resize(rows, r.trajectory.cols() + r.states.cols() - 1);
    for (Eigen::Index k = 0; k < rows; ++k) {
      table.rows.row(k).head(r.trajectory.cols()) = r.trajectory.row(k);
      table.rows.row(k).tail(r.states.cols() - 1) = r.states.row(k).tail(r.states.cols() - 1);
    }
    WriteCsvFile(*csv, table, 15);
  }
  if (parsed.Flag("--json")) {
    using Json = nlohmann::ordered_json;
    Json j;
    j["found"] = r.found;
    j["growth_rate"] = r.growth_rate;
    j["growth_rate_optimizer"] = r.growth_rate_magnus;
    j["simulated_growth_rate"] = r.simulated_growth_rate;
    j["period"] = r.schedule.period;
    Json w = Json::array();
    for (const Eigen::VectorXd& p : r.schedule.waypoints) w.push_back(std::vector<double>(p.data(), p.data() + p.size()));
    j["waypoints"] = w;
    j["dwells"] = r.schedule.dwells;
    Json m = Json::array();
    for (Eigen::Index k = 0; k < r.multipliers.size(); ++k) m.push_back({r.multipliers(k).real(), r.multipliers(k).imag()});
    j["multipliers"] = m;
    j["coordinates"] = r.space.names;
    j["horizon"] = r.horizon;
    j["trajectory"] = Rows(r.trajectory);
    j["evaluations"] = r.evaluations;
    j["starts"] = r.starts;
    j["seconds"] = r.seconds;
    j["summary"] = r.summary;
    j["file"] = file;
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::cout << "falsify '" << subject << "': " << r.summary << "\n";
  for (std::size_t k = 0; k < r.schedule.waypoints.size(); ++k) {
    std::cout << "  waypoint " << k + 1 << ":" << (r.schedule.waypoints[k].size() == 0 ? " (no parameters)" : "");
    for (Eigen::Index j = 0; j < r.schedule.waypoints[k].size(); ++j) {
      std::cout << " " << r.space.names[static_cast<std::size_t>(j)] << "=" << r.schedule.waypoints[k](j);
    }
    std::cout << "; dwell " << r.schedule.dwells[k] << " s, then " << r.schedule.legs[k] << " s to the next\n";
  }
  std::cout << "  Floquet multipliers:";
  for (Eigen::Index k = 0; k < r.multipliers.size(); ++k) std::cout << " " << r.multipliers(k);
  std::cout << "\n";
  return 0;
}

}  // namespace lpv::cli
