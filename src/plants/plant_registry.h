// Plants by type name: the one place that knows which plants exist.
//
// Each registered plant reads its own options from a scene's plant object through an
// OptionReader (every key it accepts, so that an unknown key is an error naming it),
// checks them, and builds itself. A new plant is a file pair in src/ and one line in
// plant_registry.cc (or one RegisterPlant call).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "src/io/json_util.h"
#include "src/plants/plant.h"

namespace taskff {

/// Reads the plant's own options from `object` through `reader` and builds the plant.
/// Throws std::invalid_argument (through reader->Fail) naming the option and value.
using PlantBuilder =
    std::function<std::unique_ptr<Plant>(OptionReader* reader, const Json& object)>;

struct PlantRegistration {
  PlantBuilder build;
  /// Options that name a file the plant is built from (a model file): in its identity in
  /// caches and checkpoints by the file's content (KEY_fnv1a64), not by its path.
  std::vector<std::string> file_options;
  /// The plant object of the nominal plant of a plant object (a learner's offline model by
  /// default, SPEC §10): what an offline model of the real plant knows; null: the same.
  std::function<Json(const Json& plant)> nominal = nullptr;
  std::string description = {};  // one line, for `taskff list plants`
  /// Every file a file option's file is built from (the arm's MJCF and what it includes)
  /// and their joint identity (KEY_fnv1a64); null: the file alone and its content's hash.
  std::function<std::vector<std::string>(const std::string& path)> files_of = nullptr;
  std::function<std::string(const std::string& path)> hash_of = nullptr;
};

/// Adds a plant type. Throws std::logic_error if the name is taken; returns true.
bool RegisterPlant(const std::string& type, PlantRegistration registration);
/// The registration of a plant type, or null. The pointer stays valid for the process's
/// life (registering another plant moves no entry); safe to call from any thread.
const PlantRegistration* FindPlant(const std::string& type);
/// The registered types, in registration order ("arm" first: the default).
std::vector<std::string> PlantTypes();
/// A registered plant's one-line description (empty if none); nullptr-safe: "" for an
/// unknown type.
std::string DescriptionOfPlant(const std::string& type);

}  // namespace taskff
