// Hostile structure, not values: scene, state and checkpoint files of any depth, size and
// encoding, and command-line bytes that are not UTF-8, each get exit 2 and a message that
// names the file (docs/reliability.md: the limits), never a crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "src/experiments/checkpoint.h"
#include "src/io/files.h"
#include "src/io/json_util.h"
#include "src/io/text.h"
#include "tests/test_util.h"

namespace taskff {
namespace hostile_input_test {
namespace {

using testing_util::RunTaskffTool;

const std::string kSmall =
    " --set tasks.count=3 --set heldout.count=2 --set 'heldout.at=[]' --no-plots";

std::string Dir(const std::string& name) {
  const std::string dir = testing_util::FreshTempDir("taskff_hostile_" + name);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string Write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// The payload of a sealed file's text, unchecked (to craft one).
Json OpenCheckpointText(const std::string& text) { return Json::parse(text)["payload"]; }

std::string Nested(const std::string& open, const std::string& inner, const std::string& close,
                   int depth) {
  std::string text;
  for (int i = 0; i < depth; ++i) text += open;
  text += inner;
  for (int i = 0; i < depth; ++i) text += close;
  return text;
}

void ExpectRefused(const std::string& args, const std::string& says) {
  const auto [rc, out] = RunTaskffTool(args);
  EXPECT_EQ(rc, 2) << args.substr(0, 200) << "\n" << out.substr(0, 2000);
  EXPECT_NE(out.find(says), std::string::npos) << out.substr(0, 2000);
}

TEST(HostileInput, DeepNestingInAnyFieldOfASceneIsRefusedBeforeItIsBuilt) {
  const std::string d = Dir("deep");
  const std::string arrays =
      Write(d, "arrays.json", "{\"plant\": " + Nested("[", "", "]", 200000) + "}");
  ExpectRefused("run " + arrays + " --out " + d + "/o",
                "nests arrays and objects deeper than 64 (at plant[]");
  const std::string objects = Write(d, "objects.json",
                                    "{\"learner\": {\"name\": \"zero\", \"options\": " +
                                        Nested("{\"a\": ", "1", "}", 100000) + "}}");
  ExpectRefused("run " + objects + " --out " + d + "/o", "(at learner.options.a.a.a");
  // 64 levels are a scene's to use (the fields then say what is wrong with them).
  const std::string fine = Write(d, "fine.json", "{\"comment\": " + Nested("[", "", "]", 63) + "}");
  ExpectRefused("run " + fine + " --out " + d + "/o", "field 'comment'");
  // The same from --set, and from a comment-free line of the program.
  ExpectRefused("run " TASKFF_SOURCE_DIR "/scenes/fig5.json --out " + d +
                    "/o --set 'plant.kp=" + Nested("[", "", "]", 5000) + "'",
                "nests arrays and objects deeper than 64");
}

TEST(HostileInput, DuplicateKeysAreNamedByTheirPath) {
  const std::string d = Dir("dup");
  ExpectRefused("run " + Write(d, "a.json", R"({"seed": 1, "seed": 2})") + " --out " + d + "/o",
                "field 'seed' is given twice");
  ExpectRefused(
      "run " +
          Write(d, "b.json", R"({"learner": {"name": "zero", "options": {"rho": 1, "rho": 2}}})") +
          " --out " + d + "/o",
      "field 'learner.options.rho' is given twice");
}

TEST(HostileInput, EncodingsAndNumbersBeyondADouble) {
  const std::string d = Dir("enc");
  const std::string scene = R"({"tasks": {"count": 3}, "heldout": {"count": 2}})";
  // A UTF-8 byte-order mark is skipped; the scene runs.
  const auto [rc, out] = RunTaskffTool("run " + Write(d, "bom8.json", "\xEF\xBB\xBF" + scene) +
                                       " --out " + d + "/bom8 --no-plots");
  EXPECT_EQ(rc, 0) << out;
  ExpectRefused(
      "run " + Write(d, "bom16.json", std::string("\xFF\xFE{\0}\0", 6)) + " --out " + d + "/o",
      "is UTF-16 or UTF-32 (it starts with a byte-order mark)");
  ExpectRefused("run " + Write(d, "latin1.json", "{\"name\": \"caf\xE9\"}") + " --out " + d + "/o",
                "ill-formed UTF-8 byte");
  ExpectRefused("run " + Write(d, "huge.json", R"({"seed": 1e400})") + " --out " + d + "/o",
                "number overflow parsing '1e400'");
  ExpectRefused("run " TASKFF_SOURCE_DIR "/scenes/fig5.json --out " + d +
                    "/o --set \"$(printf 'name=\\377')\"",
                "is not valid UTF-8");
}

TEST(HostileInput, AFileLargerThanItsLimitIsRefusedBeforeItIsRead) {
  const std::string d = Dir("size");
  std::string text = "{}";
  text.resize((std::size_t{64} << 20) + 1, ' ');
  ExpectRefused("run " + Write(d, "big.json", text) + " --out " + d + "/o",
                "bytes, more than the limit of 67108864");
}

TEST(HostileInput, StateAndCheckpointFilesOfAnyDepthAreRefused) {
  const std::string d = Dir("state");
  const std::string deep = Nested("[", "", "]", 300000);
  ExpectRefused("eval " + Write(d, "state.json", deep) + " --tasks 1,2,0.5",
                "state file '" + d + "/state.json' nests arrays and objects deeper than 64");
  const std::string run = d + "/run";
  ASSERT_EQ(RunTaskffTool("run " TASKFF_SOURCE_DIR "/scenes/fig5.json --out " + run + kSmall).first,
            0);
  Write(run, "checkpoint.json",
        R"({"format": "taskff-checkpoint", "version": 1, "payload": )" + deep + "}");
  ExpectRefused("run --resume " + run, "checkpoint '" + run + "/checkpoint.json' nests");
  Write(run, "checkpoint.json", R"({"format": 1, "format": 2})");
  ExpectRefused("run --resume " + run, "field 'format' is given twice");
}

TEST(HostileInput, ACheckpointWithAValidChecksumButNumbersOutOfRangeIsRefused) {
  // FNV-1a is a checksum, not a signature: a crafted file passes it. Its integers are read
  // checked (a double cast to int is undefined behaviour; the fuzzer found it).
  const std::string d = Dir("crafted");
  const std::string run = d + "/run";
  ASSERT_EQ(RunTaskffTool("run " TASKFF_SOURCE_DIR "/scenes/fig5.json --out " + run + kSmall).first,
            0);
  Json payload = OpenCheckpointText(ReadTextFile(run + "/checkpoint.json"));
  payload["tasks_done"] = 1e300;
  Write(run, "checkpoint.json", SealJson(kCheckpointFormat, kCheckpointVersion, payload));
  ExpectRefused("run --resume " + run, "tasks_done = 1e+300: expected an integer in");
  payload["tasks_done"] = 3;
  payload["noise"]["s"][0] = 3.79383e25;  // the noise stream's state: 64-bit words
  Write(run, "checkpoint.json", SealJson(kCheckpointFormat, kCheckpointVersion, payload));
  ExpectRefused("run --resume " + run, "noise: s[0] = 3.79383e+25: expected an unsigned");
  payload["noise"]["s"][0] = 1;
  payload["tasks_done"] = 99;  // an integer, but beyond the scene's 3 tasks
  Write(run, "checkpoint.json", SealJson(kCheckpointFormat, kCheckpointVersion, payload));
  ExpectRefused("run --resume " + run, "is malformed (its task count 99 does not fit");
}

TEST(HostileInput, ParseJsonAndUtf8ChecksAtTheirEdges) {
  EXPECT_EQ(IntegerIn(Json(7), "x", 0, 9), 7);
  for (const Json& bad :
       {Json(1e300), Json(7.5), Json("7"), Json(18446744073709551615ull), Json(-1), Json(10)})
    EXPECT_THROW(IntegerIn(bad, "x", 0, 9), std::invalid_argument) << bad;
  EXPECT_THROW(
      MatrixFromJson(Json::parse(R"({"rows": 4294967296, "cols": 4294967296, "data": []})"), "m"),
      std::invalid_argument);
  EXPECT_TRUE(IsValidUtf8("plain, \xC3\xA9, \xE2\x82\xAC, \xF0\x9F\x98\x80"));
  for (const char* bad : {"\xC0\xAF", "\xE0\x80\xAF", "\xED\xA0\x80", "\xF4\x90\x80\x80", "\xC3",
                          "\xE2\x82", "\xFF", "\x80"})
    EXPECT_FALSE(IsValidUtf8(bad)) << bad;
  EXPECT_EQ(ParseJson(Nested("[", "", "]", 64), "x").dump(), Nested("[", "", "]", 64));
  EXPECT_THROW(ParseJson(Nested("[", "", "]", 65), "x"), JsonStructureError);
  EXPECT_THROW(ParseJson("{\"a\": {\"b\": 1}, \"a\": 2}", "x"), JsonStructureError);
  EXPECT_NO_THROW(ParseJson("[{\"a\": 1}, {\"a\": 2}]", "x"));  // one key in two objects
  EXPECT_THROW(ParseJson("[1, 2", "x"), std::invalid_argument);
  JsonLimits small;
  small.max_bytes = 4;
  EXPECT_THROW(ParseJson("[1, 2]", "x", small), JsonStructureError);
}

}  // namespace
}  // namespace hostile_input_test
}  // namespace taskff
