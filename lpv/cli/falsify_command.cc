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
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "lpv/analysis/closed_loop.h"
#include "lpv/cli/commands.h"
#include "lpv/cli/option_parser.h"
#include "lpv/falsify/falsifier.h"
#include "lpv/model/problem_file.h"
#include "lpv/schedule/gain_table.h"
#include "lpv/sim/csv_writer.h"

namespace lpv::cli {

namespace {

constexpr const char* kUsage =
    "usage: lpv falsify FILE [--table T.json] [--rate NU] [--horizon T] [--waypoints K] [--starts N] [--seed S] [--csv FILE] [--json]";

nlohmann::ordered_json Rows(const Eigen::MatrixXd& m) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

int RunFalsify(const Args& args) {
  const ParsedOptions parsed(args, {"--json"}, {"--rate", "--horizon", "--waypoints", "--starts", "--seed", "--csv", "--table"},
                             kUsage);
  parsed.RequirePositional(1, "FILE");
  FalsifyOptions options;
  options.rate = parsed.Number("--rate", 0.0, 1e12).value_or(std::numeric_limits<double>::quiet_NaN());
  options.horizon = parsed.Number("--horizon", 0.0, 1e9, true).value_or(0.0);
  options.max_waypoints = static_cast<int>(parsed.Integer("--waypoints", 1, 8).value_or(options.max_waypoints));
  options.random_starts = static_cast<int>(parsed.Integer("--starts", 0, 10000).value_or(options.random_starts));
  options.seed = static_cast<std::uint64_t>(parsed.Integer("--seed", 0, 1L << 53).value_or(1));
  const std::string file = parsed.positional()[0];
  const LpvProblem problem = LoadProblemFile(file);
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
    std::cout << "  waypoint " << k + 1 << ":";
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
