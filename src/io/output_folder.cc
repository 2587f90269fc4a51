#include "src/io/output_folder.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>

#include "taskff_version.h"

namespace taskff {

namespace {

namespace fs = std::filesystem;

// A marker lists names inside its folder only: a crafted one must not make Clear remove
// anything outside it, nor the marker or the lock.
bool PlainFileName(const std::string& name) {
  return !name.empty() && name.size() <= 255 && name != "." && name != ".." &&
         name.find('/') == std::string::npos && name.find('\0') == std::string::npos &&
         name != kMarkerFileName && name != kLockFileName;
}

// The marker's payload, every field checked: a marker is read from disk, not believed.
OutputMarker MarkerFromJson(const Json& j, const std::string& what) {
  if (!j.is_object() || j.value("program", Json()) != "taskff")
    throw std::invalid_argument(what + " is not taskff's");
  OutputMarker m;
  const Json kind = j.value("kind", Json());
  const std::optional<OutputKind> k =
      kind.is_string() ? ValueOf(kind.get<std::string>(), kOutputKindNames) : std::nullopt;
  if (!k) throw std::invalid_argument(what + " names no kind of output (" + kind.dump() + ")");
  m.kind = *k;
  const Json version = j.value("version", Json());
  m.version = version.is_string() ? version.get<std::string>() : "unknown";
  const Json files = j.value("files", Json::array());
  if (!files.is_array() || files.size() > 10000000)
    throw std::invalid_argument(what + ": its file list is malformed");
  for (const Json& f : files) {
    if (!f.is_string() || !PlainFileName(f.get<std::string>()))
      throw std::invalid_argument(what + " lists a file that is not in its folder: " + f.dump());
    m.files.push_back(f.get<std::string>());
  }
  std::sort(m.files.begin(), m.files.end());
  m.files.erase(std::unique(m.files.begin(), m.files.end()), m.files.end());
  m.sealed = j.value("sealed", Json());
  if (m.sealed.is_null()) return m;
  if (!m.sealed.is_object()) throw std::invalid_argument(what + ": its seal is malformed");
  for (const auto& [name, entry] : m.sealed.items()) {
    const bool ok = PlainFileName(name) && entry.is_object() && entry.contains("bytes") &&
                    entry["bytes"].is_number_unsigned() && entry.contains("fnv1a64") &&
                    entry["fnv1a64"].is_string() &&
                    entry["fnv1a64"].get<std::string>().size() == 16;
    if (!ok) throw std::invalid_argument(what + ": its seal of '" + name + "' is malformed");
  }
  return m;
}

// The marker of dir, if it has one.
std::optional<OutputMarker> FindMarker(const std::string& dir) {
  const std::string path = dir + "/" + kMarkerFileName;
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(path, ec);
  if (!fs::exists(status)) return std::nullopt;
  const std::string what = "the marker '" + path + "'";
  if (!fs::is_regular_file(status))
    throw std::invalid_argument(what + " is not a regular file (a link?): refused");
  try {
    return MarkerFromJson(OpenSealedJson(ReadTextFileAtMost(path, std::size_t{64} << 20, what),
                                         kMarkerFormat, kMarkerVersion, what),
                          what);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) +
                                ": what the folder holds cannot be trusted (remove the folder, "
                                "or choose another)");
  }
}

// The first entry of dir that is neither the marker nor the lock (nor one `allowed`), or "".
std::string ForeignEntry(const std::string& dir, bool (*allowed)(const std::string&)) {
  std::error_code ec;
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name == kMarkerFileName || name == kLockFileName) continue;
    if (allowed == nullptr || !allowed(name) || !e.is_regular_file()) names.push_back(name);
  }
  if (ec) throw std::runtime_error("output folder '" + dir + "' cannot be read: " + ec.message());
  return names.empty() ? "" : *std::min_element(names.begin(), names.end());
}

// The folder's marker if it may be written as `kind`'s output; refused otherwise.
std::optional<OutputMarker> CheckClaimable(const std::string& dir, OutputKind kind,
                                           bool (*allowed)(const std::string&)) {
  std::optional<OutputMarker> marker = FindMarker(dir);
  if (marker && marker->kind != kind) {
    throw std::invalid_argument("output folder '" + dir + "' is " + OutputWhat(marker->kind) +
                                ", not " + OutputWhat(kind) +
                                ": taskff writes only into a new or empty folder or one of its own "
                                "kind; choose another");
  }
  if (marker) return marker;
  const std::string foreign = ForeignEntry(dir, allowed);
  if (!foreign.empty()) {
    throw std::invalid_argument("output folder '" + dir + "' is not empty and is not " +
                                OutputWhat(kind) + " (it holds '" + foreign +
                                "' and no .taskff marker): taskff writes only into a new or empty "
                                "folder or one of its own; choose another");
  }
  return std::nullopt;
}

Json MarkerToJson(const OutputMarker& m) {
  return Json{{"program", "taskff"},
              {"version", m.version},
              {"kind", NameOf(m.kind, kOutputKindNames)},
              {"files", m.files},
              {"sealed", m.sealed}};
}

bool IsRegularFile(const std::string& path) {
  struct stat st {};
  return lstat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

}  // namespace

std::string OutputWhat(OutputKind kind) {
  return std::string("a taskff ") + NameOf(kind, kOutputKindNames) + " folder";
}

OutputFolder::OutputFolder(const std::string& dir, OutputKind kind, FolderLock::Mode mode)
    : dir_(dir), kind_(kind), lock_(dir, mode) {
  const std::optional<OutputMarker> marker = CheckClaimable(dir, kind, nullptr);
  had_output_ = marker.has_value();
  if (marker) marker_ = *marker;
  marker_.kind = kind;
  marker_.version = TASKFF_VERSION;
  WriteMarker();
}

OutputFolder::~OutputFolder() {
  // A claim that wrote nothing leaves the folder as it was (the lock removes a folder it
  // created once it is empty).
  if (!had_output_ && ForeignEntry(dir_, nullptr).empty())
    unlink((dir_ + "/" + kMarkerFileName).c_str());
}

void OutputFolder::Own(const std::vector<std::string>& names) {
  std::vector<std::string> files = marker_.files;
  for (const std::string& name : names) {
    if (!PlainFileName(name))
      throw std::logic_error("OutputFolder::Own: '" + name + "' is not a file name of its folder");
    files.push_back(name);
  }
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  if (files == marker_.files && marker_.sealed.is_null()) return;
  marker_.files = std::move(files);
  marker_.sealed = Json();
  WriteMarker();
}

void OutputFolder::RemoveTemporaries() {
  std::error_code ec;
  std::vector<fs::path> temporaries;
  for (const fs::directory_entry& e : fs::directory_iterator(dir_, ec)) {
    const std::string name = e.path().filename().string();
    for (const std::string& own : marker_.files)
      if (name.rfind(own + ".tmp", 0) == 0) temporaries.push_back(e.path());
  }
  for (const fs::path& t : temporaries) fs::remove(t, ec);
}

int OutputFolder::Clear() {
  int removed = 0;
  std::error_code ec;
  RemoveTemporaries();
  for (const std::string& own : marker_.files) {
    const std::string path = dir_ + "/" + own;
    const fs::file_status status = fs::symlink_status(path, ec);
    if (fs::is_regular_file(status) || fs::is_symlink(status))  // a link itself, never its target
      removed += unlink(path.c_str()) == 0 ? 1 : 0;
  }
  marker_.files.clear();
  marker_.sealed = Json();
  WriteMarker();
  return removed;
}

void OutputFolder::Seal() {
  Json sealed = Json::object();
  for (const std::string& name : marker_.files) {
    const std::string path = dir_ + "/" + name;
    if (!IsRegularFile(path)) continue;
    const std::string text = ReadTextFile(path);
    sealed[name] = {{"bytes", text.size()}, {"fnv1a64", Fnv1a64Hex(text)}};
  }
  marker_.sealed = std::move(sealed);
  WriteMarker();
}

void OutputFolder::Unseal() {
  if (marker_.sealed.is_null()) return;
  marker_.sealed = Json();
  WriteMarker();
}

void OutputFolder::WriteMarker() const {
  WriteFileDurably(dir_ + "/" + kMarkerFileName,
                   SealJson(kMarkerFormat, kMarkerVersion, MarkerToJson(marker_)));
}

void ClaimCacheFolder(const std::string& dir, bool (*is_entry)(const std::string& name)) {
  bool created = false;
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    fs::create_directories(dir, ec);
    created = true;
  }
  if (ec || !fs::is_directory(dir, ec))
    throw std::runtime_error("cache folder '" + dir + "' cannot be created" +
                             (ec ? " (" + ec.message() + ")" : std::string(": it is a file")));
  if (!created && CheckClaimable(dir, OutputKind::kCache, is_entry)) return;
  OutputMarker m;
  m.kind = OutputKind::kCache;
  m.version = TASKFF_VERSION;
  WriteFileDurably(dir + "/" + kMarkerFileName,
                   SealJson(kMarkerFormat, kMarkerVersion, MarkerToJson(m)));
}

OutputMarker ReadOutputMarker(const std::string& dir, OutputKind kind) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw std::invalid_argument("'" + dir + "' is not " + OutputWhat(kind) + ": no such folder");
  const std::optional<OutputMarker> marker = FindMarker(dir);
  if (!marker) {
    throw std::invalid_argument("'" + dir + "' is not " + OutputWhat(kind) +
                                ": it has no .taskff marker (written by taskff " TASKFF_VERSION
                                " and later; run it again)");
  }
  if (marker->kind != kind) {
    throw std::invalid_argument("'" + dir + "' is " + OutputWhat(marker->kind) + ", not " +
                                OutputWhat(kind));
  }
  return *marker;
}

std::string ReadSealedFile(const std::string& dir, const std::string& name,
                           const OutputMarker& marker) {
  const std::string path = dir + "/" + name;
  if (marker.sealed.is_null()) {
    throw std::invalid_argument("'" + dir +
                                "' is not finished (its files are not sealed: the writer was "
                                "stopped, or is still writing); finish or resume it first");
  }
  if (!marker.sealed.contains(name)) {
    throw std::invalid_argument("'" + path + "' is missing (" + OutputWhat(marker.kind) +
                                "'s seal does not list it)");
  }
  if (!IsRegularFile(path)) throw std::invalid_argument("'" + path + "' is missing");
  const std::string text = ReadTextFile(path);
  const Json& entry = marker.sealed[name];
  const std::size_t bytes = entry["bytes"].get<std::size_t>();
  if (text.size() < bytes) {
    throw std::invalid_argument("'" + path + "' is cut short: " + std::to_string(text.size()) +
                                " of " + std::to_string(bytes) + " bytes");
  }
  if (text.size() != bytes || Fnv1a64Hex(text) != entry["fnv1a64"].get<std::string>()) {
    throw std::invalid_argument("'" + path + "' has changed since taskff wrote it (" +
                                std::to_string(text.size()) + " bytes, " + std::to_string(bytes) +
                                " written; its checksum)");
  }
  return text;
}

}  // namespace taskff
