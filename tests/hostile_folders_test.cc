// Nothing lost, nothing silently wrong, through the program: folders that are someone
// else's, links planted under the names taskff writes, writers over their own inputs,
// damaged and foreign caches, inputs changed under a resume, run files cut short, grids too
// large to plan and comparisons in which everything diverged. Each case is what a user
// did; each test runs the program as the user did (TASKFF_TOOL_UNDER_TEST runs them against
// another build of it).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <utility>

#include "src/io/files.h"
#include "src/io/json_util.h"
#include "tests/test_util.h"

namespace taskff {
namespace hostile_folders_test {
namespace {

namespace fs = std::filesystem;
using testing_util::RunShell;
using testing_util::RunTaskffTool;

const std::string kScenes = TASKFF_SOURCE_DIR "/scenes/";
const std::string kSmall =
    " --no-plots --set tasks.count=3 --set heldout.count=2 --set 'heldout.at=[]'";
// Fixed interpolation on the arm with a cache, in about 2 s: 8 nodes, one LM iteration.
const std::string kCached =
    " --no-plots --set 'learner.options.nodes=[2,2,2]' --set learner.options.max_iterations=1"
    " --set tasks.count=5 --set heldout.count=4";

std::string Dir(const std::string& name) {
  return testing_util::FreshTempDir("taskff_hostile_folders_" + name);
}

void Write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

void ExpectExit(const std::pair<int, std::string>& r, int code, const std::string& says) {
  EXPECT_EQ(r.first, code) << r.second;
  EXPECT_NE(r.second.find(says), std::string::npos) << "expected '" << says << "' in\n" << r.second;
}

// The final R a run printed ("R = 2.75" of its last checkpoint line).
std::string PrintedR(const std::string& out) {
  const std::size_t at = out.rfind(", R = ");
  return at == std::string::npos ? "" : out.substr(at + 6, out.find('\n', at) - at - 6);
}

// The arm's model with link 1 of mass 1.5: another arm, in a file of the user's.
std::string HeavierArm(const std::string& dir) {
  std::string xml = ReadTextFile(TASKFF_SOURCE_DIR "/models/flexible_arm.xml");
  const std::string link1 = "<inertial pos=\"0.5 0 0\" mass=\"1\"";
  xml.replace(xml.find(link1), link1.size(), "<inertial pos=\"0.5 0 0\" mass=\"1.5\"");
  const std::string path = dir + "_heavier_arm.xml";
  Write(path, xml);
  return path;
}

TEST(HostileFolders, ARunIntoAFolderOfTheUsersIsRefusedAndDeletesNothing) {
  const std::string d = Dir("users");
  fs::create_directories(d);
  for (const char* name : {"curve.csv", "summary.json", "thesis.tex"}) Write(d + "/" + name, name);
  ExpectExit(RunTaskffTool("run " + kScenes + "fig5.json --out " + d + kSmall), 2,
             "is not empty and is not a taskff run folder (it holds 'curve.csv'");
  for (const char* name : {"curve.csv", "summary.json", "thesis.tex"})
    EXPECT_EQ(ReadTextFile(d + "/" + name), name) << name;
  // A run's own folder is a run's: a second run replaces the first's files, only those.
  const std::string run = Dir("own");
  ASSERT_EQ(RunTaskffTool("run " + kScenes + "fig5.json --out " + run + kSmall).first, 0);
  Write(run + "/notes.txt", "mine");
  EXPECT_EQ(RunTaskffTool("run " + kScenes + "fig5.json --out " + run + kSmall + " --seed 2").first,
            0);
  EXPECT_EQ(ReadTextFile(run + "/notes.txt"), "mine");
}

TEST(HostileFolders, TwoRunsIntoOneFolderByTwoPathsAreOneWriter) {
  const std::string d = Dir("two_paths");
  fs::create_directories(d + "/real");
  fs::create_directory_symlink(d + "/real", d + "/link");
  const std::string tool = testing_util::TaskffTool(), scene = kScenes + "fig5.json";
  const auto [rc, out] = RunShell(
      "(" + tool + " run " + scene + " --out " + d + "/real --no-plots --set tasks.count=400 " +
      "--set heldout.count=20 > " + d + ".first 2>&1 & pid=$!; while [ ! -s " + d +
      "/real/curve.csv ]; do sleep 0.05; done; " + tool + " run " + scene + " --out " + d +
      "/link --no-plots --seed 2; echo \"second $?\"; wait $pid; echo \"first $?\")");
  EXPECT_NE(out.find("second 2"), std::string::npos) << out;
  EXPECT_NE(out.find("is being written by another process"), std::string::npos) << out;
  EXPECT_NE(out.find("first 0"), std::string::npos) << out;
  const std::string summary = ReadTextFile(d + "/real/summary.json");
  EXPECT_NE(summary.find("\"seed\": 1"), std::string::npos);  // the first's files, whole
}

TEST(HostileFolders, LinksPlantedUnderTheNamesTaskffWritesAreNeverFollowed) {
  const std::string d = Dir("planted");
  fs::create_directories(d + "/out");
  Write(d + "/victim", "precious\n");
  // The lock (inside the folder now, beside it before) and the write test's name.
  fs::create_symlink(d + "/victim", d + "/out/.taskff.lock");
  fs::create_symlink(d + "/victim", d + "/out.lock");
  fs::create_symlink(d + "/victim", d + "/out/.taskff_write_test");
  const auto r = RunTaskffTool("run " + kScenes + "fig5.json --out " + d + "/out" + kSmall);
  EXPECT_EQ(r.first, 2) << r.second;
  EXPECT_EQ(ReadTextFile(d + "/victim"), "precious\n");
  // In a run's own folder, a link under a result's name is replaced, not written through.
  const std::string run = Dir("planted_run");
  ASSERT_EQ(RunTaskffTool("run " + kScenes + "fig5.json --out " + run + kSmall).first, 0);
  for (const char* name : {"summary.json", "heldout.csv.tmp", "curve.csv"}) {
    fs::remove(run + "/" + name);
    fs::create_symlink(d + "/victim", run + "/" + name);
  }
  EXPECT_EQ(RunTaskffTool("run " + kScenes + "fig5.json --out " + run + kSmall).first, 0);
  EXPECT_EQ(ReadTextFile(d + "/victim"), "precious\n");
  EXPECT_FALSE(fs::is_symlink(run + "/summary.json"));
}

TEST(HostileFolders, AReportIntoItsOwnInputIsRefusedAndARenderReplacesItsFrames) {
  const std::string run = Dir("report_input");
  ASSERT_EQ(RunTaskffTool("run " + kScenes + "fig5.json --out " + run + kSmall).first, 0);
  const std::string summary = ReadTextFile(run + "/summary.json");
  ExpectExit(RunTaskffTool("report --out " + run + " a=" + run + " b=" + run), 2,
             "a writer never writes over what it reads");
  ExpectExit(RunTaskffTool("report --out " + run + "/report a=" + run + " b=" + run), 2,
             "lies inside its input");
  EXPECT_EQ(ReadTextFile(run + "/summary.json"), summary);
  EXPECT_FALSE(fs::exists(run + "/main_table.md"));
  const std::string frames = Dir("frames");
  ASSERT_EQ(RunTaskffTool("render --out " + frames + " --fps 20 --size 64x48").first, 0);
  ASSERT_EQ(RunTaskffTool("render --out " + frames + " --fps 4 --size 64x48").first, 0);
  int pngs = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(frames))
    pngs += e.path().extension() == ".png" ? 1 : 0;
  EXPECT_EQ(pngs, 9);  // [0, 2 s] at 4 fps: this render's frames alone
  ExpectExit(RunTaskffTool("render --out " + run + " --state " + run + "/learner_state.json"), 2,
             "contains its input");
}

// Every file under dir (hidden ones, the marker and its seals, included) and its bytes.
std::map<std::string, std::string> FolderBytes(const std::string& dir) {
  std::map<std::string, std::string> bytes;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      bytes[fs::relative(e.path(), dir).string()] = ReadTextFile(e.path().string());
  return bytes;
}

// A refused command leaves every byte of the folders it was given: a resume of a finished
// run that holds another run's checkpoint, a report or a render into a run's folder. The
// run stays sealed: a report of it still runs.
TEST(HostileFolders, ARefusedCommandLeavesEveryByteOfItsFolders) {
  const std::string d = Dir("refused"), run = d + "/run", other = d + "/other";
  ASSERT_EQ(RunTaskffTool("run " + kScenes + "fig5.json --out " + run + kSmall).first, 0);
  ASSERT_EQ(
      RunTaskffTool("run " + kScenes + "fig5.json --out " + other + kSmall + " --set tasks.count=4")
          .first,
      0);
  fs::copy_file(other + "/checkpoint.json", run + "/checkpoint.json",
                fs::copy_options::overwrite_existing);
  const std::map<std::string, std::string> before = FolderBytes(run), theirs = FolderBytes(other);
  ASSERT_TRUE(before.count(".taskff"));
  ExpectExit(RunTaskffTool("run --resume " + run + " --no-plots"), 2, "cannot resume");
  EXPECT_EQ(FolderBytes(run), before);
  ExpectExit(RunTaskffTool("report --out " + run + " a=" + run + " b=" + other), 2,
             "a writer never writes over what it reads");
  ExpectExit(RunTaskffTool("report --out " + other + " a=" + run + " b=" + run), 2, "");
  ExpectExit(RunTaskffTool("render --out " + run + " --state " + other + "/learner_state.json"), 2,
             "");
  EXPECT_EQ(FolderBytes(run), before);
  EXPECT_EQ(FolderBytes(other), theirs);
  const auto report = RunTaskffTool("report --out " + d + "/report a=" + other + " b=" + other);
  EXPECT_EQ(report.first, 0) << report.second;  // the other run, still sealed, is reported
}

// Another arm (`arm`: its settings) run with a cache of the stock arm's (`before`: that
// run's output) gets its own node optima: the R of a run with no cache at all.
void ExpectItsOwnOptima(const std::string& scene, const std::string& d, const std::string& cache,
                        const std::string& arm, const std::pair<int, std::string>& before) {
  const auto shared =
      RunTaskffTool("run " + scene + " --out " + d + "/shared --cache " + cache + kCached + arm);
  const auto cold = RunTaskffTool("run " + scene + " --out " + d + "/cold --cache " + d +
                                  "/empty_cache" + kCached + arm);
  ASSERT_EQ(shared.first, 0) << shared.second;
  ASSERT_EQ(cold.first, 0) << cold.second;
  EXPECT_EQ(PrintedR(shared.second), PrintedR(cold.second));
  EXPECT_NE(PrintedR(shared.second), PrintedR(before.second));
}

TEST(HostileFolders, ADamagedCacheEntryIsRecomputedAndAnotherArmsIsNotUsed) {
  const std::string d = Dir("cache"), cache = d + "/cache";
  // Fixed interpolation on the analytic plant: node optima in a few milliseconds.
  const std::string analytic = "run " + kScenes +
                               "illustrative.json --no-plots --set learner.name=fixed_interpolation"
                               " --set 'learner.options={\"nodes\":[3,3],\"width\":0.4}'"
                               " --set tasks.count=3 --set heldout.count=20 --cache " +
                               cache;
  const auto clean = RunTaskffTool(analytic + " --out " + d + "/a");
  ASSERT_EQ(clean.first, 0) << clean.second;
  std::string entry;
  for (const fs::directory_entry& e : fs::directory_iterator(cache))
    if (e.path().filename().string().rfind("node_optima_", 0) == 0) entry = e.path().string();
  ASSERT_FALSE(entry.empty());
  std::string text = ReadTextFile(entry);  // one number of U* changed: still valid JSON
  const std::size_t u =
      text.find_first_of("0123456789", text.find("\"data\":[", text.find("\"u\":{")));
  text.insert(u, "1");
  Write(entry, text);
  const auto damaged = RunTaskffTool(analytic + " --out " + d + "/b");
  ASSERT_EQ(damaged.first, 0) << damaged.second;
  EXPECT_NE(damaged.second.find("recomputing"), std::string::npos) << damaged.second;
  EXPECT_EQ(PrintedR(damaged.second), PrintedR(clean.second));
  // Another arm (a model file of the user's, link 1 heavier) with the stock arm's cache: its
  // own node optima, the R of a run with no cache at all.
  const std::string scene = kScenes + "fixed_interpolation.json";
  const auto stock =
      RunTaskffTool("run " + scene + " --out " + d + "/stock --cache " + cache + kCached);
  ASSERT_EQ(stock.first, 0) << stock.second;
  ExpectItsOwnOptima(scene, d, cache, " --set plant.model_path=" + HeavierArm(d), stock);
}

// Starts a run, kills it (SIGKILL) once its curve has `rows` rows (a checkpoint every 10
// tasks), and waits for it.
void KillAfter(const std::vector<std::string>& args, const std::string& out, int rows) {
  const pid_t pid = testing_util::SpawnQuietly(args);
  ASSERT_GT(pid, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  auto lines = [&] {
    if (!fs::exists(out + "/curve.csv")) return 0;
    const std::string t = ReadTextFile(out + "/curve.csv");
    return static_cast<int>(std::count(t.begin(), t.end(), '\n'));
  };
  while (std::chrono::steady_clock::now() < deadline && lines() < rows + 1)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it was killed";
}

TEST(HostileFolders, AResumeRefusesAModelFileOrACacheEntryChangedSince) {
  const std::string d = Dir("resume"), model = d + "_arm.xml";
  fs::copy_file(TASKFF_SOURCE_DIR "/models/flexible_arm.xml", model,
                fs::copy_options::overwrite_existing);
  const std::string run = d + "/run";
  KillAfter({testing_util::TaskffTool(), "run", kScenes + "fig5.json", "--out", run, "--no-plots",
             "--set", "tasks.count=400", "--set", "heldout.count=4", "--set",
             "output.checkpoint_every=10", "--set", "plant.model_path=" + model},
            run, 30);
  Write(model, ReadTextFile(HeavierArm(d)));  // the user edits the model file meanwhile
  ExpectExit(RunTaskffTool("run --resume " + run + " --no-plots"), 2,
             "the file '" + model + "' it is built from has changed since its checkpoint");
  // A cache entry replaced by another valid one of the same key (another version's, say).
  const std::string cached = d + "/cached", cache = d + "/cache";
  KillAfter({testing_util::TaskffTool(), "run", kScenes + "fixed_interpolation.json", "--out",
             cached, "--cache", cache, "--no-plots", "--set", "learner.options.nodes=[2,2,2]",
             "--set", "learner.options.max_iterations=1", "--set", "tasks.count=400", "--set",
             "heldout.count=4", "--set", "output.checkpoint_every=10"},
            cached, 30);
  for (const fs::directory_entry& e : fs::directory_iterator(cache)) {
    const std::string path = e.path().string();
    if (e.path().filename().string().rfind("node_optima_", 0) != 0) continue;
    const std::string text = ReadTextFile(path);
    Json payload = Json::parse(text)["payload"];
    payload["payload"]["runs"] = payload["payload"]["runs"].get<long>() + 1;
    Write(path, SealJson(Json::parse(text)["format"], Json::parse(text)["version"], payload));
  }
  ExpectExit(RunTaskffTool("run --resume " + cached + " --no-plots"), 2,
             "is not the one this run used before it was interrupted");
}

// The papers' arm split as a user splits a model: its bodies in parts/bodies.xml, which the
// main file includes. Returns {main file, included file}.
std::pair<std::string, std::string> SplitArm(const std::string& dir) {
  const std::string xml = ReadTextFile(TASKFF_SOURCE_DIR "/models/flexible_arm.xml");
  const std::size_t a = xml.find("  <worldbody>");
  const std::size_t b = xml.find("</worldbody>") + std::string("</worldbody>").size();
  fs::create_directories(dir + "/parts");
  const std::string main = dir + "/split_arm.xml", bodies = dir + "/parts/bodies.xml";
  Write(bodies, "<mujoco>\n" + xml.substr(a, b - a) + "\n</mujoco>\n");
  Write(main, xml.substr(0, a) + "  <include file=\"parts/bodies.xml\"/>" + xml.substr(b));
  return {main, bodies};
}

// Link 1 of the bodies in `path` made heavier (mass 1 → 1.5), in place.
void EditLink1(const std::string& path) {
  std::string xml = ReadTextFile(path);
  const std::string link1 = "<inertial pos=\"0.5 0 0\" mass=\"1\"";
  ASSERT_NE(xml.find(link1), std::string::npos);
  xml.replace(xml.find(link1), link1.size(), "<inertial pos=\"0.5 0 0\" mass=\"1.5\"");
  Write(path, xml);
}

// An included file is the model as much as the main file: an edit of it is another arm to
// the offline cache (its own node optima, as a run with no cache computes them) and to a
// resume (refused, naming the included file).
TEST(HostileFolders, AnEditedIncludedFileIsAnotherArmToTheCacheAndToAResume) {
  const std::string d = Dir("include");
  const auto [main, bodies] = SplitArm(d);
  const std::string scene = kScenes + "fixed_interpolation.json", cache = d + "/cache";
  const std::string arm = " --set plant.model_path=" + main;
  const auto before =
      RunTaskffTool("run " + scene + " --out " + d + "/a --cache " + cache + kCached + arm);
  ASSERT_EQ(before.first, 0) << before.second;
  EditLink1(bodies);
  ExpectItsOwnOptima(scene, d, cache, arm, before);
  // A run interrupted, the included file edited back, the resume refused.
  const std::string run = d + "/run";
  KillAfter({testing_util::TaskffTool(), "run", kScenes + "fig5.json", "--out", run, "--no-plots",
             "--set", "tasks.count=400", "--set", "heldout.count=4", "--set",
             "output.checkpoint_every=10", "--set", "plant.model_path=" + main},
            run, 30);
  Write(bodies, ReadTextFile(d + "/parts/bodies.xml") + "<!-- edited -->\n");
  ExpectExit(RunTaskffTool("run --resume " + run + " --no-plots"), 2,
             "the file '" + bodies + "' it is built from has changed since its checkpoint");
}

// A comparison's done cell is of the files it was made from: with the included file edited
// (the scene unchanged) the cells run again, said so, and the table is the edited arm's.
TEST(HostileFolders, AComparisonRedoesTheCellsOfAnEditedIncludedFile) {
  const std::string d = Dir("include_cells");
  const auto [main, bodies] = SplitArm(d);
  const std::string compare =
      "compare " + kScenes + "compare.json --out " + d + "/cmp --cache " + d +
      "/cache --jobs 2 --set plant.model_path=" + main +
      " --set tasks.count=4 --set heldout.count=3 --set 'heldout.at=[2]'"
      " --set 'compare.learners=[{\"label\":\"papers\",\"name\":\"adaptive_affine\"}]'"
      " --set 'compare.seeds=[1,2]'";
  const auto first = RunTaskffTool(compare);
  ASSERT_EQ(first.first, 0) << first.second;
  const auto again = RunTaskffTool(compare);  // nothing changed: nothing run
  ASSERT_EQ(again.first, 0) << again.second;
  EXPECT_NE(again.second.find("2 cells, 2 done before, running 0"), std::string::npos)
      << again.second;
  const std::string table = ReadTextFile(d + "/cmp/comparison.md");
  EditLink1(bodies);
  const auto edited = RunTaskffTool(compare);
  ASSERT_EQ(edited.first, 0) << edited.second;
  EXPECT_NE(edited.second.find("2 cells, 0 done before, running 2"), std::string::npos)
      << edited.second;
  EXPECT_NE(edited.second.find("it is built from has changed since it ran"), std::string::npos)
      << edited.second;
  EXPECT_NE(ReadTextFile(d + "/cmp/comparison.md"), table);
}

TEST(HostileFolders, AReportOnARunWhoseCurveIsCutEmptyOrMissingIsRefusedNamingIt) {
  const std::string d = Dir("cut");
  const std::string run = d + "/run", other = d + "/other";
  ASSERT_EQ(RunTaskffTool("run " + kScenes + "fig5.json --out " + run + kSmall).first, 0);
  ASSERT_EQ(RunTaskffTool("run " + kScenes + "fig5.json --out " + other + kSmall).first, 0);
  const std::string curve = ReadTextFile(run + "/curve.csv");
  const std::string report = "report --out " + d + "/report a=" + run + " b=" + other;
  Write(run + "/curve.csv", curve.substr(0, curve.size() - 5));  // its last row cut mid-number
  ExpectExit(RunTaskffTool(report), 2, "'" + run + "/curve.csv' is cut short");
  Write(run + "/curve.csv", "");
  ExpectExit(RunTaskffTool(report), 2, "'" + run + "/curve.csv' is cut short");
  fs::remove(run + "/curve.csv");
  ExpectExit(RunTaskffTool(report), 2, "'" + run + "/curve.csv' is missing");
  EXPECT_FALSE(fs::exists(d + "/report"));
}

TEST(HostileFolders, AGridOfTenMillionCellsIsRefusedBeforeItIsPlanned) {
  const std::string d = Dir("grid");
  std::string grid;
  const char* fields[] = {"rho", "mu", "c", "deadzone", "width", "excitation", "nu"};
  for (const char* f : fields)
    grid += std::string(" --grid learner.options.") + f + "=1,2,3,4,5,6,7,8,9,10";
    // Bounded memory, so that a build that allocates the plan fails fast instead of swapping
    // (not under AddressSanitizer, which reserves terabytes of address space for its shadow).
#if defined(__SANITIZE_ADDRESS__) || (defined(__has_feature) && __has_feature(address_sanitizer))
  const std::string limit;
#else
  const std::string limit = "ulimit -v 4000000; ";
#endif
  const auto r = RunShell(limit + testing_util::TaskffTool() + " sweep " + kScenes +
                          "fig5.json --plan --out " + d + grid);
  ExpectExit(r, 2, "are more than 100000 cells, the limit of one sweep");
  EXPECT_FALSE(fs::exists(d + "/sweep.json"));
}

TEST(HostileFolders, AComparisonInWhichEverythingDivergedIsNoResult) {
  const std::string d = Dir("diverged");
  const auto r = RunTaskffTool("compare " + kScenes + "noise.json --out " + d +
                               " --jobs 2 --set tasks.count=6 --set heldout.count=3"
                               " --set 'plant.kp=[1e9,1e9]' --set 'heldout.at=[3]'"
                               " --set 'compare.table_at=[3]' --set 'compare.seeds=[1]'");
  ExpectExit(r, 3, "diverged: not a result");
  const std::string table = ReadTextFile(d + "/comparison.md");
  EXPECT_NE(table.find("| diverged | diverged | diverged–diverged |"), std::string::npos) << table;
  EXPECT_EQ(table.find("inf"), std::string::npos) << table;
  const std::string csv = ReadTextFile(d + "/comparison.csv");
  EXPECT_EQ(csv.find("inf,inf,inf"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",diverged,diverged,diverged,"), std::string::npos) << csv;
}

}  // namespace
}  // namespace hostile_folders_test
}  // namespace taskff
