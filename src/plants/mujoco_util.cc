#include "src/plants/mujoco_util.h"

#include <deque>
#include <fstream>
#include <mutex>
#include <sstream>
#include <utility>

namespace taskff {
namespace {

thread_local std::string last_warning;

void ErrorHandler(const char* message) {
  throw MujocoError(std::string("MuJoCo error: ") + message);
}

void WarningHandler(const char* message) { last_warning = message; }

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = ErrorHandler;
    mju_user_warning = WarningHandler;
  });
}

std::string TakeMujocoWarning() {
  std::string out;
  out.swap(last_warning);
  return out;
}

namespace {

// Models compiled in this process, by path and file content: a scene's plant, its model and
// each event build an arm, and compiling the MJCF is most of the cost of checking a scene.
// A copy of the compiled model is what a plant gets, as if it had been loaded again.
struct CompiledModels {
  std::mutex mutex;
  struct Entry {
    std::string key;  // path + '\0' + content
    MjModelPtr model;
    std::string warning;  // what MuJoCo's parser warned of, or ""
  };
  std::deque<Entry> entries;  // newest last
};

CompiledModels& Compiled() {
  static CompiledModels* models =
      new CompiledModels;  // never destroyed: plants may outlive main's statics
  return *models;
}

}  // namespace

namespace {

// The model, or a refusal of one that loaded with a warning unless the caller takes it.
MjModelPtr Warned(MjModelPtr model, const std::string& path, const std::string& warning,
                  std::string* taken) {
  if (taken != nullptr) {
    *taken = warning;
  } else if (!warning.empty()) {
    throw std::runtime_error("model file '" + path + "' loads with MuJoCo's warning: " + warning);
  }
  return model;
}

}  // namespace

MjModelPtr LoadMujocoModel(const std::string& path, std::string* warning) {
  InstallMujocoHandlers();
  std::ifstream in(path, std::ios::binary);
  if (!in.good()) {
    throw std::runtime_error("model file '" + path + "' cannot be opened");
  }
  std::ostringstream content;
  content << in.rdbuf();
  const std::string key = path + '\0' + content.str();
  CompiledModels& cache = Compiled();
  {
    std::lock_guard<std::mutex> lock(cache.mutex);
    for (const CompiledModels::Entry& e : cache.entries) {
      if (e.key == key) return Warned(CopyMujocoModel(*e.model), path, e.warning, warning);
    }
  }
  std::string warned;
  MjModelPtr loaded = CompileMujocoModel(path, &warned);
  MjModelPtr copy = CopyMujocoModel(*loaded);
  std::lock_guard<std::mutex> lock(cache.mutex);
  cache.entries.push_back({key, std::move(loaded), warned});
  if (cache.entries.size() > 8) cache.entries.pop_front();
  return Warned(std::move(copy), path, warned, warning);
}

MjModelPtr CompileMujocoModel(const std::string& path, std::string* warning) {
  InstallMujocoHandlers();
  char error[1024] = "";
  TakeMujocoWarning();  // forget this thread's earlier warnings: what follows is the load's
  const bool binary = path.size() > 4 && path.compare(path.size() - 4, 4, ".mjb") == 0;
  mjModel* m = binary ? mj_loadModel(path.c_str(), nullptr)
                      : mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (m == nullptr) {
    std::string why = error[0] != '\0' ? error : TakeMujocoWarning();
    if (why.empty()) why = "unknown reason";
    throw std::runtime_error("model file '" + path + "' failed to load: " + why);
  }
  // The parser's warnings come through the handler (InstallMujocoHandlers), or the buffer.
  const std::string warned = error[0] != '\0' ? std::string(error) : TakeMujocoWarning();
  return Warned(MjModelPtr(m), path, warned, warning);
}

MjModelPtr CopyMujocoModel(const mjModel& model) {
  InstallMujocoHandlers();
  mjModel* m = mj_copyModel(nullptr, &model);
  if (m == nullptr) throw std::runtime_error("mj_copyModel failed");
  return MjModelPtr(m);
}

std::string MujocoVersion() { return mj_versionString(); }

}  // namespace taskff
