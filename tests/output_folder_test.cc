// Output folders and the files in them (src/io/output_folder.h, files.h, cache.h, csv.h):
// a folder is taskff's only if it says so; locks by what a folder is, not how it is
// spelled; no planted link is followed; a sealed file that is cut or changed is named; a
// damaged or foreign cache entry is recomputed; CSV text that was cut is refused.
#include "src/io/output_folder.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "src/io/cache.h"
#include "src/io/csv.h"
#include "src/io/files.h"
#include "tests/test_util.h"

namespace taskff {
namespace output_folder_test {
namespace {

namespace fs = std::filesystem;
using testing_util::ErrorOf;

std::string Dir(const std::string& name) {
  return testing_util::FreshTempDir("taskff_output_" + name);
}

void Write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(OutputFolder, AFolderOfSomeoneElsesIsRefusedAndKeepsItsFiles) {
  const std::string d = Dir("foreign");
  fs::create_directories(d);
  Write(d + "/curve.csv", "the user's own\n");  // a name a run writes, in a folder not taskff's
  Write(d + "/notes.txt", "mine\n");
  const std::string error = ErrorOf([&] { OutputFolder f(d, OutputKind::kRun); });
  EXPECT_TRUE(Contains(error, "output folder '" + d +
                                  "' is not empty and is not a taskff run "
                                  "folder (it holds 'curve.csv'"))
      << error;
  EXPECT_EQ(ReadTextFile(d + "/curve.csv"), "the user's own\n");
  EXPECT_EQ(testing_util::EntriesOf(d).size(), 2u);  // nothing added, nothing removed
  EXPECT_FALSE(fs::exists(d + "/.taskff"));
}

TEST(OutputFolder, ClearRemovesOnlyWhatItsMarkerLists) {
  const std::string d = Dir("clear");
  {
    OutputFolder f(d, OutputKind::kReport);
    EXPECT_FALSE(f.had_output());
    f.Own({"table.md", "plot.png"});
    Write(d + "/table.md", "1\n");
    Write(d + "/plot.png", "2\n");
    Write(d + "/table.md.tmp.host.1.2", "half\n");  // a killed write's temporary
  }
  Write(d + "/README", "the user's note, added later\n");
  OutputFolder again(d, OutputKind::kReport);
  EXPECT_TRUE(again.had_output());
  EXPECT_EQ(again.Clear(), 2);
  EXPECT_EQ(testing_util::EntriesOf(d), std::vector<std::string>{"README"});
}

TEST(OutputFolder, AnotherKindsFolderIsRefused) {
  const std::string d = Dir("kind");
  {
    OutputFolder f(d, OutputKind::kSweep);
    f.Own({"sweep.json"});
    Write(d + "/sweep.json", "{}");
  }
  const std::string error = ErrorOf([&] { OutputFolder f(d, OutputKind::kRun); });
  EXPECT_TRUE(Contains(error, "is a taskff sweep folder, not a taskff run folder")) << error;
}

TEST(OutputFolder, AClaimThatWroteNothingLeavesNothing) {
  const std::string parent = Dir("nothing"), d = parent + "/out";
  fs::create_directories(parent);
  { OutputFolder f(d, OutputKind::kRun); }  // refused later, say: no file of its own written
  EXPECT_FALSE(fs::exists(d));
  fs::create_directories(d);  // the user's empty folder stays, empty
  { OutputFolder f(d, OutputKind::kRun); }
  EXPECT_TRUE(fs::exists(d));
  EXPECT_TRUE(fs::is_empty(d));
  const std::string file = parent + "/a_file";
  Write(file, "x");
  EXPECT_TRUE(Contains(ErrorOf([&] { OutputFolder f(file, OutputKind::kRun); }),
                       "is a file, not a folder"));
  EXPECT_EQ(testing_util::EntriesOf(parent).size(), 2u);  // no a_file.lock beside it
}

TEST(FolderLock, TwoPathsToOneFolderShareOneLock) {
  const std::string d = Dir("paths");
  fs::create_directories(d + "/real");
  fs::create_directory_symlink(d + "/real", d + "/link");
  const FolderLock held(d + "/real", FolderLock::Mode::kRefuse);
  for (const std::string& other : {d + "/link", d + "/real/../real", d + "/link/"}) {
    EXPECT_TRUE(Contains(ErrorOf([&] { FolderLock again(other, FolderLock::Mode::kRefuse); }),
                         "is being written by this process"))
        << other;
  }
}

TEST(FolderLock, APlantedLinkUnderTheLocksNameIsRefusedAndItsTargetUntouched) {
  const std::string d = Dir("planted");
  fs::create_directories(d + "/out");
  Write(d + "/victim", "precious\n");
  fs::create_symlink(d + "/victim", d + "/out/.taskff.lock");
  EXPECT_TRUE(Contains(ErrorOf([&] { FolderLock l(d + "/out", FolderLock::Mode::kRefuse); }),
                       "is a symbolic link: refused"));
  EXPECT_EQ(ReadTextFile(d + "/victim"), "precious\n");
}

TEST(Files, NoWriteFollowsALinkPlantedUnderItsNameOrItsTemporarysName) {
  const std::string d = Dir("links");
  fs::create_directories(d);
  Write(d + "/victim", "precious\n");
  fs::create_symlink(d + "/victim", d + "/result.json");
  WriteFileDurably(d + "/result.json", "new\n");  // the link is replaced, not written through
  EXPECT_EQ(ReadTextFile(d + "/victim"), "precious\n");
  EXPECT_FALSE(fs::is_symlink(d + "/result.json"));
  fs::create_symlink(d + "/victim", d + "/table.csv.tmp");  // CsvWriter's temporary
  CsvWriter csv(d + "/table.csv", {"a"});
  const double one = 1;
  csv.Row(&one);
  csv.Close();
  EXPECT_EQ(ReadTextFile(d + "/victim"), "precious\n");
  EXPECT_EQ(ReadTextFile(d + "/table.csv"), "a\n1\n");
  fs::create_symlink(d + "/victim", d + "/log.txt");
  EXPECT_TRUE(Contains(ErrorOf([&] { std::fclose(OpenForAppend(d + "/log.txt", true)); }),
                       "symbolic link"));
  EXPECT_EQ(ReadTextFile(d + "/victim"), "precious\n");
}

TEST(Files, AWriterNeverWritesOverItsInputs) {
  const std::string d = Dir("inputs");
  fs::create_directories(d + "/run");
  Write(d + "/run/state.json", "{}");
  for (const std::string& out : {d + "/run", d + "/run/report", d, d + "/run/"}) {
    EXPECT_TRUE(Contains(ErrorOf([&] { RefuseOutputOverInputs("report", out, {d + "/run"}); }),
                         "a writer never writes over what it reads"))
        << out;
  }
  EXPECT_TRUE(Contains(
      ErrorOf([&] { RefuseOutputOverInputs("render", d + "/run", {d + "/run/state.json"}); }),
      "contains its input"));
  EXPECT_NO_THROW(RefuseOutputOverInputs("report", d + "/elsewhere", {d + "/run"}));
  EXPECT_NO_THROW(RefuseOutputOverInputs("report", d + "/ru", {d + "/run"}));  // a prefix only
}

TEST(OutputFolder, ASealedFileCutShortOrChangedIsNamed) {
  const std::string d = Dir("seal");
  {
    OutputFolder f(d, OutputKind::kRun);
    f.Own({"curve.csv", "summary.json"});
    Write(d + "/curve.csv", "k,norm_y\n1,0.5\n2,0.25\n");
    Write(d + "/summary.json", "{\"reduction\": 2}");
    EXPECT_TRUE(Contains(
        ErrorOf([&] { ReadSealedFile(d, "curve.csv", ReadOutputMarker(d, OutputKind::kRun)); }),
        "is not finished"));
    f.Seal();
  }
  OutputMarker m = ReadOutputMarker(d, OutputKind::kRun);
  EXPECT_EQ(ReadSealedFile(d, "curve.csv", m), "k,norm_y\n1,0.5\n2,0.25\n");
  Write(d + "/curve.csv", "k,norm_y\n1,0.5\n2,0.2");  // cut mid-number
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadSealedFile(d, "curve.csv", m); }),
                       "'" + d + "/curve.csv' is cut short: 20 of 22 bytes"));
  Write(d + "/summary.json", "{\"reduction\": 3}");  // one digit changed, still valid JSON
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadSealedFile(d, "summary.json", m); }),
                       "has changed since taskff wrote it"));
  fs::remove(d + "/summary.json");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadSealedFile(d, "summary.json", m); }), "is missing"));
  // The marker itself is checked: one changed byte is a damaged marker, named.
  std::string marker = ReadTextFile(d + "/.taskff");
  marker[marker.find("curve.csv")] = 'C';
  Write(d + "/.taskff", marker);
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadOutputMarker(d, OutputKind::kRun); }),
                       "the marker '" + d + "/.taskff' is corrupt"));
  EXPECT_TRUE(Contains(ErrorOf([&] { OutputFolder f(d, OutputKind::kRun); }), "is corrupt"));
}

TEST(OutputFolder, AMarkerThatListsFilesOutsideItsFolderIsRefused) {
  const std::string d = Dir("crafted");
  fs::create_directories(d);
  Write(d + "/.taskff", SealJson(kMarkerFormat, kMarkerVersion,
                                 Json{{"program", "taskff"},
                                      {"kind", "run"},
                                      {"files", {"../victim"}},
                                      {"sealed", nullptr}}));
  EXPECT_TRUE(Contains(ErrorOf([&] { OutputFolder f(d, OutputKind::kRun); }),
                       "lists a file that is not in its folder"));
}

TEST(OfflineCache, ADamagedOrForeignEntryIsRecomputedNeverUsed) {
  const std::string d = Dir("cache");
  const OfflineCache cache(d);
  const Json key{{"model", "a"}, {"p", 1}};
  cache.Write("toy", key, Json{{"u", 0.125}}, "toy");
  double u = 0;
  const auto decode = [&](const Json& j) { u = j.at("u").get<double>(); };
  ASSERT_TRUE(cache.Read("toy", key, "toy", decode));
  EXPECT_EQ(u, 0.125);
  const std::string file = cache.File("toy", key);
  std::string text = ReadTextFile(file);
  text.replace(text.find("0.125"), 5, "0.126");  // one number changed: still valid JSON
  Write(file, text);
  u = 0;
  EXPECT_FALSE(cache.Read("toy", key, "toy", decode));  // recomputed, with a notice
  EXPECT_EQ(u, 0);
  // An entry made for another key, under this key's name (a renamed file): not used.
  const Json other{{"model", "b"}, {"p", 1}};
  cache.Write("toy", other, Json{{"u", 9.0}}, "toy");
  fs::rename(cache.File("toy", other), file);
  EXPECT_FALSE(cache.Read("toy", key, "toy", decode));
  EXPECT_EQ(u, 0);
  EXPECT_TRUE(fs::exists(d + "/.taskff"));  // the folder says it is a cache
}

TEST(OfflineCache, AResumeRefusesAnEntryOtherThanTheOneItBeganWith) {
  const std::string d = Dir("cache_resume");
  const Json key{{"model", "a"}};
  OfflineCache before(d);
  before.Write("toy", key, Json{{"u", 1.0}}, "toy");
  const std::map<std::string, std::string> used = before.Used();
  ASSERT_EQ(used.size(), 1u);
  OfflineCache after(d);  // another valid entry of the same key, written meanwhile
  after.Expect(used);
  const auto decode = [](const Json&) {};
  EXPECT_TRUE(after.Read("toy", key, "toy", decode));  // the same one: fine
  OfflineCache changed(d);
  changed.Write("toy", key, Json{{"u", 2.0}}, "toy");
  OfflineCache resumed(d);
  resumed.Expect(used);
  EXPECT_TRUE(Contains(ErrorOf([&] { resumed.Read("toy", key, "toy", decode); }),
                       "is not the one this run used before it was interrupted"));
}

TEST(OfflineCache, AFolderOfSomeoneElsesIsNotWritten) {
  const std::string d = Dir("cache_foreign");
  fs::create_directories(d);
  Write(d + "/thesis.tex", "mine");
  const OfflineCache cache(d);
  cache.Write("toy", Json{{"k", 1}}, Json{{"u", 1.0}}, "toy");  // a warning, no entry
  EXPECT_EQ(testing_util::EntriesOf(d), std::vector<std::string>{"thesis.tex"});
  const std::string old = Dir("cache_old");  // a cache from before markers: its entries only
  fs::create_directories(old);
  Write(old + "/node_optima_0123456789abcdef.json", "{}");
  OfflineCache(old).Write("toy", Json{{"k", 1}}, Json{{"u", 1.0}}, "toy");
  EXPECT_EQ(testing_util::EntriesOf(old).size(), 2u);
  EXPECT_TRUE(IsCacheEntryName("best_fit_0123456789abcdef.json"));
  EXPECT_TRUE(IsCacheEntryName("ceiling_0123456789abcdef.json.tmp.host.1.2"));
  EXPECT_FALSE(IsCacheEntryName("thesis_0123456789abcdef.json.bak"));
  EXPECT_FALSE(IsCacheEntryName("Thesis_0123456789abcdef.json"));
}

TEST(Csv, AnEmptyCutOrRaggedTextIsRefusedNamingIt) {
  EXPECT_EQ(ParseCsv("a,b\n1,2\n", "t").rows.size(), 1u);
  EXPECT_TRUE(Contains(ErrorOf([] { ParseCsv("", "'c.csv'"); }), "'c.csv' is empty"));
  EXPECT_TRUE(Contains(ErrorOf([] { ParseCsv("a,b\n1,2", "'c.csv'"); }),
                       "is cut: its last line ends without a line break"));
  EXPECT_TRUE(Contains(ErrorOf([] { ParseCsv("a,b\n1,2\n3\n", "'c.csv'"); }),
                       "row 2 has 1 fields, the header 2"));
  EXPECT_EQ(CsvNumber("inf", "x"), INFINITY);
  EXPECT_TRUE(
      Contains(ErrorOf([] { CsvNumber("0.2x", "'c.csv': row 1"); }), "'0.2x' is not a number"));
}

}  // namespace
}  // namespace output_folder_test
}  // namespace taskff
