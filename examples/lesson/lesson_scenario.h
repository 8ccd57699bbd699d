// The lesson's closed-loop scenario through the lpv runtime (§10, §11):
// raw schedule -> ScheduleConditioner (tau 0.25 s, rate limit 0.9 /s,
// envelope [0, 1]) -> ScheduledController (lesson gain table, |u| <= 8) ->
// ClosedLoopSimulator with the chosen integrator. The plant is driven by the
// raw schedule held over each interval (the lesson integrates with
// rho_raw(t_k)); the controller by the conditioned one. x(0) = 0.
#ifndef LPV_EXAMPLES_LESSON_LESSON_SCENARIO_H_
#define LPV_EXAMPLES_LESSON_LESSON_SCENARIO_H_

#include <memory>
#include <string>
#include <vector>

#include "lpv/schedule/schedule_conditioner.h"
#include "lpv/sim/closed_loop_simulator.h"
#include "lpv/sim/csv_writer.h"
#include "lpv/sim/integrator.h"
#include "examples/lesson/lesson_axis.h"
#include "examples/lesson/lesson_design.h"

namespace lpv::lesson {

/// Options of the lesson scenario.
struct LessonScenarioOptions {
  std::vector<double> nodes = DefaultLessonNodes();  ///< design nodes (ValidateLessonNodes).
  double dt = kDefaultDt;                            ///< sample period [s].
  double duration = kDefaultDuration;                ///< final time [s].
  bool record = true;                                ///< record the trace (for CSV).
  /// A gain table to run instead of the pole-placement design at `nodes`
  /// (e.g. a synthesised one): one axis "rho" inside the envelope [0, 1],
  /// 2 states, 1 input, 1 reference (K 1 x 2, Kr 1 x 1). Null: the design.
  std::shared_ptr<const GainTable> table;
};

/// A configured scenario: owns the plant, the gain table, the conditioner
/// and the controller, so that it can be run repeatedly (for benchmarks)
/// without rebuilding them.
class LessonScenario {
 public:
  /// Throws InputError for bad nodes, dt or duration, or a table of the
  /// wrong shape (messages name the field and the value).
  explicit LessonScenario(LessonScenarioOptions options = {});
  ~LessonScenario();
  LessonScenario(const LessonScenario&) = delete;
  LessonScenario& operator=(const LessonScenario&) = delete;

  /// Runs the scenario once with `integrator` (Initialize is called).
  SimulationResult Run(Integrator& integrator);

  const LessonScenarioOptions& options() const { return options_; }
  const GainTable& table() const;
  /// The node gains of the design (same order as the nodes), or of the
  /// given table (its nodes).
  const std::vector<LessonNodeGains>& node_gains() const { return node_gains_; }

 private:
  struct Runtime;
  LessonScenarioOptions options_;
  std::vector<LessonNodeGains> node_gains_;
  std::unique_ptr<Runtime> runtime_;
};

/// The lesson's schedule conditioner (one channel "rho": envelope [0, 1],
/// tau 0.25 s, rate limit 0.9 /s) at sample period dt.
ConditionerOptions LessonConditionerOptions(double dt);

/// One-shot convenience: LessonScenario(options).Run(integrator).
SimulationResult RunLessonScenario(const LessonScenarioOptions& options, Integrator& integrator);

/// The lesson's CSV columns, in order:
/// time,reference,position,rate,tracking_error,control,rho_raw,rho_filtered,k1,k2,kr.
const std::vector<std::string>& LessonCsvHeader();

/// The trace of a lesson run in the lesson's CSV layout (one row per sample).
CsvTable LessonCsvTable(const SimulationTrace& trace);

}  // namespace lpv::lesson

#endif  // LPV_EXAMPLES_LESSON_LESSON_SCENARIO_H_
