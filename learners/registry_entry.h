// A learner's line of the registry (learners/registry.cc): its name (L::kName), its factory
// and its traits, e.g. `Entry<MyLearner>(Traits(Model::kNone))` — the line a new learner
// adds there, and what RegisterLearner takes from code of one's own:
//   RegisterLearner(MyLearner::kName, Entry<MyLearner>(Traits(Model::kNone)).second);
#pragma once

#include <memory>
#include <string>
#include <utility>

#include "learners/learner.h"

namespace taskff::registry {

using Model = LearnerTraits::Model;

template <class L>
std::pair<const std::string, LearnerRegistration> Entry(LearnerTraits traits) {
  LearnerRegistration r;
  r.make = [](const Json& o, const LearnerContext& c) { return std::make_unique<L>(o, c); };
  r.traits = traits;
  return {L::kName, std::move(r)};
}

/// For learners with offline work: their CheckOptions reads the options without doing it.
template <class L>
std::pair<const std::string, LearnerRegistration> CheckedEntry(LearnerTraits traits) {
  auto entry = Entry<L>(traits);
  entry.second.check = &L::CheckOptions;
  return entry;
}

inline LearnerTraits Traits(Model model) {
  LearnerTraits t;
  t.model = model;
  return t;
}

}  // namespace taskff::registry
