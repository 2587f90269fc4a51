// libFuzzer target: what taskff reads back from its own folders, damaged. The first byte
// picks the reader: a CSV text (ParseCsv and every cell as CsvNumber: files cut mid-row or
// mid-number), a recorded motion (ParseTrajectoryCsv), a folder's marker and the seal it
// checks files against (ReadOutputMarker, ReadSealedFile of each listed file, one of them
// present), an offline cache entry (OfflineCache::Read of a fixed key) and a sweep plan
// (SweepPlan::FromJson: a plan of any size). Any input must be read or refused with
// std::invalid_argument or std::runtime_error: never a crash, a hang or another exception,
// and a cache entry never decodes unless it is whole and of its key.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "src/experiments/sweep.h"
#include "src/io/cache.h"
#include "src/io/csv.h"
#include "src/io/output_folder.h"
#include "src/plants/trajectory.h"

namespace {

// One folder of this process's for the inputs that are files.
const std::string& Folder() {
  static const std::string dir = [] {
    char name[] = "/tmp/taskff_fuzz_files_XXXXXX";
    if (mkdtemp(name) == nullptr) std::abort();
    static const std::string made = name;
    std::atexit([] { std::filesystem::remove_all(made); });
    return made;
  }();
  return dir;
}

void Write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

void ReadMarkerAndSeal(const std::string& text) {
  Write(Folder() + "/.taskff", text);
  Write(Folder() + "/curve.csv", "k,norm_y\n1,0.5\n");
  const taskff::OutputMarker marker = taskff::ReadOutputMarker(Folder(), taskff::OutputKind::kRun);
  for (const std::string& name : marker.files) {
    try {
      taskff::ReadSealedFile(Folder(), name, marker);
    } catch (const std::invalid_argument&) {
    }
  }
}

void ReadCacheEntry(const std::string& text) {
  const taskff::OfflineCache cache(Folder());
  const taskff::Json key{{"model", "fuzz"}};
  Write(cache.File("fuzz", key), text);
  bool decoded = false;
  if (cache.Read("fuzz", key, "fuzz", [&](const taskff::Json&) { decoded = true; }) != decoded)
    std::abort();  // true exactly when it decoded
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 5) {
      case 0:
        for (const std::vector<std::string>& row : taskff::ParseCsv(text, "csv").rows)
          for (const std::string& cell : row) {
            try {
              taskff::CsvNumber(cell, "cell");
            } catch (const std::invalid_argument&) {
            }
          }
        break;
      case 1:
        taskff::ParseTrajectoryCsv(text, "motion");
        break;
      case 2:
        ReadMarkerAndSeal(text);
        break;
      case 3:
        ReadCacheEntry(text);
        break;
      default:
        taskff::SweepPlan::FromJson(taskff::ParseJson(text, "plan"), "plan");
        break;
    }
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
