#include "src/plants/plant_registry.h"

#include <deque>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "src/plants/analytic_plant.h"
#include "src/plants/arm_plant.h"
#include "src/plants/mujoco_util.h"

namespace taskff {
namespace {

// The registry, in registration order. A deque: adding an entry moves none of the others,
// so the pointers FindPlant hands out stay valid; every access holds the lock (a scene's
// plant is looked up from a comparison's threads while a test or a module registers one).
std::deque<std::pair<std::string, PlantRegistration>>& Registry() {
  static std::deque<std::pair<std::string, PlantRegistration>> registry = {
      {"arm",
       {&ArmPlant::FromOptions,
        {"model_path"},
        &ArmPlant::NominalOptions,
        "the elastic-joint arm of N links in MuJoCo, from its MJCF (SPEC §1, §10)",
        &ModelFiles,
        &ModelHash}},
      {"analytic",
       {&AnalyticPlant::FromOptions,
        {},
        nullptr,
        "the papers' illustrative example: scalar Y affine in U, p in the unit square [T 83]"}},
  };
  return registry;
}

std::mutex& RegistryMutex() {
  static std::mutex mutex;
  return mutex;
}

const PlantRegistration* Find(const std::string& type) {  // the lock held
  for (const auto& [name, registration] : Registry()) {
    if (name == type) return &registration;
  }
  return nullptr;
}

}  // namespace

bool RegisterPlant(const std::string& type, PlantRegistration registration) {
  if (type.empty() || !registration.build)
    throw std::logic_error("RegisterPlant: a name and a builder are needed");
  std::lock_guard<std::mutex> lock(RegistryMutex());
  if (Find(type) != nullptr)
    throw std::logic_error("RegisterPlant: a plant named '" + type + "' is already registered");
  Registry().emplace_back(type, std::move(registration));
  return true;
}

const PlantRegistration* FindPlant(const std::string& type) {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  return Find(type);
}

std::vector<std::string> PlantTypes() {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  std::vector<std::string> types;
  for (const auto& entry : Registry()) types.push_back(entry.first);
  return types;
}

std::string DescriptionOfPlant(const std::string& type) {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  for (const auto& entry : Registry())
    if (entry.first == type) return entry.second.description;
  return "";
}

}  // namespace taskff
