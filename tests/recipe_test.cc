// The README's "Add a learner in ten lines", as written: CMake copies its C++ block to
// build/recipe/learners/my_learner.h and its registry line to build/recipe/registry_line.inc
// at configure time; this test compiles them, registers the learner with that line, and
// runs it in a scene. A recipe that no longer compiles or runs fails here. The same for the
// learner tools/new_learner.py writes (CMake runs it on a copy of the files it edits): its
// pair and its test are compiled into this program, registered by the line it added.
#include <gtest/gtest.h>

#include "learners/my_learner.h"  // the README's block, unchanged
#include "learners/registry_entry.h"
#include "learners/template_learner.h"  // tools/new_learner.py's, unchanged
#include "src/experiments/experiment.h"
#include "tests/test_util.h"

namespace taskff {
namespace recipe_test {
namespace {

using namespace registry;  // as learners/registry.cc reads its lines

const bool kRegistered = RegisterLearner(MyLearner::kName, (
#include "registry_line.inc"
                                                               )
                                                               .second);

const bool kTemplateRegistered = RegisterLearner(TemplateLearner::kName, (
#include "template_line.inc"
                                                                             )
                                                                             .second);

// The learner `name` runs a scene of three tasks with U = 0, counted.
void RunsInAScene(const std::string& name) {
  const std::vector<std::string> settings = {"learner={\"name\": \"" + name + "\"}",
                                             "tasks.count=3", "heldout.count=4", "heldout.at=[3]",
                                             "output.plots=false"};
  const Scene scene = LoadScene(std::string(TASKFF_SOURCE_DIR) + "/scenes/fig5.json", settings);
  RunOptions o;
  o.out_dir = testing_util::FreshTempDir("taskff_recipe_" + name);
  o.threads = 2;
  o.progress = false;
  const RunResult r = RunScene(scene, o);
  ASSERT_EQ(r.checkpoints.size(), 1u);
  EXPECT_EQ(r.checkpoints[0].reduction, 1.0);  // U = 0: the error of no feedforward
  EXPECT_EQ(r.plant_runs.learning.online, 3);
}

TEST(Recipe, TheNewLearnerToolsLearnerRegistersAndRunsInAScene) {
  ASSERT_TRUE(kTemplateRegistered);
  EXPECT_EQ(DescriptionOfLearner("template_learner"), "a new learner (write what it does here)");
  RunsInAScene("template_learner");
}

TEST(Recipe, TheReadmesLearnerCompilesRegistersAndRunsInAScene) {
  ASSERT_TRUE(kRegistered);
  RunsInAScene("my_learner");
  // The recipe's OptionReader refuses an option it does not read, naming it.
  const std::string error = testing_util::ErrorOf([&] {
    CheckSceneRunnable(LoadScene(std::string(TASKFF_SOURCE_DIR) + "/scenes/fig5.json",
                                 {R"(learner={"name": "my_learner", "options": {"rho": 1}})"}));
  });
  EXPECT_NE(error.find("learner 'my_learner': option 'rho' = 1: unknown option"), std::string::npos)
      << error;
}

}  // namespace
}  // namespace recipe_test
}  // namespace taskff
