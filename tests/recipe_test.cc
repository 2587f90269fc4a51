// The README's "Add a learner in ten lines", as written: CMake copies its C++ block to
// build/recipe/learners/my_learner.h and its registry line to build/recipe/registry_line.inc
// at configure time; this test compiles them, registers the learner with that line, and
// runs it in a scene. A recipe that no longer compiles or runs fails here.
#include <gtest/gtest.h>

#include "learners/my_learner.h"  // the README's block, unchanged
#include "learners/registry_entry.h"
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

TEST(Recipe, TheReadmesLearnerCompilesRegistersAndRunsInAScene) {
  ASSERT_TRUE(kRegistered);
  const std::vector<std::string> settings = {R"(learner={"name": "my_learner"})", "tasks.count=3",
                                             "heldout.count=4", "heldout.at=[3]",
                                             "output.plots=false"};
  const Scene scene = LoadScene(std::string(TASKFF_SOURCE_DIR) + "/scenes/fig5.json", settings);
  RunOptions o;
  o.out_dir = testing_util::FreshTempDir("taskff_recipe");
  o.threads = 2;
  o.progress = false;
  const RunResult r = RunScene(scene, o);
  ASSERT_EQ(r.checkpoints.size(), 1u);
  EXPECT_EQ(r.checkpoints[0].reduction, 1.0);  // U = 0: the error of no feedforward
  EXPECT_EQ(r.plant_runs.learning.online, 3);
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
