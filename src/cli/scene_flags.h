// The flags that change a scene on the command line (--set, --seed), shared by the
// subcommands that load one.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/experiments/scene.h"

namespace taskff::cli {

struct SceneFlags {
  std::vector<std::string> set;            // key.path=value
  std::optional<unsigned long long> seed;  // the scene's seed
};

/// --set and, unless `seed` is false, --seed.
void AddSceneFlags(CLI::App* command, SceneFlags* flags, bool seed = true);

/// The scene file with the flags applied (a --seed beyond kMaxSeed is refused naming it).
Scene LoadSceneWith(const std::string& path, const SceneFlags& flags);

}  // namespace taskff::cli
