// libFuzzer target: the scene reader (the JSON limits, then the parser). Any input must give a
// Scene or a std::invalid_argument / std::runtime_error — never a crash, a hang or another
// exception. Corpus: the shipped scenes (tools/fuzz.sh).
#include <cstddef>
#include <cstdint>
#include <string>

#include "src/experiments/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {  // as ReadSceneJson reads a file: within the scene limits, comments allowed
    taskff::ParseScene(taskff::ParseJson(text, "fuzz.json", taskff::kSceneJsonLimits), "fuzz.json");
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
