// The scene reader's learner sections (part of scene.cc's ParseScene): the learner object
// and the comparison (docs/scenes.md).
#pragma once

#include <string>

#include "src/experiments/scene.h"
#include "src/io/option_reader.h"

namespace taskff {

/// A learner object (the scene's "learner", or an entry of compare.learners) at `prefix`.
LearnerSpec ParseLearner(const Json& j, const std::string& context, const std::string& prefix);
/// "compare": the learners (s->learner already read: an entry may be "from" it), seeds, table
/// columns (s's held-out checkpoints already read) and baseline.
void ParseCompare(OptionReader* top, const std::string& context, Scene* s);

}  // namespace taskff
