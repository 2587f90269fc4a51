// libFuzzer target: the command-line lists, as a user types them. The first byte picks
// the parser: --grid FIELD=v1,v2 (ParseGrid), --seeds (ParseSeeds), a number list (--u,
// ParseNumberList) or a task list ('p1,p2,p3;…', SplitAt and ParseNumberList, as taskff
// eval reads --tasks). Any input must give a value or std::invalid_argument: never a
// crash, a hang, an endless loop (--seeds 0-18446744073709551615) or another exception.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "src/experiments/sweep.h"
#include "src/io/text.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 4) {
      case 0:
        taskff::ParseGrid(text);
        break;
      case 1:
        taskff::ParseSeeds(text);
        break;
      case 2:
        taskff::ParseNumberList(text, ',', "--u");
        break;
      default:
        for (const std::string& task : taskff::SplitAt(text, ';'))
          taskff::ParseNumberList(task, ',', "--tasks");
        break;
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
