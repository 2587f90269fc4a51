// Output folders: a folder is taskff's only if it says so (the git habit: lockfile.c, "a
// folder is ours only if it says so"). Part of the io layer (src/io/).
//
// A writer claims its folder: a new or empty one, or one marked as its own kind of output
// by the marker DIR/.taskff, a sealed JSON file (json_util.h: SealJson) holding the
// program, its version, the kind of output and the names of the files its owner wrote (or
// was about to write). Any other non-empty folder is refused, naming it and one file in
// it, and nothing is written. Clearing an old result removes only the files the marker
// lists. When the output is finished its files are sealed: the marker records the size
// and FNV-1a 64 of each, and readers (ReadSealedFile) check a file against them before
// they believe it: a file missing, cut short or changed since is refused by name.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "src/io/enum_names.h"
#include "src/io/files.h"
#include "src/io/json_util.h"

namespace taskff {

enum class OutputKind {
  kRun,     // taskff run: a run's files (a sweep's cells too)
  kSweep,   // taskff sweep and compare: the plan, the job list, cells/, the collected tables
  kReport,  // taskff report
  kRender,  // taskff render: the frames (and OUT/motion.mp4)
  kCache,   // the offline results shared by runs (no lock: entries are written by rename)
  kBench,   // taskff bench: bench.json, a comparison folder per arm, the job list, the scorecard
};
inline constexpr EnumName<OutputKind> kOutputKindNames[] = {
    {OutputKind::kRun, "run"},       {OutputKind::kSweep, "sweep"}, {OutputKind::kReport, "report"},
    {OutputKind::kRender, "render"}, {OutputKind::kCache, "cache"}, {OutputKind::kBench, "bench"}};

inline constexpr char kMarkerFormat[] = "taskff-output";
inline constexpr int kMarkerVersion = 1;

/// What a folder's marker says.
struct OutputMarker {
  OutputKind kind = OutputKind::kRun;
  std::string version;             // of the taskff that wrote it
  std::vector<std::string> files;  // the names its owner wrote, sorted
  Json sealed;  // null, or {name: {"bytes": n, "fnv1a64": "…"}} of a finished output
};

/// A folder claimed by one writer, under its lock (FolderLock), for as long as this lives.
class OutputFolder {
 public:
  /// Claims dir for `kind` (created if missing). Throws std::invalid_argument for a folder
  /// that is not empty and not marked as this kind's output, a damaged marker, a path that
  /// is a file or a planted link; std::runtime_error for a folder that cannot be written
  /// or is held by another writer (mode kRefuse).
  OutputFolder(const std::string& dir, OutputKind kind,
               FolderLock::Mode mode = FolderLock::Mode::kRefuse);
  /// A folder this claim created and nothing was written into is removed again.
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::string& dir() const { return dir_; }
  /// True if the folder held this kind's output before (its marker).
  bool had_output() const { return had_output_; }
  /// Records that the owner is about to write these files (names inside the folder),
  /// before it writes them, so that Clear removes them again; the seal is dropped.
  void Own(const std::vector<std::string>& names);
  /// Removes every file the marker lists (and its temporaries NAME.tmp…), and the seal;
  /// returns how many files it removed. Nothing else in the folder is touched.
  int Clear();
  /// Removes the temporaries (NAME.tmp…) of the listed files that a killed write left.
  void RemoveTemporaries();
  /// The output is finished: the size and checksum of every listed file that exists.
  void Seal();
  /// The output is being changed (a resume): no longer sealed.
  void Unseal();

 private:
  void WriteMarker() const;

  std::string dir_;
  OutputKind kind_;
  FolderLock lock_;
  bool had_output_ = false;
  OutputMarker marker_;
};

/// A cache folder claimed for writing (no lock: several runs share it, each entry written
/// whole by rename): one that is new, empty, marked as a cache, or holds only files for
/// which is_entry is true (a cache made before markers) is marked; anything else is refused
/// like an output folder. Throws std::invalid_argument naming it.
void ClaimCacheFolder(const std::string& dir, bool (*is_entry)(const std::string& name));

/// The marker of dir, which must be `kind`'s output: std::invalid_argument naming the
/// folder if it has none ("not a taskff <kind> folder"), a damaged one or another kind's.
OutputMarker ReadOutputMarker(const std::string& dir, OutputKind kind);
/// The whole text of a finished output's file, checked against its seal: the output must
/// be sealed (else "is not finished"), the file listed, present, of the sealed size and
/// checksum; std::invalid_argument naming the file otherwise ("is missing", "is cut: n of
/// m bytes", "has changed since taskff wrote it").
std::string ReadSealedFile(const std::string& dir, const std::string& name,
                           const OutputMarker& marker);

/// What a folder's marker is used for in messages: "a taskff run folder".
std::string OutputWhat(OutputKind kind);

}  // namespace taskff
