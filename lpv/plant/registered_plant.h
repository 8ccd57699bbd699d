// Plants built into a program (C++), named on the command line beside the
// problem files: `lpv certify|rates|falsify|synthesize|simulate NAME`, an
// evidence package's subject, a campaign's "scenario". The library knows
// none by name: a plant is registered by the code that provides it (the
// lesson's axis: lpv::lesson::RegisterLesson in
// examples/lesson/lesson_registration.h, called by the `lpv` program), and
// every workflow over it (plant_workflows.h) reads only what it declares
// here.
//
// A registered plant is one scheduled loop: a single gain table over its
// envelope, the linearisation A(rho), Bu(rho) about the trims that table
// holds, the nonlinear loop with that table's feedback, and a sampled-data
// simulation through the library's runtime.
//
// Thread safety: registering and looking up are safe from any thread;
// register before use (a plant registered again replaces its entry in place).
#ifndef LPV_PLANT_REGISTERED_PLANT_H_
#define LPV_PLANT_REGISTERED_PLANT_H_

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "lpv/analysis/matrix_function.h"
#include "lpv/campaign/campaign_plant.h"
#include "lpv/falsify/nonlinear_falsifier.h"
#include "lpv/model/parameter.h"
#include "lpv/schedule/gain_table.h"
#include "lpv/sim/closed_loop_simulator.h"
#include "lpv/sim/csv_writer.h"
#include "lpv/sim/integrator.h"

namespace lpv {

/// One sampled-data run of a registered plant.
struct PlantSimulationRequest {
  /// The table run; null: the plant's own design at `nodes`.
  std::shared_ptr<const GainTable> table;
  std::vector<double> nodes;  ///< design nodes (empty: the plant's default_nodes); ignored with a table
  double dt = std::numeric_limits<double>::quiet_NaN();        ///< sample period [s] (NaN: default_dt)
  double duration = std::numeric_limits<double>::quiet_NaN();  ///< final time [s] (NaN: default_duration)
  bool record = false;        ///< keep the trace (for trace_csv)
};

/// What a run returns: the table that ran and the simulator's result.
struct PlantSimulation {
  std::shared_ptr<const GainTable> table;
  SimulationResult result;
};

/// What a plant declares. Every function is required unless marked optional
/// (RegisterPlant checks).
struct RegisteredPlant {
  std::string name;         ///< the name on the command line, e.g. "lesson"
  std::string description;  ///< for messages: "the lesson's scheduled second-order axis"
  std::string title;        ///< short, for report headers: "lesson axis"
  std::string design_name;  ///< its own table in reports: "lesson's pole-placement table"
  std::vector<std::string> state_names;  ///< the loop's states, in order (CSV columns)

  /// Design nodes when none are given, and their check (throws InputError
  /// naming `source`).
  std::vector<double> default_nodes;
  std::function<void(const std::vector<double>& nodes, const std::string& source)> validate_nodes;
  /// The implementation's rate bound on the schedule [1/s] (the default of
  /// every rate argument).
  double default_rate = 0.0;
  /// The scheduling parameters over the envelope with |rate| <= `rate` and
  /// `nodes` as their grid (throws InputError for a negative rate or nodes
  /// outside the envelope).
  std::function<ParameterSet(double rate, const std::vector<double>& nodes)> parameters;
  /// The linearisation about the table's trims: A(rho) (n x n), Bu(rho) (n x m).
  MatrixFunctionPtr state_matrix;
  MatrixFunctionPtr input_matrix;
  /// The output tracked by Kr in a synthesis (p x n; empty: no reference gain).
  Eigen::MatrixXd tracked_output;

  /// The plant's own table at `nodes` (validated by validate_nodes).
  std::function<GainTable(const std::vector<double>& nodes)> design_table;
  /// Throws InputError (naming `source`) when `table` does not fit the plant
  /// (axes, sizes, nodes outside the envelope).
  std::function<void(const GainTable& table, const std::string& source)> check_table;
  /// The nonlinear loop closed by the table's feedback (its linearisation
  /// the interpolated A - Bu K), for lpv::FalsifyNonlinear.
  std::function<NonlinearLoop(std::shared_ptr<const GainTable> table)> nonlinear_loop;

  /// The sampled-data loop through the runtime (throws InputError for bad
  /// nodes, dt, duration or table).
  double default_dt = 0.0;        ///< [s]
  double default_duration = 0.0;  ///< [s]
  std::function<PlantSimulation(const PlantSimulationRequest& request, Integrator& integrator)> simulate;
  /// The trace of a recorded run as CSV columns (the plant's layout).
  std::function<CsvTable(const SimulationTrace& trace)> trace_csv;

  /// Optional: what campaigns of this plant may say, and how their runs are
  /// simulated. RegisterPlant fills its name, description, nodes, node check
  /// and table from the fields above and registers it (campaign_plant.h).
  std::optional<RegisteredCampaignPlant> campaign;
};

/// Registers `plant` under plant.name (replacing a plant of that name), and
/// its campaign part. Throws std::invalid_argument for an empty name, the
/// reserved "model", or a missing function or matrix.
void RegisterPlant(RegisteredPlant plant);
/// The plant registered under `name`, or nullptr.
const RegisteredPlant* FindPlant(const std::string& name);
/// The registered names, sorted (for messages).
std::vector<std::string> PlantNames();
/// "lesson" or "lesson, arm" (for messages such as "known: ...").
std::string PlantNameList();

}  // namespace lpv

#endif  // LPV_PLANT_REGISTERED_PLANT_H_
