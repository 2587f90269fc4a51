// The learner registry: the one table of every learner's factory and traits, by the name
// its class declares (kName) (registry.h: MakeLearner, RegisterLearner, LearnerNames). A new
// C++ learner is a file pair in learners/ with its test, a line here, and its two files'
// lines in CMakeLists.txt (which lists sources by name, never by glob).
#include "learners/registry.h"

#include <map>
#include <mutex>
#include <stdexcept>

#include "learners/adaptive_affine.h"
#include "learners/best_fit.h"
#include "learners/ceiling.h"
#include "learners/fixed_interpolation.h"
#include "learners/identified_model.h"
#include "learners/probed_gauss_newton.h"
#include "learners/registry_entry.h"
#include "learners/sensitivity.h"
#include "learners/single_task.h"
#include "learners/zero.h"
#include "src/io/text.h"

namespace taskff {

namespace {

using namespace registry;  // Entry, CheckedEntry, Traits, Model (registry_entry.h)

std::map<std::string, LearnerRegistration>& Registry() {
  static std::map<std::string, LearnerRegistration> registry = {
      Entry<ZeroLearner>(Traits(Model::kNone)),
      CheckedEntry<FixedInterpolation>(Traits(Model::kScene).WithOfflineWork()),
      Entry<SingleTaskLearner>(Traits(Model::kScene).Seeded()),
      CheckedEntry<SensitivityLearner>(Traits(Model::kScene).WithOfflineWork()),
      Entry<AdaptiveAffine>(Traits(Model::kNone).Seeded()),
      CheckedEntry<BestFit>(Traits(Model::kPlant).WithOfflineWork()),
      CheckedEntry<Ceiling>(Traits(Model::kPlant).Oracle()),
      Entry<ProbedGaussNewton>(Traits(Model::kNone)),
      CheckedEntry<IdentifiedModel>(Traits(Model::kScene)),
  };
  return registry;
}

// The registry is read by a comparison's threads and extended by RegisterLearner (a
// resolver's, for one): every access holds this lock. Entries are never removed, so a
// reference to one stays valid after the lock is released.
std::mutex& RegistryMutex() {
  static std::mutex mutex;
  return mutex;
}

LearnerResolver& Resolver() {
  static LearnerResolver resolver;
  return resolver;
}

const LearnerRegistration* Lookup(const std::string& name) {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  const auto it = Registry().find(name);
  return it == Registry().end() ? nullptr : &it->second;
}

const LearnerRegistration& Find(const std::string& name) {
  const LearnerRegistration* found = Lookup(name);
  if (!found && Resolver() && Resolver()(name)) found = Lookup(name);
  if (!found) {
    std::string known;
    for (const std::string& n : LearnerNames()) known += (known.empty() ? "" : ", ") + n;
    const std::string hint = Suggestion(name, LearnerNames());
    throw std::invalid_argument(
        "unknown learner '" + name + "' (" +
        (hint.rfind("did you", 0) == 0 ? hint + "; known: " + known : "known: " + known) +
        (Resolver() ? ""
                    : "; a learner written in Python, named module:Class, runs with python3 -m "
                      "taskff run") +
        ")");
  }
  return *found;
}

}  // namespace

bool RegisterLearner(const std::string& name, LearnerRegistration registration) {
  if (name.empty() || !registration.make)
    throw std::logic_error("RegisterLearner: a name and a factory are needed");
  std::lock_guard<std::mutex> lock(RegistryMutex());
  if (!Registry().emplace(name, std::move(registration)).second) {
    throw std::logic_error("RegisterLearner: a learner named '" + name + "' is already registered");
  }
  return true;
}

void CheckLearnerOptions(const std::string& name, const Json& options,
                         const LearnerContext& context) {
  const LearnerRegistration& r = Find(name);
  if (r.check) {
    r.check(options, context);
    return;
  }
  LearnerContext no_model = context;  // the others are cheap to build
  no_model.model = nullptr;
  r.make(options, no_model);
}

const LearnerTraits& TraitsOfLearner(const std::string& name) { return Find(name).traits; }

const std::string& DescriptionOfLearner(const std::string& name) { return Find(name).description; }

void SetLearnerResolver(LearnerResolver resolver) { Resolver() = std::move(resolver); }

std::vector<std::string> LearnerNames() {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  std::vector<std::string> names;
  for (const auto& entry : Registry()) names.push_back(entry.first);
  return names;
}

std::unique_ptr<Learner> MakeLearner(const std::string& name, const Json& options,
                                     const LearnerContext& context) {
  return Find(name).make(options, context);
}

}  // namespace taskff
