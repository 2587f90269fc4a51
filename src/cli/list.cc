// taskff list learners|plants|scenes|parameters: the names the program knows, each with its
// one-line description (learners' kDescription, the plant registry's, a scene's
// "description" or its first comment line), so that a name need not be guessed; and the
// arm's table of physical values (arm_parameters.h) as docs/plant.md holds it.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "learners/registry.h"
#include "src/cli/cli.h"
#include "src/experiments/experiment.h"
#include "src/plants/arm_options.h"
#include "src/plants/arm_parameters.h"
#include "src/plants/plant_registry.h"

namespace taskff::cli {

namespace {

namespace fs = std::filesystem;

// The scenes folder beside the models folder of the default arm (the source tree's).
std::string DefaultScenesDir() {
  return (fs::path(DefaultArmModelPath()).parent_path().parent_path() / "scenes").string();
}

// A scene's line: its description, else its first comment line without the slashes.
std::string SceneLine(const fs::path& file) {
  try {
    const Scene scene = LoadScene(file.string(), {});
    if (!scene.description.empty()) return scene.description;
  } catch (const std::exception& e) {
    return std::string("(does not load: ") + e.what() + ")";
  }
  // The first sentence of the comment the file begins with.
  std::ifstream in(file);
  std::string line, text;
  while (std::getline(in, line)) {
    const std::size_t start = line.find_first_not_of(" \t");
    if (start == std::string::npos || line.compare(start, 2, "//") != 0) break;
    const std::size_t words = line.find_first_not_of("/ ", start);
    if (words != std::string::npos) text += (text.empty() ? "" : " ") + line.substr(words);
    const std::size_t stop = text.find(". ");
    if (stop != std::string::npos) return text.substr(0, stop + 1);
  }
  return text;
}

class List final : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    CLI::App* l = app.add_subcommand(
        "list", "List the learners, plants or shipped scenes, each with a line on what it is.");
    l->add_option("what", what_, "learners, plants, scenes or parameters (of the arm)")
        ->required()
        ->check(CLI::IsMember({"learners", "plants", "scenes", "parameters"}));
    l->add_option("--dir", dir_, "The scenes' folder (default: the source tree's scenes/)");
    return l;
  }

  int Run() override {
    if (what_ == "learners") {
      for (const std::string& name : LearnerNames())
        std::printf("%-22s %s\n", name.c_str(), DescriptionOfLearner(name).c_str());
    } else if (what_ == "parameters") {
      std::printf("%s", ArmValueTableMarkdown().c_str());
    } else if (what_ == "plants") {
      for (const std::string& type : PlantTypes())
        std::printf("%-22s %s\n", type.c_str(), DescriptionOfPlant(type).c_str());
    } else {
      const std::string dir = dir_.empty() ? DefaultScenesDir() : dir_;
      if (!fs::is_directory(dir))
        throw std::invalid_argument("--dir '" + dir + "' is not a folder");
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(dir))
        if (e.path().extension() == ".json") files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const fs::path& f : files) {
        std::string line = SceneLine(f);
        if (line.size() > 110) line = line.substr(0, line.rfind(' ', 107)) + " …";
        std::printf("%-30s %s\n", f.filename().string().c_str(), line.c_str());
      }
    }
    return kExitOk;
  }

 private:
  std::string what_, dir_;
};

}  // namespace

std::unique_ptr<Command> ListCommand() { return std::make_unique<List>(); }

}  // namespace taskff::cli
