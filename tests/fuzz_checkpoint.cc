// libFuzzer target: the checkpoint reader. The first byte chooses the entry point: the
// sealed file (format, version, checksum, within the JSON limits) or, to get past the
// checksum, the payload read as a checkpoint's state and checked against a run of 100
// tasks. Any input must be read or refused with std::invalid_argument /
// std::runtime_error — never a crash or another exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "src/experiments/experiment.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    if (data[0] & 1) {
      taskff::OpenSealedJson(text, taskff::kCheckpointFormat, taskff::kCheckpointVersion,
                             "fuzz checkpoint");
    } else {
      const taskff::CheckpointState c =
          taskff::CheckpointState::FromJson(taskff::ParseJson(text, "fuzz checkpoint"));
      c.CheckFits(100, "fuzz");
    }
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
