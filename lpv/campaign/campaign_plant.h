// Plants built into a program (C++) that verification campaigns can name as
// their "scenario" (lpv-campaign/1, docs/formats.md), beside the file-based
// scenario "model". The library knows none by name: a plant is registered
// by the code that provides it, usually as the campaign part of a
// registered plant (lpv/plant/registered_plant.h, RegisterPlant fills the
// name, nodes and table; the lesson's loop: lpv::lesson::RegisterLesson in
// examples/lesson/lesson_registration.h, called by the `lpv` program), so
// campaigns, their loader and their runner branch on what a registered plant
// declares, never on its name.
//
// Thread safety: registering and looking up are safe from any thread; register
// before loading campaigns that name the plant (a plant registered again
// replaces its entry in place, which a running campaign may be reading).
#ifndef LPV_CAMPAIGN_CAMPAIGN_PLANT_H_
#define LPV_CAMPAIGN_CAMPAIGN_PLANT_H_

#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "lpv/campaign/campaign.h"
#include "lpv/campaign/campaign_result.h"
#include "lpv/schedule/gain_table.h"
#include "lpv/sim/integrator.h"

namespace lpv {

/// What a campaign file of a registered plant may say, and how its runs are
/// simulated.
struct RegisteredCampaignPlant {
  std::string name;         ///< the "scenario" that names it, e.g. "lesson"
  std::string description;  ///< for messages: "the lesson's scheduled second-order axis"
  std::size_t states = 0;   ///< state dimension (sensor faults index it)
  double control_limit = std::numeric_limits<double>::infinity();  ///< |u| limit of the actuator
  /// Nodes of the gain table the plant designs when the file gives none, and
  /// their check (throws InputError naming `source`).
  std::vector<double> default_nodes;
  std::function<void(const std::vector<double>& nodes, const std::string& source)> validate_nodes;
  /// Keys of monte_carlo.uncertainty: up to three coefficient factors drawn
  /// into CampaignRun::scale_a, scale_b and scale_g, in this order; the
  /// last must stay > 0 when `last_factor_is_input_gain` (an input gain
  /// keeps its sign).
  std::vector<std::string> uncertainty_factors;
  bool last_factor_is_input_gain = true;
  /// Time-signal types (RegisterTimeSignal) of a run's schedule and
  /// reference when the file gives none.
  std::string default_schedule;
  std::string default_reference;
  /// The plant's gain table at the campaign's nodes (made once per campaign).
  std::function<std::shared_ptr<const GainTable>(const std::vector<double>& nodes)> make_table;
  /// One run (deterministic for the run; any thread, one integrator each).
  std::function<CampaignResult(const Campaign&, const CampaignRun&, std::shared_ptr<const GainTable>, Integrator&)>
      run;
};

/// Registers `plant` under plant.name (replacing a plant of that name).
/// Throws std::invalid_argument for an empty name, the reserved "model", or
/// missing functions.
void RegisterCampaignPlant(RegisteredCampaignPlant plant);
/// The plant registered under `name`, or nullptr.
const RegisteredCampaignPlant* FindCampaignPlant(const std::string& name);
/// The registered names, sorted (for messages).
std::vector<std::string> CampaignPlantNames();

}  // namespace lpv

#endif  // LPV_CAMPAIGN_CAMPAIGN_PLANT_H_
