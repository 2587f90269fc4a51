// A learner's line of the registry (learners/registry.cc): its name (L::kName), its factory
// and its traits, e.g. `Entry<MyLearner>(Traits(Model::kNone))` — the line a new learner
// adds there, and what RegisterLearner takes from code of one's own:
//   RegisterLearner(MyLearner::kName, Entry<MyLearner>(Traits(Model::kNone)).second);
#pragma once

#include <memory>
#include <string>
#include <type_traits>
#include <utility>

#include "learners/registry.h"

namespace taskff::registry {

using Model = LearnerTraits::Model;

/// L::kDescription where the class has one (a line for `taskff list learners`), else "".
template <class L, class = void>
struct DescriptionOf {
  static constexpr const char* value = "";
};
template <class L>
struct DescriptionOf<L, std::void_t<decltype(L::kDescription)>> {
  static constexpr const char* value = L::kDescription;
};

template <class L>
std::pair<const std::string, LearnerRegistration> Entry(LearnerTraits traits) {
  LearnerRegistration r;
  r.make = [](const Json& o, const LearnerContext& c) { return std::make_unique<L>(o, c); };
  r.traits = traits;
  r.description = DescriptionOf<L>::value;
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
