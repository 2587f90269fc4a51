// libFuzzer target: the scene parser. Any input must give a Scene or a
// std::invalid_argument / std::runtime_error — never a crash, a hang or another
// exception. Corpus: the shipped scenes (tools/fuzz.sh).
#include <cstddef>
#include <cstdint>
#include <string>

#include "src/experiments/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  taskff::Json json;
  try {
    json = taskff::Json::parse(text, nullptr, true, /*ignore_comments=*/true);
  } catch (const taskff::Json::exception&) {
    return 0;  // LoadScene reports this as "is not valid JSON"
  }
  try {
    taskff::ParseScene(json, "fuzz.json");
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
