#include "src/plants/plant_registry.h"

#include <stdexcept>
#include <utility>

#include "src/plants/analytic_plant.h"
#include "src/plants/arm_plant.h"

namespace taskff {
namespace {

std::vector<std::pair<std::string, PlantRegistration>>& Registry() {
  static std::vector<std::pair<std::string, PlantRegistration>> registry = {
      {"arm", {&ArmPlant::FromOptions, {"model_path"}}},
      {"analytic", {&AnalyticPlant::FromOptions, {}}},
  };
  return registry;
}

}  // namespace

bool RegisterPlant(const std::string& type, PlantRegistration registration) {
  if (type.empty() || !registration.build)
    throw std::logic_error("RegisterPlant: a name and a builder are needed");
  if (FindPlant(type) != nullptr)
    throw std::logic_error("RegisterPlant: a plant named '" + type + "' is already registered");
  Registry().emplace_back(type, std::move(registration));
  return true;
}

const PlantRegistration* FindPlant(const std::string& type) {
  for (const auto& [name, registration] : Registry()) {
    if (name == type) return &registration;
  }
  return nullptr;
}

std::vector<std::string> PlantTypes() {
  std::vector<std::string> types;
  for (const auto& entry : Registry()) types.push_back(entry.first);
  return types;
}

}  // namespace taskff
