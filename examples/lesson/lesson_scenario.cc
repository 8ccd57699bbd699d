#include "examples/lesson/lesson_scenario.h"

#include <memory>
#include <utility>

#include "lpv/core/error.h"
#include "lpv/schedule/schedule_conditioner.h"
#include "lpv/schedule/scheduled_controller.h"

namespace lpv::lesson {

struct LessonScenario::Runtime {
  LessonAxisPlant plant;
  std::shared_ptr<const GainTable> table;
  ScheduleConditioner conditioner;
  ScheduledController controller;

  Runtime(std::shared_ptr<const GainTable> gain_table, ConditionerOptions conditioner_options,
          ActuatorLimits limits)
      : table(std::move(gain_table)),
        conditioner(std::move(conditioner_options)),
        controller(table, std::move(limits)) {}
};

namespace {

ActuatorLimits LessonLimits() {
  ActuatorLimits limits;
  limits.u_min = Eigen::VectorXd::Constant(1, -kControlLimit);
  limits.u_max = Eigen::VectorXd::Constant(1, kControlLimit);
  return limits;
}

SimulationOptions ToSimulationOptions(const LessonScenarioOptions& options) {
  SimulationOptions sim;
  sim.dt = options.dt;
  sim.duration = options.duration;
  sim.record = options.record;
  sim.tracked_states = {0};
  return sim;
}

}  // namespace

ConditionerOptions LessonConditionerOptions(double dt) {
  ConditionerOptions options;
  options.dt = dt;
  ConditionerChannel channel;
  channel.name = "rho";
  channel.min = kEnvelopeMin;
  channel.max = kEnvelopeMax;
  channel.tau = kScheduleTau;
  channel.rate_limit = kScheduleRateLimit;
  options.channels.push_back(channel);
  return options;
}

LessonScenario::LessonScenario(LessonScenarioOptions options) : options_(std::move(options)) {
  std::string error;
  if (!ToSimulationOptions(options_).IsValid(&error)) throw InputError(error);
  std::shared_ptr<const GainTable> table = options_.table;
  if (table) {
    const char* source = "lesson scenario: table";
    if (table->grid().dims() != 1 || table->grid().axis(0).name != "rho" || table->n_states() != 2 ||
        table->n_inputs() != 1 || table->n_references() != 1) {
      ThrowInputError(source, "grid, states, inputs, references",
                      "must have one axis 'rho', 2 states, 1 input and 1 reference");
    }
    const std::vector<double>& points = table->grid().axis(0).points;
    ValidateLessonNodes(points, source);
    options_.nodes = points;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const GainNode& node = table->node(i);
      node_gains_.push_back({points[i], node.K(0, 0), node.K(0, 1), node.Kr(0, 0)});
    }
  } else {
    node_gains_ = DesignLessonNodes(options_.nodes);
    table = std::make_shared<const GainTable>(MakeLessonGainTable(options_.nodes));
  }
  runtime_ = std::make_unique<Runtime>(std::move(table), LessonConditionerOptions(options_.dt),
                                       LessonLimits());
}

LessonScenario::~LessonScenario() = default;

const GainTable& LessonScenario::table() const { return *runtime_->table; }

SimulationResult LessonScenario::Run(Integrator& integrator) {
  ClosedLoopSignals signals;
  signals.reference = [](double t, double* r) { r[0] = LessonReference(t); };
  signals.schedule = [](double t, const double* /*x*/, double* rho_raw) {
    rho_raw[0] = LessonRawSchedule(t);
  };
  // plant_parameters left empty: the plant is driven by the raw schedule.
  ClosedLoopSimulator simulator(runtime_->plant, runtime_->conditioner, runtime_->controller,
                                integrator, std::move(signals), ToSimulationOptions(options_));
  return simulator.Run(Eigen::VectorXd::Zero(2));
}

SimulationResult RunLessonScenario(const LessonScenarioOptions& options, Integrator& integrator) {
  LessonScenario scenario(options);
  return scenario.Run(integrator);
}

const std::vector<std::string>& LessonCsvHeader() {
  static const std::vector<std::string> header = {
      "time",         "reference", "position", "rate", "tracking_error", "control", "rho_raw",
      "rho_filtered", "k1",        "k2",       "kr"};
  return header;
}

CsvTable LessonCsvTable(const SimulationTrace& trace) {
  if (trace.state.cols() != 2 || trace.reference.cols() != 1 || trace.control.cols() != 1 ||
      trace.schedule_raw.cols() != 1 || trace.gains.cols() < 3) {
    ThrowInputError("lesson csv", "trace", "is not a lesson trace (wrong column counts)");
  }
  CsvTable table;
  table.header = LessonCsvHeader();
  const auto rows = static_cast<Eigen::Index>(trace.samples());
  table.rows.resize(rows, 11);
  table.rows.col(0) = trace.time;
  table.rows.col(1) = trace.reference.col(0);
  table.rows.col(2) = trace.state.col(0);
  table.rows.col(3) = trace.state.col(1);
  table.rows.col(4) = trace.tracking_error.col(0);
  table.rows.col(5) = trace.control.col(0);
  table.rows.col(6) = trace.schedule_raw.col(0);
  table.rows.col(7) = trace.schedule_filtered.col(0);
  // Packed gains: K = [k1 k2] (row-major 1x2), then Kr = [kr].
  table.rows.col(8) = trace.gains.col(0);
  table.rows.col(9) = trace.gains.col(1);
  table.rows.col(10) = trace.gains.col(2);
  return table;
}

}  // namespace lpv::lesson
