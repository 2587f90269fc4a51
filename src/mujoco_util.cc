#include "src/mujoco_util.h"

#include <fstream>
#include <mutex>

namespace taskff {
namespace {

thread_local std::string last_warning;

void ErrorHandler(const char* message) { throw MujocoError(std::string("MuJoCo error: ") + message); }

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

MjModelPtr LoadMujocoModel(const std::string& path) {
  InstallMujocoHandlers();
  if (!std::ifstream(path).good()) {
    throw std::runtime_error("model file '" + path + "' cannot be opened");
  }
  char error[1024] = "";
  const bool binary = path.size() > 4 && path.compare(path.size() - 4, 4, ".mjb") == 0;
  mjModel* m = binary ? mj_loadModel(path.c_str(), nullptr)
                      : mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (m == nullptr) {
    std::string why = error[0] != '\0' ? error : TakeMujocoWarning();
    if (why.empty()) why = "unknown reason";
    throw std::runtime_error("model file '" + path + "' failed to load: " + why);
  }
  return MjModelPtr(m);
}

MjModelPtr CopyMujocoModel(const mjModel& model) {
  InstallMujocoHandlers();
  mjModel* m = mj_copyModel(nullptr, &model);
  if (m == nullptr) throw std::runtime_error("mj_copyModel failed");
  return MjModelPtr(m);
}

std::string MujocoVersion() { return mj_versionString(); }

}  // namespace taskff
