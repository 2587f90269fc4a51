// MuJoCo plumbing: owning pointers, a loader that reports MuJoCo's message, and error
// and warning handlers (MuJoCo's defaults wait for a key press or write MUJOCO_LOG.TXT).
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace taskff {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

/// Thrown by the installed mju_user_error handler.
class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Installs taskff's handlers once per process: errors throw MujocoError; warnings
/// are kept (per thread) for TakeMujocoWarning() instead of being printed or logged.
void InstallMujocoHandlers();

/// The last MuJoCo warning text on this thread since the previous call, or "".
std::string TakeMujocoWarning();

/// Loads and compiles an MJCF (or .mjb) file. Throws std::runtime_error with the
/// file name and MuJoCo's own message on failure, and for a model that loads with a
/// warning of MuJoCo's parser (a NaN it reads as 0, a singular inertia at the first step)
/// unless `warning` takes it (a caller that checks the model first, then refuses). A file
/// of the same path and content is compiled once per process (the last 8 kept): later
/// loads are copies of it.
MjModelPtr LoadMujocoModel(const std::string& path, std::string* warning = nullptr);
/// The same, always compiled afresh.
MjModelPtr CompileMujocoModel(const std::string& path, std::string* warning = nullptr);

/// Every file an MJCF model is built from: the file itself, every file it includes
/// (<include file>, recursively; MuJoCo resolves every include from the main file's folder)
/// and every asset file it names (mesh, skin, hfield, texture; from the compiler's meshdir,
/// texturedir or assetdir), in the order met, each once; a file that cannot be read is listed
/// too (the load names it). At most kMaxModelFiles, or std::invalid_argument naming the model.
std::vector<std::string> ModelFiles(const std::string& path);
inline constexpr std::size_t kMaxModelFiles = 1000;
/// FNV-1a 64 of every one of them (its path relative to the main file's folder and its
/// content): the model's identity in caches, checkpoints and summaries. An edit of an included
/// file is a change of the model.
std::string ModelHash(const std::string& path);

/// A deep copy of a model.
MjModelPtr CopyMujocoModel(const mjModel& model);

/// MuJoCo's library version string, e.g. "2.2.2".
std::string MujocoVersion();

}  // namespace taskff
