#include "examples/lesson/lesson_registration.h"

#include <memory>
#include <mutex>

#include "lpv/campaign/campaign_plant.h"
#include "lpv/campaign/time_signal.h"
#include "examples/lesson/lesson_axis.h"
#include "examples/lesson/lesson_campaign.h"
#include "examples/lesson/lesson_design.h"

namespace lpv::lesson {

void RegisterLesson() {
  static std::once_flag once;
  std::call_once(once, [] {
    RegisterTimeSignal("lesson_schedule", [](double t) { return LessonRawSchedule(t); });
    RegisterTimeSignal("lesson_reference", [](double t) { return LessonReference(t); }, {8.0});  // its step
    RegisteredCampaignPlant plant;
    plant.name = "lesson";
    plant.description = "the lesson's scheduled second-order axis";
    plant.states = 2;
    plant.control_limit = kControlLimit;
    plant.default_nodes = DefaultLessonNodes();
    plant.validate_nodes = [](const std::vector<double>& nodes, const std::string& source) {
      ValidateLessonNodes(nodes, source);
    };
    plant.uncertainty_factors = {"a", "b", "g"};
    plant.last_factor_is_input_gain = true;
    plant.default_schedule = "lesson_schedule";
    plant.default_reference = "lesson_reference";
    plant.make_table = [](const std::vector<double>& nodes) {
      return std::make_shared<const GainTable>(MakeLessonGainTable(nodes));
    };
    plant.run = [](const Campaign& campaign, const CampaignRun& run, std::shared_ptr<const GainTable> table,
                   Integrator& integrator) { return RunLessonCampaign(campaign, run, std::move(table), integrator); };
    RegisterCampaignPlant(std::move(plant));
  });
}

}  // namespace lpv::lesson
