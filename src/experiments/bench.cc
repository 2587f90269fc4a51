// The bench's protocol, its learners, its settings and its stored baselines (bench.h).
#include "src/experiments/bench.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "src/experiments/comparison.h"
#include "src/experiments/scene.h"
#include "src/experiments/sweep.h"
#include "src/io/files.h"
#include "src/io/json_parse.h"
#include "src/io/option_reader.h"
#include "src/io/output_folder.h"
#include "src/io/sealed_json.h"
#include "src/io/text.h"

namespace taskff {

namespace fs = std::filesystem;

namespace {

constexpr const char* kProtocolFormat = "taskff-bench-protocol";
constexpr const char* kBenchFormat = "taskff-bench";
constexpr const char* kBaselineFormat = "taskff-bench-baseline";
constexpr int kMaxArms = 20, kMaxBenchSeeds = 100, kMaxCheckpoints = 100;
// The files of a run a scorecard reads (LoadRunResult), with the run's marker and seal.
const char* const kRunFiles[] = {".taskff", "summary.json", "timing.json", "heldout.csv",
                                 "curve.csv"};

bool IsWord(const std::string& s) {
  return !s.empty() && s.size() <= 40 && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

// Sorted, unique, each in [lo, hi]: else the reader's refusal naming the key.
template <class T>
void CheckAscending(OptionReader* r, const std::string& key, const std::vector<T>& v, double lo,
                    double hi, std::size_t most) {
  if (v.empty() || v.size() > most)
    r->Fail(key, Json(v), "needs 1 to " + std::to_string(most) + " entries");
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] < lo || v[i] > hi || (i > 0 && v[i] <= v[i - 1]))
      r->Fail(
          key, Json(v),
          "entries must rise, each in [" + FormatShortest(lo) + ", " + FormatShortest(hi) + "]");
  }
}

BenchArm ReadArm(const Json& j, const std::string& folder, const std::string& what) {
  OptionReader r(j, what, "field");
  BenchArm arm;
  arm.name = r.String("name", "");
  if (!IsWord(arm.name)) r.Fail("name", arm.name, "must be a word of a–z, 0–9 and _");
  const std::string scene = r.String("scene", "");
  arm.scene = fs::absolute(fs::path(folder) / scene).lexically_normal().string();
  if (scene.empty() || !fs::is_regular_file(arm.scene))
    r.Fail("scene", scene, "is not a file (resolved from the protocol's folder)");
  const Json* baselines = r.Raw("baselines");
  if (!baselines || !baselines->is_array() || baselines->empty())
    r.Fail("baselines", baselines ? *baselines : Json(), "must be a list of learner objects");
  for (const Json& b : *baselines) {
    if (!b.is_object() || !b.contains("label") || !b["label"].is_string() ||
        !IsWord(b["label"].get<std::string>()))
      r.Fail("baselines", b, "every baseline needs a label (a word)");
  }
  arm.baselines = *baselines;
  r.Finish();
  return arm;
}

}  // namespace

std::string BenchProtocol::BaselinesDir() const { return fs::path(file).parent_path().string(); }

BenchProtocol ReadBenchProtocol(const std::string& name_or_file, const std::string& bench_dir) {
  BenchProtocol p;
  if (IsWord(name_or_file)) {
    p.file = (fs::path(bench_dir) / name_or_file / "protocol.json").string();
    if (!fs::is_regular_file(p.file)) {
      std::string known;
      if (fs::is_directory(bench_dir))
        for (const auto& e : fs::directory_iterator(bench_dir))
          if (fs::is_regular_file(e.path() / "protocol.json"))
            known += (known.empty() ? "" : ", ") + e.path().filename().string();
      throw std::invalid_argument("--protocol '" + name_or_file + "': no such protocol (known: " +
                                  (known.empty() ? "none" : known) + ")");
    }
  } else {
    p.file = name_or_file;
  }
  p.file = fs::absolute(p.file).lexically_normal().string();
  const std::string text = ReadTextFile(p.file);
  p.checksum = Fnv1a64Hex(text);
  const std::string what = "bench protocol '" + p.file + "'";
  OptionReader r(ParseJson(text, what, kSceneJsonLimits), what, "field");
  if (r.String("format", "") != kProtocolFormat)
    r.Fail("format", r.String("format", ""), std::string("must be ") + kProtocolFormat);
  p.name = r.String("name", "");
  if (!IsWord(p.name)) r.Fail("name", p.name, "must be a word of a–z, 0–9 and _");
  p.version = r.Integer("version", 0, 1, 1000000);
  for (const int s : r.IntVector("seeds", {}, 0)) p.seeds.push_back(static_cast<std::uint64_t>(s));
  CheckAscending(&r, "seeds", p.seeds, 0, 1e9, kMaxBenchSeeds);
  p.heldout_count = r.Integer("heldout", 0, 1, 10000);
  p.checkpoints = r.IntVector("checkpoints", {}, 0);
  CheckAscending(&r, "checkpoints", p.checkpoints, 0, 1e6, kMaxCheckpoints);
  p.budgets = r.NumberVector("budgets", {});
  CheckAscending(&r, "budgets", p.budgets, 1, 1e9, kMaxCheckpoints);
  p.refine = r.Integer("refine", 1, 1, 20);
  const Json* arms = r.Raw("arms");
  if (!arms || !arms->is_array() || arms->empty() || arms->size() > kMaxArms)
    r.Fail("arms", arms ? *arms : Json(), "must be a list of 1 to 20 arms");
  const std::string folder = fs::path(p.file).parent_path().string();
  for (std::size_t i = 0; i < arms->size(); ++i) {
    p.arms.push_back(ReadArm((*arms)[i], folder, what + ": arms[" + std::to_string(i) + "]"));
    for (std::size_t k = 0; k < i; ++k)
      if (p.arms[k].name == p.arms[i].name) r.Fail("arms", p.arms[i].name, "names an arm twice");
  }
  r.Finish();
  return p;
}

Json BenchLearner(const std::string& object_or_scene) {
  const std::string& t = object_or_scene;
  const bool object =
      t.find_first_not_of(" \t\n") != std::string::npos && t[t.find_first_not_of(" \t\n")] == '{';
  Json learner;
  if (object) {
    learner = ParseJson(t, "--learner", JsonLimits{1 << 20, 16, false});
    if (!learner.is_object() || !learner.contains("name") || !learner["name"].is_string())
      throw std::invalid_argument("--learner " + t + ": needs a learner object with a name");
  } else {
    const Scene scene = LoadScene(t, {});
    learner = {
        {"name", scene.learner.name}, {"options", scene.learner.options}, {"label", scene.name}};
  }
  if (!learner.contains("label")) learner["label"] = learner["name"];
  const std::string label = learner["label"].is_string() ? learner["label"].get<std::string>() : "";
  if (SafeName(label) != label || label.empty() || label.size() > 60)
    throw std::invalid_argument("--learner: label '" + learner["label"].dump() +
                                "' must be a name of letters, digits, '_', '-' and '.'");
  for (const auto& [key, value] : learner.items())
    if (key != "name" && key != "options" && key != "label" && key != "model" && key != "per_arm")
      throw std::invalid_argument("--learner: field '" + key + "' = " + value.dump() +
                                  ": unknown field (known: name, options, label, model, per_arm)");
  if (learner.contains("per_arm")) {
    const Json& per_arm = learner["per_arm"];
    if (!per_arm.is_object())
      throw std::invalid_argument("--learner: field 'per_arm' = " + per_arm.dump() +
                                  ": must be an object of arm names and options");
    for (const auto& [arm, options] : per_arm.items())
      if (!IsWord(arm) || !options.is_object())
        throw std::invalid_argument("--learner: field 'per_arm." + arm + "' = " + options.dump() +
                                    ": must be the options an arm adds (an object)");
  }
  return learner;
}

std::vector<std::string> BenchSettings(const BenchProtocol& p, const BenchArm& arm,
                                       const Json& learners) {
  Json at = Json(p.checkpoints), table = Json::array(), seeds = Json::array();
  for (std::size_t i = 1; i + 1 < p.checkpoints.size(); ++i) table.push_back(p.checkpoints[i]);
  for (const std::uint64_t s : p.seeds) seeds.push_back(s);
  return {"name=\"bench_" + arm.name + "\"",
          "tasks.count=" + std::to_string(p.checkpoints.back()),
          "heldout.count=" + std::to_string(p.heldout_count),
          "heldout.at=" + at.dump(),
          "heldout.refine=" + std::to_string(p.refine),
          "events=[]",
          "compare.seeds=" + seeds.dump(),
          "compare.table_at=" + table.dump(),
          "compare.learners=" + learners.dump()};
}

std::size_t BenchColumns(const BenchProtocol& p) {
  return p.budgets.size() + (p.refine >= 2 ? 1 : 0);
}

std::string BenchColumnName(const BenchProtocol& p, std::size_t b) {
  return b < p.budgets.size() ? "within " + FormatCount(p.budgets[b]) + " learning runs"
                              : "R_" + std::to_string(p.refine) + " (new tasks)";
}

Json BenchFolder::ToJson() const {
  return {{"format", kBenchFormat},
          {"version", 1},
          {"protocol",
           {{"file", protocol.file},
            {"name", protocol.name},
            {"version", protocol.version},
            {"fnv1a64", protocol.checksum}}},
          {"learners", learners},
          {"store", store},
          {"provenance", provenance}};
}

BenchFolder BenchFolder::FromJson(const Json& j, const std::string& what,
                                  const std::string& bench_dir) {
  if (!j.is_object() || j.value("format", "") != kBenchFormat || j.value("version", 0) != 1)
    throw std::invalid_argument(what + " is not a bench folder's bench.json of version 1");
  OptionReader r(j, what, "field");  // every field typed before it is believed
  r.String("format", kBenchFormat);
  r.Integer("version", 1, 1, 1);
  const Json* p = r.Object("protocol");
  if (p == nullptr) r.Fail("protocol", nullptr, "is missing");
  OptionReader pr(*p, what, "field", "protocol.");
  const std::string file = pr.String("file", "");
  pr.String("name", "");
  const int version = pr.Integer("version", 0, 1);
  const std::string checksum = pr.String("fnv1a64", "");
  pr.Finish();
  BenchFolder f;
  f.protocol = ReadBenchProtocol(file, bench_dir);
  if (f.protocol.checksum != checksum || f.protocol.version != version)
    throw std::invalid_argument(what + ": the protocol file '" + f.protocol.file +
                                "' has changed since the bench was planned (version " +
                                std::to_string(version) + ", FNV-1a 64 " + checksum + "; now " +
                                std::to_string(f.protocol.version) + ", " + f.protocol.checksum +
                                ")");
  const Json* learners = r.Raw("learners");
  f.learners = learners == nullptr ? Json() : *learners;
  f.store = r.Bool("store", false);
  f.provenance = r.String("provenance", "");
  const bool one_learner = f.learners.is_array() && f.learners.size() == 1 &&
                           f.learners[0].is_object() && f.learners[0].contains("label") &&
                           f.learners[0]["label"].is_string();
  if (f.store ? !f.learners.is_null() : !one_learner)
    r.Fail("learners", f.learners,
           f.store ? "a store of the baselines names no learner (null)"
                   : "must be a list of the one learner scored, an object with its label");
  r.Finish();
  return f;
}

std::string DefaultBenchOut(const BenchFolder& f) {
  const std::string label = f.store ? "baselines" : f.learners.at(0).at("label").get<std::string>();
  return "out/bench_" + f.protocol.name + "_" + FolderName(label);
}

Json BenchLearnersOf(const BenchFolder& folder, const BenchArm& arm) {
  if (folder.store) return arm.baselines;
  Json learners = Json::array();
  for (Json l : folder.learners) {  // per_arm's options of this arm on top of the options
    if (l.contains("per_arm")) {
      if (l["per_arm"].contains(arm.name)) {
        if (!l.contains("options")) l["options"] = Json::object();
        for (const auto& [key, value] : l["per_arm"][arm.name].items()) l["options"][key] = value;
      }
      l.erase("per_arm");
    }
    learners.push_back(l);
  }
  return learners;
}

namespace {

// Throws unless every cell of the comparison in dir is done.
void CheckCellsDone(const std::string& dir) {
  const SweepPlan plan = ReadSweepPlan(dir);
  for (const SweepCell& cell : plan.cells) {
    std::string damage;
    if (StatusOfRun(CellDir(dir, cell), CellScene(plan, cell), &damage) != RunStatus::kDone)
      throw std::invalid_argument("bench: cell '" + CellDir(dir, cell) + "' is not done" +
                                  (damage.empty() ? "" : " (" + damage + ")"));
  }
}

}  // namespace

void WriteBenchJson(const BenchFolder& f, const std::string& out_dir) {
  const std::string file = out_dir + "/bench.json";
  const Json j = f.ToJson();
  if (fs::exists(file) && ParseJson(ReadTextFile(file), "'" + file + "'") != j)
    throw std::invalid_argument("bench folder '" + out_dir +
                                "' holds another bench (its bench.json): choose another --out");
  WriteFileDurably(file, j.dump(2) + "\n");
}

std::string RunBench(const BenchFolder& f, const std::string& out_dir, int jobs,
                     const std::string& cache_dir) {
  if (!f.store) CheckBaselinesStored(f.protocol);
  const OutputFolder folder(out_dir, OutputKind::kBench);
  WriteBenchJson(f, folder.dir());
  for (const BenchArm& arm : f.protocol.arms) {
    const Scene scene =
        LoadScene(arm.scene, BenchSettings(f.protocol, arm, BenchLearnersOf(f, arm)));
    RunComparison(scene, folder.dir() + "/" + arm.name, jobs, cache_dir);
  }
  if (f.store) {
    StoreBaselines(f, folder.dir());
    return "";
  }
  return WriteScorecard(f, folder.dir());
}

namespace {

// A path under root (which ends in '/') relative to it; any other text as it is.
std::string UnderRoot(const std::string& text, const std::string& root) {
  return text.rfind(root, 0) == 0 ? text.substr(root.size()) : text;
}

// j with every string and key that is a path under root made relative to it.
Json RelativeTo(const Json& j, const std::string& root) {
  if (j.is_string()) return UnderRoot(j.get<std::string>(), root);
  if (j.is_array()) {
    Json a = Json::array();
    for (const Json& e : j) a.push_back(RelativeTo(e, root));
    return a;
  }
  if (!j.is_object()) return j;
  Json o = Json::object();
  for (auto it = j.begin(); it != j.end(); ++it)
    o[UnderRoot(it.key(), root)] = RelativeTo(*it, root);
  return o;
}

}  // namespace

void StoreRunRelativeTo(const std::string& run_dir, const std::string& root) {
  // Every file read through its seal first: a new seal must not vouch for a file the old one
  // refuses.
  const OutputMarker marker = ReadOutputMarker(run_dir, OutputKind::kRun);
  std::string text;
  for (const std::string f : kRunFiles)
    if (f != kMarkerFileName) {
      std::string checked = ReadSealedFile(run_dir, f, marker);
      if (f == "summary.json") text = std::move(checked);
    }
  const std::string path = run_dir + "/summary.json";
  const Json summary = ParseJson(text, path);
  const std::string prefix = fs::path(root).lexically_normal().string();
  WriteFileDurably(
      path, RelativeTo(summary, prefix.back() == '/' ? prefix : prefix + "/").dump(2) + "\n");
  OutputFolder(run_dir, OutputKind::kRun).Seal();  // its marker: summary.json's new size
}

void StoreBaselines(const BenchFolder& folder, const std::string& out_dir) {
  const BenchProtocol& p = folder.protocol;
  for (const BenchArm& arm : p.arms) {
    const std::string src = out_dir + "/" + arm.name;
    CheckCellsDone(src);
    const std::string dest = p.BaselinesDir() + "/" + arm.name, tmp = dest + ".tmp";
    if (fs::exists(dest) && !fs::is_regular_file(dest + "/baseline.json"))
      throw std::invalid_argument("bench: '" + dest +
                                  "' is not a folder of stored baselines (no baseline.json): "
                                  "it is left as it is");
    fs::remove_all(tmp);
    const SweepPlan plan = ReadSweepPlan(src);
    for (const SweepCell& cell : plan.cells) {
      const fs::path to = fs::path(tmp) / CompareRunName(cell.learner, cell.seed);
      fs::create_directories(to);
      for (const char* f : kRunFiles) fs::copy_file(fs::path(CellDir(src, cell)) / f, to / f);
      // The scenes' and model files' paths relative to the folder that holds scenes/ (the
      // repository): a stored baseline does not name the clone that made it.
      StoreRunRelativeTo(to.string(), fs::path(arm.scene).parent_path().parent_path().string());
    }
    const Json baseline = {
        {"format", kBaselineFormat},
        {"version", 1},
        {"protocol", {{"name", p.name}, {"version", p.version}, {"fnv1a64", p.checksum}}},
        {"arm", arm.name},
        {"learners", arm.baselines},
        {"seeds", p.seeds},
        {"provenance", folder.provenance}};
    WriteFileDurably(tmp + "/baseline.json", baseline.dump(2) + "\n");
    fs::remove_all(dest);
    fs::rename(tmp, dest);
  }
}

}  // namespace taskff
