#include "lpv/campaign/campaign_plant.h"

#include <algorithm>
#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

namespace lpv {

namespace {

std::map<std::string, RegisteredCampaignPlant>& Registry() {
  static std::map<std::string, RegisteredCampaignPlant> registry;
  return registry;
}

std::mutex& RegistryMutex() {
  static std::mutex mutex;
  return mutex;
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
  const std::lock_guard<std::mutex> lock(RegistryMutex());
  const std::string name = plant.name;
  Registry()[name] = std::move(plant);
}

const RegisteredCampaignPlant* FindCampaignPlant(const std::string& name) {
  const std::lock_guard<std::mutex> lock(RegistryMutex());
  const auto it = Registry().find(name);
  return it == Registry().end() ? nullptr : &it->second;
}

std::vector<std::string> CampaignPlantNames() {
  const std::lock_guard<std::mutex> lock(RegistryMutex());
  std::vector<std::string> names;
  for (const auto& entry : Registry()) names.push_back(entry.first);
  return names;
}

}  // namespace lpv
