// What `lpv certify`, `lpv search`, `lpv gain` and `lpv certify lesson`
// share: the certification options on the command line, the solver by name,
// the closed loop of --table, and the report for people.
#ifndef LPV_CLI_CERTIFY_SUPPORT_H_
#define LPV_CLI_CERTIFY_SUPPORT_H_

#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <string>

#include "lpv/analysis/certify.h"
#include "lpv/analysis/matrix_function.h"
#include "lpv/analysis/table_certification.h"
#include "lpv/cli/option_parser.h"
#include "lpv/lmi/lmi_solver.h"
#include "lpv/model/lpv_model.h"
#include "lpv/plant/registered_plant.h"
#include "lpv/schedule/gain_table.h"
#include "lpv/synthesis/synthesis.h"

namespace lpv::cli {

struct CertifySetup {
  CertifyOptions options;
  std::string solver = "ipopt";
};

/// Reads the options certify and search share (--lyapunov, --decay,
/// --condition-bound, --solver, --max-cells, --polya, --whole-set,
/// --rate-term, --max-scalars, --no-nested; command_spec.cc): UsageError
/// for bad values, InputError for a bad --lyapunov class.
CertifySetup ParseCertifySetup(const ParsedOptions& parsed);

/// "lpv COMMAND ARGS..." for the record of an evidence package.
std::string CommandLine(const std::string& command, const Args& args);

/// "ipopt" or "csdp" (UsageError otherwise).
std::unique_ptr<LmiSolver> MakeNamedSolver(const std::string& name);

/// The closed loop of `--table TABLE.json` with a problem file's plant, as
/// `lpv certify`, `lpv search` and `lpv gain` take it.
struct TableLoop {
  std::string bytes;                     ///< the table file as read
  std::shared_ptr<const GainTable> table;
  MatrixFunctionPtr closed;              ///< A - Bu K, K as the runtime interpolates it
  MatrixFunctionPtr gain;                ///< K(rho)
};
/// Reads and checks the table against `model` (from `model_path`):
/// InputError naming the file for an unreadable or mismatched table, a
/// polytopic model, or a model without Bu.
TableLoop LoadTableLoop(const LpvModel& model, const std::string& model_path, const std::string& table_path);

/// The design nodes of a registered plant's command: --nodes (a list,
/// checked by the plant; messages name `command`, e.g. "certify lesson"), or
/// the plant's default nodes.
std::vector<double> ParsePlantNodes(const ParsedOptions& parsed, const RegisteredPlant& plant,
                                    const std::string& command);

/// `lpv certify PLANT ...` for a registered plant (certify_plant.cc), given
/// the parsed options.
int RunCertifyPlant(const ParsedOptions& parsed, const Args& args, const RegisteredPlant& plant);

/// The synthesis options `lpv synthesize FILE` and `lpv synthesize lesson`
/// share (--lyapunov, --decay with the given default, --effort, --damping,
/// --max-frequency; synthesize_command.cc). UsageError or InputError for
/// bad values.
SynthesisOptions ParseSynthesisOptions(const ParsedOptions& parsed, double default_decay);
/// The "region" object of their JSON output.
nlohmann::ordered_json RegionJson(const RegionCheck& region);

/// `lpv synthesize PLANT ...` for a registered plant (synthesize_plant.cc),
/// given the parsed options.
int RunSynthesizePlant(const ParsedOptions& parsed, const RegisteredPlant& plant);

/// One channel's margins as JSON: "closed_loop_stable",
/// "open_loop_unstable_poles", "gain_margin", "lower_gain_margin",
/// "upper_gain_margin" (factors; null for infinite), "lower_gain_margin_db",
/// "upper_gain_margin_db", "gain_margin_frequency", "phase_margin_deg",
/// "phase_margin_frequency", "disk_margin", "disk_lower_gain",
/// "disk_upper_gain", "disk_phase_margin_deg", "disk_margin_frequency".
nlohmann::ordered_json LoopMarginsJson(const LoopMargins& m);
/// The "loop_margins" object of `lpv certify --table` and `lpv certify
/// lesson`: the worst figures over the dense set and where.
nlohmann::ordered_json TableMarginJson(const TableMarginReport& r);
/// The multi-line report of `lpv certify`.
void PrintCertifyReport(std::ostream& out, const std::string& name, const CertifyReport& report,
                        double decay);

}  // namespace lpv::cli

#endif  // LPV_CLI_CERTIFY_SUPPORT_H_
