// The learner registry: every learner by name, with what the experiment needs to know of
// it (its factory, its options' check, its traits, its line for `taskff list learners`). A
// new learner is a file pair in learners/ and one line in registry.cc's table (or one
// RegisterLearner call, e.g. from a test file or Python).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "learners/learner.h"

namespace taskff {

using LearnerFactory =
    std::function<std::unique_ptr<Learner>(const Json& options, const LearnerContext&)>;
/// Checks options as the factory would, without the offline work; throws std::invalid_argument.
using LearnerCheck = std::function<void(const Json& options, const LearnerContext&)>;

struct LearnerTraits {
  /// The offline model the learner is given: none; the scene's model (or the plant with the
  /// scene's "model": "plant"); or always the plant itself (the network's floor).
  enum class Model { kNone, kScene, kPlant };
  Model model = Model::kNone;
  /// Takes a "seed" option, which the experiment derives from the scene seed when unset.
  bool seeded = false;
  /// Builds costly, cached offline results: a comparison builds them once before its runs.
  bool offline_work = false;
  /// An oracle rather than a learner (the per-task ceiling): its offline runs are made
  /// while it is evaluated, and it is drawn as a line at its R, not at a cost.
  bool oracle = false;

  // Named setters, so that a registration reads as what it says.
  LearnerTraits& Seeded() { return seeded = true, *this; }
  LearnerTraits& WithOfflineWork() { return offline_work = true, *this; }
  LearnerTraits& Oracle() { return oracle = true, *this; }
};

struct LearnerRegistration {
  LearnerFactory make;
  LearnerCheck check;  // null: the options are checked by building the learner without a model
  LearnerTraits traits;
  std::string description = {};  // one line, for `taskff list learners` (L::kDescription)
};

/// Adds a learner to the registry. Throws std::logic_error if the name is taken. Returns
/// true, so that `static const bool r = RegisterLearner(...)` registers at start-up.
bool RegisterLearner(const std::string& name, LearnerRegistration registration);

/// Builds a learner by name from JSON options; throws std::invalid_argument for an
/// unknown name (listing the known ones) or bad options.
std::unique_ptr<Learner> MakeLearner(const std::string& name, const Json& options,
                                     const LearnerContext& context);
/// Checks a learner's options as MakeLearner would, without its offline work. Throws
/// std::invalid_argument like MakeLearner.
void CheckLearnerOptions(const std::string& name, const Json& options,
                         const LearnerContext& context);
/// The registered traits of a learner; throws std::invalid_argument for an unknown name.
const LearnerTraits& TraitsOfLearner(const std::string& name);
/// Its one-line description (empty if it was registered without one).
const std::string& DescriptionOfLearner(const std::string& name);

/// Called with a name the registry does not hold, before it is refused: registers it
/// (RegisterLearner) and returns true, or returns false. The Python module sets one that
/// imports "module.Class" learners written in Python. Set it before any run starts.
using LearnerResolver = std::function<bool(const std::string& name)>;
void SetLearnerResolver(LearnerResolver resolver);

/// Names known to MakeLearner, sorted.
std::vector<std::string> LearnerNames();

}  // namespace taskff
