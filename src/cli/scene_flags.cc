#include "src/cli/scene_flags.h"

#include <iostream>

#include "src/cli/cli.h"

namespace taskff::cli {

void AddSceneFlags(CLI::App* command, SceneFlags* flags, bool seed) {
  if (seed) command->add_option("--seed", flags->seed, "Override the scene's seed");
  command->add_option(RunFlags::kSet, flags->set,
                      "Override a scene field: key.path=value (JSON value)");
}

Scene LoadSceneWith(const std::string& path, const SceneFlags& flags) {
  std::vector<std::string> settings = flags.set;
  if (flags.seed && *flags.seed > static_cast<unsigned long long>(kMaxSeed)) {
    throw std::invalid_argument("--seed " + std::to_string(*flags.seed) +
                                ": must be an integer in [0, " + std::to_string(kMaxSeed) + "]");
  }
  if (flags.seed) settings.push_back("seed=" + std::to_string(*flags.seed));
  Scene scene = LoadScene(path, settings);
  for (const std::string& notice : scene.notices) std::cerr << "taskff: note: " << notice << "\n";
  return scene;
}

}  // namespace taskff::cli
