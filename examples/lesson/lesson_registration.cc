#include "examples/lesson/lesson_registration.h"

#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "lpv/campaign/time_signal.h"
#include "lpv/core/error.h"
#include "lpv/plant/registered_plant.h"
#include "examples/lesson/lesson_axis.h"
#include "examples/lesson/lesson_campaign.h"
#include "examples/lesson/lesson_design.h"
#include "examples/lesson/lesson_falsify.h"
#include "examples/lesson/lesson_lpv.h"
#include "examples/lesson/lesson_scenario.h"

namespace lpv::lesson {

namespace {

RegisteredCampaignPlant CampaignPart() {
  RegisteredCampaignPlant plant;
  plant.control_limit = kControlLimit;
  plant.uncertainty_factors = {"a", "b", "g"};
  plant.last_factor_is_input_gain = true;
  plant.default_schedule = "lesson_schedule";
  plant.default_reference = "lesson_reference";
  plant.run = [](const Campaign& campaign, const CampaignRun& run, std::shared_ptr<const GainTable> table,
                 Integrator& integrator) { return RunLessonCampaign(campaign, run, std::move(table), integrator); };
  return plant;
}

PlantSimulation Simulate(const PlantSimulationRequest& request, Integrator& integrator) {
  LessonScenarioOptions options;
  if (!request.nodes.empty()) options.nodes = request.nodes;
  if (!std::isnan(request.dt)) options.dt = request.dt;
  if (!std::isnan(request.duration)) options.duration = request.duration;
  options.record = request.record;
  options.table = request.table;
  LessonScenario scenario(options);
  PlantSimulation out;
  out.result = scenario.Run(integrator);
  out.table = request.table ? request.table : std::make_shared<const GainTable>(scenario.table());
  return out;
}

}  // namespace

void RegisterLesson() {
  static std::once_flag once;
  std::call_once(once, [] {
    RegisterTimeSignal("lesson_schedule", [](double t) { return LessonRawSchedule(t); });
    RegisterTimeSignal("lesson_reference", [](double t) { return LessonReference(t); }, {8.0});  // its step
    RegisteredPlant plant;
    plant.name = "lesson";
    plant.description = "the lesson's scheduled second-order axis";
    plant.title = "lesson axis";
    plant.design_name = "lesson's pole-placement table";
    plant.state_names = {"position", "rate"};
    plant.default_nodes = DefaultLessonNodes();
    plant.validate_nodes = [](const std::vector<double>& nodes, const std::string& source) {
      ValidateLessonNodes(nodes, source);
    };
    plant.default_rate = kScheduleRateLimit;
    plant.parameters = [](double rate, const std::vector<double>& nodes) { return LessonParameters(rate, nodes); };
    plant.state_matrix = LessonStateMatrix();
    plant.input_matrix = LessonInputMatrix();
    plant.tracked_output = Eigen::MatrixXd(1, 2);
    plant.tracked_output << 1.0, 0.0;  // the position
    plant.design_table = [](const std::vector<double>& nodes) { return MakeLessonGainTable(nodes); };
    plant.check_table = [](const GainTable& table, const std::string& source) {
      if (table.grid().dims() != 1 || table.nodes().front().K.rows() != 1 || table.nodes().front().K.cols() != 2) {
        ThrowInputError(source, "grid", "the lesson's plant needs a table over one parameter (rho) with a 1 x 2 K");
      }
    };
    plant.nonlinear_loop = [](std::shared_ptr<const GainTable> table) { return LessonNonlinearLoop(std::move(table)); };
    plant.default_dt = kDefaultDt;
    plant.default_duration = kDefaultDuration;
    plant.simulate = Simulate;
    plant.trace_csv = [](const SimulationTrace& trace) { return LessonCsvTable(trace); };
    plant.campaign = CampaignPart();
    RegisterPlant(std::move(plant));
  });
}

}  // namespace lpv::lesson
