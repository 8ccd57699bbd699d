#include "lpv/campaign/campaign_plant.h"

#include <stdexcept>
#include <utility>

#include "lpv/core/internal/named_registry.h"

namespace lpv {

namespace {

internal::NamedRegistry<RegisteredCampaignPlant>& Registry() {
  static internal::NamedRegistry<RegisteredCampaignPlant> registry;
  return registry;
}

}  // namespace

void RegisterCampaignPlant(RegisteredCampaignPlant plant) {
  if (plant.name.empty() || plant.name == "model") {
    throw std::invalid_argument("RegisterCampaignPlant: a plant needs a name other than \"model\"");
  }
  if (!plant.make_table || !plant.run || !plant.validate_nodes || plant.states == 0 ||
      plant.uncertainty_factors.size() > 3) {
    throw std::invalid_argument("RegisterCampaignPlant: plant '" + plant.name +
                                "' needs make_table, run, validate_nodes, states > 0 and at most 3 factors");
  }
  const std::string name = plant.name;
  Registry().Put(name, std::move(plant));
}

const RegisteredCampaignPlant* FindCampaignPlant(const std::string& name) { return Registry().Find(name); }

std::vector<std::string> CampaignPlantNames() { return Registry().Names(); }

}  // namespace lpv
