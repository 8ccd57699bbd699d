#include "lpv/plant/registered_plant.h"

#include <stdexcept>
#include <utility>

#include "lpv/core/internal/named_registry.h"

namespace lpv {

namespace {

internal::NamedRegistry<RegisteredPlant>& Registry() {
  static internal::NamedRegistry<RegisteredPlant> registry;
  return registry;
}

}  // namespace

void RegisterPlant(RegisteredPlant plant) {
  if (plant.name.empty() || plant.name == "model") {
    throw std::invalid_argument("RegisterPlant: a plant needs a name other than \"model\"");
  }
  if (!plant.validate_nodes || !plant.parameters || !plant.state_matrix || !plant.input_matrix ||
      !plant.design_table || !plant.check_table || !plant.nonlinear_loop || !plant.simulate || !plant.trace_csv ||
      plant.default_nodes.empty() || plant.state_names.empty()) {
    throw std::invalid_argument("RegisterPlant: plant '" + plant.name +
                                "' needs default nodes, state names, its matrices and every function");
  }
  if (plant.campaign) {
    RegisteredCampaignPlant campaign = *plant.campaign;
    campaign.name = plant.name;
    campaign.description = plant.description;
    campaign.states = plant.state_names.size();
    campaign.default_nodes = plant.default_nodes;
    campaign.validate_nodes = plant.validate_nodes;
    auto design = plant.design_table;
    campaign.make_table = [design](const std::vector<double>& nodes) {
      return std::make_shared<const GainTable>(design(nodes));
    };
    RegisterCampaignPlant(std::move(campaign));
  }
  const std::string name = plant.name;
  Registry().Put(name, std::move(plant));
}

const RegisteredPlant* FindPlant(const std::string& name) { return Registry().Find(name); }

std::vector<std::string> PlantNames() { return Registry().Names(); }

std::string PlantNameList() {
  std::string out;
  for (const std::string& name : PlantNames()) out += (out.empty() ? "" : ", ") + name;
  return out.empty() ? "none registered" : out;
}

}  // namespace lpv
