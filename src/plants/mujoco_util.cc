#include "src/plants/mujoco_util.h"

#include <algorithm>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <regex>
#include <sstream>
#include <utility>

#include "src/io/sealed_json.h"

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

namespace {

// The value of attribute `name` of the tag starting at `tag` (up to its '>'), if any: the
// name standing alone (after a blank), then '=' and a quoted value, blanks allowed around
// '='. A scan, not a regular expression: a model is read each time a plant is built.
std::optional<std::string> Attribute(const std::string& text, std::size_t tag,
                                     const std::string& name) {
  const std::size_t end = std::min(text.find('>', tag), text.size());
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  for (std::size_t at = text.find(name, tag); at != std::string::npos && at < end;
       at = text.find(name, at + 1)) {
    if (!blank(text[at - 1])) continue;  // the tail of another name (at > tag: '<' is first)
    std::size_t k = at + name.size();
    while (k < end && blank(text[k])) ++k;
    if (k >= end || text[k] != '=') continue;
    ++k;
    while (k < end && blank(text[k])) ++k;
    if (k >= end || (text[k] != '"' && text[k] != '\'')) continue;
    const std::size_t close = text.find(text[k], k + 1);
    if (close == std::string::npos || close > end) return std::nullopt;
    return text.substr(k + 1, close - k - 1);
  }
  return std::nullopt;
}

std::string TextOrEmpty(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  if (in.good()) content << in.rdbuf();
  return content.str();
}

}  // namespace

std::vector<std::string> ModelFiles(const std::string& path) {
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  const auto beside = [&](const std::string& dir, const std::string& file) {
    const std::filesystem::path f(file);
    return f.is_absolute() ? f.string() : (folder / dir / f).lexically_normal().string();
  };
  std::vector<std::string> files = {path};
  std::string meshdir, texturedir;
  static const std::regex kTag("<(include|mesh|skin|hfield|texture|compiler)\\b");
  for (std::size_t next = 0; next < files.size(); ++next) {
    const std::string text = TextOrEmpty(files[next]);
    for (auto it = std::sregex_iterator(text.begin(), text.end(), kTag);
         it != std::sregex_iterator(); ++it) {
      const std::string tag = (*it)[1].str();
      const std::size_t at = static_cast<std::size_t>(it->position());
      if (tag == "compiler") {
        if (const auto d = Attribute(text, at, "assetdir")) meshdir = texturedir = *d;
        if (const auto d = Attribute(text, at, "meshdir")) meshdir = *d;
        if (const auto d = Attribute(text, at, "texturedir")) texturedir = *d;
        continue;
      }
      const auto file = Attribute(text, at, "file");
      if (!file) continue;
      const std::string named = beside(tag == "include"   ? ""
                                       : tag == "texture" ? texturedir
                                                          : meshdir,
                                       *file);
      if (std::find(files.begin(), files.end(), named) != files.end()) continue;
      if (files.size() >= kMaxModelFiles)
        throw std::invalid_argument("model file '" + path + "' names more than " +
                                    std::to_string(kMaxModelFiles) + " files");
      files.push_back(named);
    }
  }
  return files;
}

std::string ModelHash(const std::string& path) {
  const std::vector<std::string> files = ModelFiles(path);
  if (files.size() == 1) return Fnv1a64Hex(TextOrEmpty(path));  // a file alone: its own hash
  std::string all;
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  for (const std::string& f : files)
    all +=
        std::filesystem::path(f).lexically_relative(folder).string() + '\0' + TextOrEmpty(f) + '\0';
  return Fnv1a64Hex(all);
}

MjModelPtr LoadMujocoModel(const std::string& path, std::string* warning) {
  InstallMujocoHandlers();
  std::ifstream in(path, std::ios::binary);
  if (!in.good()) {
    throw std::runtime_error("model file '" + path + "' cannot be opened");
  }
  std::string key = path;  // the model's every file: an edited include is another model
  for (const std::string& f : ModelFiles(path)) key += '\0' + f + '\0' + TextOrEmpty(f);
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
