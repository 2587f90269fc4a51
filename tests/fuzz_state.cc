// libFuzzer target: the learner-state loader. The first byte chooses the entry point:
// the sealed file (format, version, checksum) or, to get past the checksum, its
// payload directly. Any input must load or be refused with std::invalid_argument /
// std::runtime_error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "src/experiments/experiment.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    if (data[0] & 1) {
      taskff::OpenSealedJson(text, "taskff-learner-state", 2, "fuzz state");
    } else {
      taskff::Json payload;
      try {
        payload = taskff::Json::parse(text);
      } catch (const taskff::Json::exception&) {
        return 0;
      }
      taskff::SavedLearnerFromPayload(payload, "fuzz state", "");
    }
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
