#include "src/experiments/scene.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "src/experiments/scene_settings.h"
#include "src/io/files.h"
#include "src/plants/arm_plant.h"

namespace taskff {
namespace scene_test {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

// A file name of the running test's own: CTest runs the cases in parallel processes.
std::string OwnName(const std::string& suffix) {
  std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  return name + suffix;
}

std::string ErrorOf(const std::string& text) {
  const std::string path = Write(OwnName("_bad_scene.json"), text);
  try {
    LoadScene(path);
  } catch (const std::exception& e) {
    std::string msg = e.what();
    const std::string prefix = "scene '" + path + "': ";
    if (msg.rfind(prefix, 0) == 0) return msg.substr(prefix.size());
    return "(no file in message) " + msg;
  }
  return "(no error)";
}

TEST(Scene, EveryShippedSceneLoads) {
  for (const char* name : {"fig5", "illustrative", "fixed_interpolation", "sensitivity_wrong_model",
                           "single_task", "compare"}) {
    const Scene s = LoadScene(std::string(TASKFF_SOURCE_DIR) + "/scenes/" + name + ".json");
    EXPECT_EQ(s.name, name);
  }
}

// The options of the arm that a plant spec builds.
// The physical values the arm of a scene's plant section runs with.
ArmParameters ArmOf(const PlantSpec& spec) {
  const std::unique_ptr<Plant> plant = MakePlant(spec, 0);
  return dynamic_cast<const ArmPlant&>(*plant).physical();
}

TEST(Scene, TheDefaultModelIsThePlantsNominalArm) {
  // The real arm: friction, limits, a delay and springs 10 % off the file's; the model a
  // learner may use, by default: the file's arm without any of it, noise-free.
  const Scene s = LoadScene(Write("real.json", R"({
    "plant": {"stiffness": 180, "link_friction": 0.3, "rotor_friction": [1.0, 0.8],
              "torque_limit": 40, "delay": 0.0075, "stiffening": 1000, "noise": 1e-4,
              "payload": 0.2},
    "learner": {"name": "fixed_interpolation"}})"));
  const ArmParameters real = ArmOf(s.plant), model = ArmOf(s.model_spec());
  EXPECT_EQ(real[ArmValue::kStiffness], (std::vector<double>{180, 180}));
  EXPECT_EQ(real[ArmValue::kLinkFriction], (std::vector<double>{0.3, 0.3}));
  EXPECT_EQ(real[ArmValue::kTorqueLimit], (std::vector<double>{40, 40}));
  EXPECT_EQ(model[ArmValue::kStiffness], (std::vector<double>{200, 200}));
  EXPECT_EQ(model[ArmValue::kLinkFriction], (std::vector<double>{0, 0}));
  EXPECT_EQ(model[ArmValue::kRotorFriction], (std::vector<double>{0, 0}));
  EXPECT_EQ(model[ArmValue::kTorqueLimit], (std::vector<double>{INFINITY, INFINITY}));
  EXPECT_EQ(model[ArmValue::kStiffening], (std::vector<double>{0, 0}));
  EXPECT_EQ(model.at(ArmValue::kPayload), 0.2);  // the load stays: it is not the arm's
  EXPECT_EQ(s.model_spec().noise, 0.0);
  EXPECT_EQ(s.model_spec().json["nominal"], true);
  EXPECT_EQ(s.model_spec().json["delay"], 0.0);
}

TEST(Scene, DefaultsCommentsAndValues) {
  const Scene s = LoadScene(Write("good.json", R"(// a comment
  { "seed": 7, /* another */ "comment": "free text",
    "plant": {"type": "arm", "stiffness": [150, 250], "payload": 0.2, "noise": 1e-4},
    "model": {"stiffness": 180},
    "tasks": {"generator": "uniform", "count": 40},
    "learner": {"name": "adaptive_affine", "options": {"rho": 1e-6}},
    "heldout": {"count": 30, "seed": 5, "at": [10, 20]} })"));
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(ArmOf(s.plant)[ArmValue::kStiffness], (std::vector<double>{150, 250}));
  EXPECT_EQ(ArmOf(s.plant).at(ArmValue::kPayload), 0.2);
  EXPECT_EQ(ArmOf(s.model_spec())[ArmValue::kStiffness], (std::vector<double>{180, 180}));
  EXPECT_EQ(s.plant.noise, 1e-4);
  EXPECT_EQ(s.generator, TaskGenerator::kUniform);
  EXPECT_EQ(s.task_count, 40);
  EXPECT_EQ(s.learner.name, "adaptive_affine");
  EXPECT_EQ(s.heldout_at, (std::vector<int>{10, 20}));
  EXPECT_EQ(s.name, "good");  // from the file name
}

// What identifies an offline result's plant (a cache key's "model"): the plant section with
// its model file by content.
std::string PlantIdentity(const std::string& model_path) {
  return LoadScene(Write(OwnName("_identity.json"), "{}"), {"plant.model_path=" + model_path})
      .plant.json.dump();
}

TEST(Scene, ModelFilesOfAnotherArmNeverShareACacheEntryACopyDoes) {
  // One mass, one stiffness, one friction apart: another plant, another cache key. The same
  // file copied elsewhere: the same plant, the same key. (The key ignored the file: a run of
  // an edited arm read the stock arm's cached node optima.)
  const std::string stock = TASKFF_SOURCE_DIR "/models/flexible_arm.xml";
  const std::string xml = ReadTextFile(stock);
  const auto edited = [&](const std::string& from, const std::string& to) {
    std::string text = xml;
    text.replace(text.find(from), from.size(), to);
    return Write(OwnName("_" + std::to_string(std::hash<std::string>()(to)) + ".xml"), text);
  };
  const std::string identity = PlantIdentity(stock);
  EXPECT_EQ(PlantIdentity(Write(OwnName("_copy.xml"), xml)), identity);
  for (const std::string& other :
       {edited("mass=\"1\" diaginertia", "mass=\"1.01\" diaginertia"),
        edited("stiffness=\"200\"", "stiffness=\"201\""),
        edited("<joint name=\"q2\" type=\"hinge\" axis=\"0 0 1\"/>",
               "<joint name=\"q2\" type=\"hinge\" axis=\"0 0 1\" frictionloss=\"0.1\"/>")})
    EXPECT_NE(PlantIdentity(other), identity) << other;
  // And an option that changes Y is in it, at its default too.
  EXPECT_NE(LoadScene(Write(OwnName("_kp.json"), "{}"), {"plant.kp=90"}).plant.json.dump(),
            identity);
  EXPECT_NE(identity.find("\"kp\":100"), std::string::npos) << identity;
}

TEST(Scene, SetOverridesAField) {
  const std::string path = Write("set.json", R"({"learner": {"name": "zero"}})");
  const Scene s = LoadScene(path, {"tasks.count=12", "learner.name=adaptive_affine",
                                   "learner.options.rho=1e-7", "plant.stiffness=[100,120]"});
  EXPECT_EQ(s.task_count, 12);
  EXPECT_EQ(s.learner.name, "adaptive_affine");
  EXPECT_EQ(s.learner.options["rho"], 1e-7);
  EXPECT_EQ(ArmOf(s.plant)[ArmValue::kStiffness], (std::vector<double>{100, 120}));
  EXPECT_THROW(LoadScene(path, {"tasks.count"}), std::invalid_argument);
}

struct BadCase {
  const char* scene;
  const char* error;
};
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.scene; }

class SceneBad : public ::testing::TestWithParam<BadCase> {};

TEST_P(SceneBad, NamesTheFieldAndTheValue) {
  EXPECT_EQ(ErrorOf(GetParam().scene), GetParam().error);
}

INSTANTIATE_TEST_SUITE_P(
    Fields, SceneBad,
    ::testing::Values(
        BadCase{R"({"sede": 1})", "field 'sede' = 1: unknown field (did you mean 'seed'?)"},
        BadCase{R"({"seed": -1})",
                "field 'seed' = -1.0: must be an integer in [0, 9000000000000000]"},
        BadCase{R"({"seed": "one"})", "field 'seed' = \"one\": must be a number"},
        BadCase{R"({"plant": {"type": "crane"}})",
                "field 'plant.type' = \"crane\": must be arm or analytic"},
        BadCase{R"({"plant": {"stiffnes": 1}})",
                "field 'plant.stiffnes' = 1: unknown field (did you mean 'stiffness'?)"},
        BadCase{R"({"plant": {"stiffness": [1, 2, 3]}})",
                "field 'plant.stiffness' = [1,2,3]: needs one value for every joint or one per "
                "joint (the model's arm has 2 links)"},
        BadCase{R"({"plant": {"stiffness": -5}})",
                "field 'plant.stiffness' = -5: must be positive"},
        BadCase{R"({"plant": {"noise": -1}})", "field 'plant.noise' = -1.0: must be ≥ 0"},
        BadCase{R"({"plant": 3})", "field 'plant' = 3: must be an object"},
        BadCase{R"({"tasks": {"count": 0}})", "field 'tasks.count' = 0: must be ≥ 1"},
        BadCase{R"({"tasks": {"count": 2.5}})", "field 'tasks.count' = 2.5: must be an integer"},
        BadCase{R"({"tasks": {"generator": "random"}})",
                "field 'tasks.generator' = \"random\": must be chained, uniform or list"},
        BadCase{R"({"tasks": {"generator": "list"}})",
                "field 'tasks.list' = null: is required by the list generator"},
        BadCase{
            R"({"tasks": {"generator": "list", "list": [[1, 2, 3]]}})",
            "field 'tasks.list[0]': task parameter p3 (shoulder increment) = 3 is outside the task "
            "box [-1.5707963267948966, 1.5707963267948966]"},
        BadCase{R"({"learner": {"options": {}}})", "field 'learner.name' = null: is required"},
        BadCase{R"({"learner": {"name": "zero", "option": {}}})",
                "field 'learner.option' = {}: unknown field (did you mean 'options'?)"},
        BadCase{R"({"heldout": {"count": 0}})", "field 'heldout.count' = 0: must be ≥ 1"},
        BadCase{R"({"heldout": {"at": [600]}})",
                "field 'heldout.at' = [600]: every entry must be ≤ tasks.count = 500"},
        BadCase{R"({"output": {"plot": true}})",
                "field 'output.plot' = true: unknown field (did you mean 'plots'?)"},
        BadCase{R"({"compare": {"seeds": [1.5]}})",
                "field 'compare.seeds' = [1.5]: every entry must be an integer in [0, "
                "9000000000000000]"},
        BadCase{R"({"compare": {"learners": [{"label": "x"}]}})",
                "field 'compare.learners[0].name' = null: is required"},
        BadCase{R"({"compare": {"learners": [{"from": "scene"}]}})",
                "field 'compare.learners[0].from' = \"scene\": must be learner (the scene's "
                "learner)"},
        BadCase{R"({"compare": {"learners": [{"from": "learner", "name": "zero"}]}})",
                "field 'compare.learners[0].name' = \"zero\": must not be given with from (the "
                "scene's learner names it)"},
        BadCase{R"({"compare": {"learners": [{"from": "learner", "option": {}}]}})",
                "field 'compare.learners[0].option' = {}: unknown field (did you mean "
                "'options'?)"}),
    // Stable names (the default would print the struct's pointers).
    [](const ::testing::TestParamInfo<BadCase>& param) {
      return "case" + std::to_string(param.index);
    });

std::string ErrorWith(const std::string& text, const std::vector<std::string>& settings) {
  try {
    LoadScene(Write(OwnName("_scene.json"), text), settings);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

const char* const kFaultLike = R"({"tasks": {"count": 500}, "heldout": {"count": 5,
  "at": [0, 100, 200, 300, 400]}, "compare": {"table_at": [100, 400]},
  "events": [{"at": 150, "set": {"plant.payload": 0.1}},
             {"at": 300, "set": {"plant.stiffness": [160, 200]}}]})";

TEST(ShortenedRun, KeepsTheReachableCheckpointsAndEventsWithANotice) {
  const Scene s = LoadScene(Write(OwnName(".json"), kFaultLike), {"tasks.count=200"});
  EXPECT_EQ(s.heldout_at, (std::vector<int>{0, 100, 200}));
  EXPECT_EQ(s.HeldoutCheckpoints(), (std::vector<int>{0, 100, 200}));
  EXPECT_EQ(s.compare_table_at, (std::vector<int>{100}));
  ASSERT_EQ(s.events.size(), 1u);
  EXPECT_EQ(s.events[0].at, 150);
  ASSERT_EQ(s.notices.size(), 3u);
  EXPECT_EQ(s.notices[0], "heldout.at 300, 400 dropped: beyond tasks.count = 200 (set)");
  EXPECT_EQ(s.notices[1], "compare.table_at 400 dropped: beyond tasks.count = 200 (set)");
  EXPECT_EQ(s.notices[2], "events at 300 dropped: beyond tasks.count = 200 (set)");
  // The trimmed scene is what the run echoes (and a resume parses again).
  EXPECT_EQ(s.json["heldout"]["at"], Json::parse("[0, 100, 200]"));
}

// A comparison's entry "from": "learner" is the scene's learner with its options patched.
TEST(Scene, ACompareEntryFromTheLearnerPatchesItsOptions) {
  const char* const text = R"({"learner": {"name": "identified_model", "options": {
      "rho": 5e-9, "refine": "ilc", "residual": {"nodes": [3, 3, 5], "update": "lms"}}},
    "compare": {"learners": [{"from": "learner"},
                             {"from": "learner", "label": "rls", "model": "plant",
                              "options": {"residual": {"update": "rls"}, "refine": null}}]}})";
  const Scene s = LoadScene(Write(OwnName(".json"), text), {"learner.options.rho=1e-8"});
  ASSERT_EQ(s.compare_learners.size(), 2u);
  const LearnerSpec& same = s.compare_learners[0];
  EXPECT_EQ(same.label, "identified_model");
  EXPECT_EQ(same.name, "identified_model");
  EXPECT_EQ(same.options, s.learner.options);  // a setting of the learner reaches it too
  EXPECT_EQ(same.options["rho"], 1e-8);
  EXPECT_FALSE(same.true_model);
  const LearnerSpec& rls = s.compare_learners[1];
  EXPECT_EQ(rls.label, "rls");
  EXPECT_TRUE(rls.true_model);
  EXPECT_EQ(rls.options, Json::parse(R"({"rho": 1e-8,
      "residual": {"nodes": [3, 3, 5], "update": "rls"}})"));
  // Two entries of one label are refused, as for learner objects.
  EXPECT_NE(ErrorOf(R"({"compare": {"learners": [{"from": "learner"}, {"name": "zero"}]}})")
                .find("labels must differ"),
            std::string::npos);
}

// A held-out setting that drops a column of the comparison's table says what to set.
TEST(Scene, ATableColumnThatIsNoCheckpointNamesTheCheckpointsThereAre) {
  const std::string e = ErrorWith(kFaultLike, {"heldout.at=[0,250]"});
  EXPECT_NE(e.find("'compare.table_at' = [100,400]: every entry must be a held-out checkpoint "
                   "(heldout.at or tasks.count): 100 is not (heldout.at = [0,250], tasks.count = "
                   "500); a setting of heldout.at needs one of compare.table_at from its entries"),
            std::string::npos)
      << e;
}

TEST(ShortenedRun, TheShippedFig5SceneAt200TasksChecksAt0_50_100_200) {
  const Scene s = LoadScene(TASKFF_SOURCE_DIR "/scenes/fig5.json", {"tasks.count=200"});
  EXPECT_EQ(s.HeldoutCheckpoints(), (std::vector<int>{0, 50, 100, 200}));
  // The last task is added when it is not a listed checkpoint.
  const Scene t = LoadScene(TASKFF_SOURCE_DIR "/scenes/fig5.json", {"tasks.count=120"});
  EXPECT_EQ(t.HeldoutCheckpoints(), (std::vector<int>{0, 50, 100, 120}));
}

TEST(ShortenedRun, TheFilesOwnMistakesAndTheUsersOwnListsAreStillRefused) {
  // The file lists a checkpoint beyond its own count: refused, shortened or not.
  const char* const bad = R"({"tasks": {"count": 100}, "heldout": {"at": [50, 200]}})";
  EXPECT_NE(ErrorOf(bad).find("'heldout.at' = [50,200]: every entry must be ≤ tasks.count = 100"),
            std::string::npos);
  EXPECT_NE(ErrorWith(bad, {"tasks.count=40"}).find("'heldout.at' = [200]"), std::string::npos)
      << ErrorWith(bad, {"tasks.count=40"});
  // A list the user sets with the count is checked as given.
  EXPECT_NE(ErrorWith(kFaultLike, {"tasks.count=200", "heldout.at=[0,300]"})
                .find("'heldout.at' = [0,300]: every entry must be ≤ tasks.count = 200"),
            std::string::npos);
  EXPECT_NE(ErrorWith(kFaultLike, {"tasks.count=200",
                                   "events=[{\"at\": 300, \"set\": "
                                   "{\"plant.payload\": 0.1}}]"})
                .find("'events[0].at' = 300: must be ≤ tasks.count = 200"),
            std::string::npos);
  // No setting of the count, no trimming: the scene as written.
  Json j = Json::parse(kFaultLike);
  EXPECT_TRUE(
      ShortenToTaskCount(&j, TaskCountOf(Json::parse(kFaultLike)), {"heldout.count=3"}).empty());
  EXPECT_EQ(j, Json::parse(kFaultLike));
  // A longer run than the file's keeps everything.
  EXPECT_TRUE(LoadScene(Write(OwnName(".json"), kFaultLike), {"tasks.count=900"}).notices.empty());
}

TEST(Scene, MalformedJsonAndMissingFile) {
  EXPECT_NE(ErrorOf("{\"seed\": 1,").find("is not valid JSON"), std::string::npos);
  // Found by fuzz_scene: a number beyond double range is a JSON error too, not a crash.
  EXPECT_NE(ErrorOf("{\"seed\": 1e777}").find("is not valid JSON"), std::string::npos);
  EXPECT_THROW(LoadScene("/nonexistent/scene.json"), std::runtime_error);
}

}  // namespace
}  // namespace scene_test
}  // namespace taskff
