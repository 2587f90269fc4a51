// libFuzzer target: the learner-state loader. The first byte chooses the entry point: the
// sealed file (format, version, checksum, within the JSON limits); or, to get past the
// checksum, a learner's own state (Learner::LoadState), loaded into a copy of one of four
// learners built once, chosen by the second byte — the papers' and the least-squares
// learner on the illustrative plant, probed Gauss–Newton and single-task (kPrototypes, the
// same as tools/fuzz.sh's seed runs) — so that an input costs its parse and its load, not a
// plant and a network built anew, and states stay small; or the whole payload (scene and
// learner), the slow path, for one input in 16. Any input must load or be refused with
// std::invalid_argument / std::runtime_error — never a crash or another exception.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "src/experiments/experiment.h"

namespace {

// The prototypes: a shipped scene and its settings (tools/fuzz.sh runs the same).
struct PrototypeScene {
  const char* scene;
  std::vector<std::string> settings;
};
const PrototypeScene kPrototypes[] = {
    {"illustrative", {}},
    {"illustrative_ls", {"learner.options.nodes=[2,2]"}},
    {"fig5_probe", {"plant={\"type\":\"analytic\"}", "learner.options.nodes=[3,3]"}},
    {"single_task", {}},
};

// A learner of each prototype scene, built once.
std::vector<std::unique_ptr<taskff::Learner>>& Prototypes() {
  static std::vector<std::unique_ptr<taskff::Learner>> learners = [] {
    std::vector<std::unique_ptr<taskff::Learner>> made;
    for (const PrototypeScene& p : kPrototypes) {
      const taskff::Scene scene = taskff::LoadScene(
          std::string(TASKFF_SOURCE_DIR) + "/scenes/" + p.scene + ".json", p.settings);
      static std::vector<std::unique_ptr<taskff::Plant>> plants;  // the learners' plants live on
      plants.push_back(taskff::MakePlant(scene.plant, 1));
      const taskff::LearnerContext context =
          taskff::MakeLearnerContext(scene, scene.learner, *plants.back(), "", 1);
      made.push_back(taskff::MakeSceneLearner(scene, scene.learner, context));
    }
    return made;
  }();
  return learners;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 2, size - 2);
  try {
    if (data[0] & 1) {
      taskff::OpenSealedJson(text, taskff::kLearnerStateFormat, taskff::kLearnerStateVersion,
                             "fuzz state");
    } else if ((data[0] & 0x1E) == 0x1E) {
      taskff::SavedLearnerFromPayload(taskff::ParseJson(text, "fuzz state"), "fuzz state", "");
    } else {
      const auto& prototypes = Prototypes();
      std::unique_ptr<taskff::Learner> learner = prototypes[data[1] % prototypes.size()]->Clone();
      try {
        learner->LoadState(taskff::ParseJson(text, "fuzz state"));
      } catch (const taskff::Json::exception&) {  // SavedLearnerFromPayload names these
      }
    }
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
