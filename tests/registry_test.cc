// The registries are the only place that knows learners and plants: a learner and a
// plant defined and registered in this file, and nowhere else, run a scene end to end,
// are checked like the shipped ones, are restored from their saved state, and take part
// in a comparison.
#include "learners/registry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "src/experiments/experiment.h"
#include "src/plants/plant_registry.h"
#include "test_util.h"

namespace taskff {
namespace registry_test {
namespace {

// Y = p1 − U on p1 ∈ [0, 1]: scalar U and Y.
class ToyPlant final : public Plant {
 public:
  ToyPlant() : box_(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1), {"p1"}) {}
  static std::unique_ptr<Plant> FromOptions(OptionReader* /*reader*/, const Json& /*object*/) {
    return std::make_unique<ToyPlant>();
  }
  std::string name() const override { return "toy_linear"; }
  int nu() const override { return 1; }
  int ny() const override { return 1; }
  const TaskBox& task_box() const override { return box_; }
  std::unique_ptr<Plant> Clone() const override { return std::make_unique<ToyPlant>(*this); }

 private:
  void Simulate(const Eigen::Ref<const Eigen::VectorXd>& p,
                const Eigen::Ref<const Eigen::VectorXd>& u, Trajectory* /*record*/,
                TaskResult* result) override {
    result->y[0] = p[0] - u[0];
  }
  TaskBox box_;
};

// U = c (option "u"), whatever the task; Observe counts the tasks it saw (its state).
class ConstantLearner final : public LearnerBase<ConstantLearner> {
 public:
  static constexpr char kName[] = "toy_constant";
  ConstantLearner(const Json& options, const LearnerContext& context)
      : LearnerBase(context, Read(options)), c_(this->options().at("u").get<double>()) {}
  int seen() const { return seen_; }

 protected:
  void DoPredict(const Eigen::Ref<const Eigen::VectorXd>& /*p*/,
                 Eigen::Ref<Eigen::VectorXd> u) const override {
    u.setConstant(c_);
  }
  Outcome DoObserve(const TaskRecord& /*task*/) override {
    ++seen_;
    return Outcome::kUpdated;
  }
  Json DoSaveState() const override { return Json{{"seen", seen_}}; }
  void DoLoadState(const Json& state) override { seen_ = state.at("seen").get<int>(); }

 private:
  static Json Read(const Json& options) {
    OptionReader r(options, LearnerWho(kName));
    r.Number("u", 0.0);
    r.Integer("seed", 0, 0);  // seeded: the experiment fills it in
    return r.Finish();
  }
  double c_ = 0;
  int seen_ = 0;
};

// The one line each.
const bool kPlantRegistered = RegisterPlant("toy_linear", {&ToyPlant::FromOptions, {}});
const bool kLearnerRegistered = RegisterLearner(
    "toy_constant",
    {[](const Json& o, const LearnerContext& c) { return std::make_unique<ConstantLearner>(o, c); },
     nullptr,
     {LearnerTraits::Model::kNone, /*seeded=*/true, /*offline_work=*/false}});

std::string Dir(const std::string& name) {
  return testing_util::FreshTempDir("taskff_registry_" + name);
}

Json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return Json::parse(in);
}

const char* const kScene = R"({"name": "toy", "seed": 3,
  "plant": {"type": "toy_linear"},
  "tasks": {"generator": "uniform", "count": 30},
  "learner": {"name": "toy_constant", "options": {"u": 0.25}},
  "heldout": {"count": 40, "at": [0, 10]},
  "output": {"plots": false, "checkpoint_every": 10}})";

// FindPlant's pointers stay valid while plants are registered, from other threads too
// (the registry was a vector: an entry added could move every other one).
TEST(Registry, APlantFoundStaysValidWhilePlantsAreRegistered) {
  const PlantRegistration* arm = FindPlant("arm");
  ASSERT_NE(arm, nullptr);
  const auto file_options = arm->file_options;
  std::thread writer([] {
    for (int i = 0; i < 200; ++i)
      RegisterPlant("toy_copy_" + std::to_string(i), {&ToyPlant::FromOptions, {}});
  });
  for (int i = 0; i < 2000; ++i) ASSERT_NE(FindPlant("analytic"), nullptr);
  writer.join();
  EXPECT_EQ(arm->file_options, file_options);  // read through the old pointer
  EXPECT_EQ(FindPlant("arm"), arm);
  EXPECT_NE(FindPlant("toy_copy_199"), nullptr);
}

TEST(Registry, RegisteredLearnerAndPlantRunASceneEndToEnd) {
  ASSERT_TRUE(kPlantRegistered && kLearnerRegistered);
  const Scene scene = ParseScene(Json::parse(kScene), "toy.json");
  RunOptions o;
  o.out_dir = Dir("run");
  o.threads = 2;
  o.progress = false;
  const RunResult r = RunScene(scene, o);

  // The known answer: U = 0.25 on Y = p1 − U over the scene's held-out tasks.
  const std::unique_ptr<Plant> plant = MakePlant(scene.plant, 0);
  double y0 = 0, y = 0;
  for (const Eigen::VectorXd& p : HeldoutTasks(scene, plant->task_box())) {
    y0 += std::abs(p[0]);
    y += std::abs(p[0] - 0.25);
  }
  ASSERT_EQ(r.checkpoints.size(), 3u);  // 0, 10 and 30
  for (const Checkpoint& cp : r.checkpoints) EXPECT_NEAR(cp.reduction, y0 / y, 1e-12 * y0 / y);
  const Json summary = ReadJson(o.out_dir + "/summary.json");
  EXPECT_EQ(summary["learner"], "toy_constant");
  EXPECT_EQ(summary["online"]["outcomes"]["updated"], 30);
  for (double n : r.online_norm_y) EXPECT_LT(n, 1.0);  // |p1 − 0.25| ≤ 0.75

  // The saved state comes back through the registry, with the seed the experiment derived.
  const SavedLearner saved = LoadSavedLearner(o.out_dir + "/learner_state.json", "");
  EXPECT_EQ(saved.learner->name(), "toy_constant");
  EXPECT_TRUE(saved.learner->options().contains("seed"));
  EXPECT_EQ(dynamic_cast<const ConstantLearner&>(*saved.learner).seen(), 30);
  EXPECT_EQ(saved.plant->name(), "toy_linear");
}

TEST(Registry, RegisteredLearnerOptionsAreCheckedLikeTheShippedOnes) {
  Json j = Json::parse(kScene);
  j["learner"]["options"]["gain"] = 2;
  const Scene scene = ParseScene(j, "toy.json");
  RunOptions o;
  o.out_dir = Dir("bad");
  const std::string error = testing_util::ErrorOf([&] { RunScene(scene, o); });
  EXPECT_NE(error.find("field 'learner'"), std::string::npos) << error;
  EXPECT_NE(error.find("gain"), std::string::npos) << error;
  EXPECT_FALSE(std::filesystem::exists(o.out_dir + "/curve.csv"));
  // The plant's type list in messages comes from the registry too.
  j = Json::parse(kScene);
  j["plant"]["type"] = "crane";
  const std::string plant_error = testing_util::ErrorOf([&] { ParseScene(j, "toy.json"); });
  EXPECT_NE(plant_error.find("must be arm, analytic or toy_linear"), std::string::npos)
      << plant_error;
  EXPECT_THROW(RegisterLearner("toy_constant", {}), std::logic_error);
}

TEST(Registry, RegisteredLearnerTakesPartInAComparison) {
  Json j = Json::parse(kScene);
  j["compare"] = {{"learners",
                   {{{"label", "none"}, {"name", "zero"}},
                    {{"label", "quarter"}, {"name", "toy_constant"}, {"options", {{"u", 0.25}}}}}},
                  {"seeds", {1, 2}}};
  const Scene scene = ParseScene(j, "toy.json");
  const std::string dir = Dir("compare");
  const Json table = RunComparison(scene, dir, 2, "");
  ASSERT_EQ(table.size(), 2u);
  EXPECT_DOUBLE_EQ(table[0]["reduction_median"].get<double>(), 1.0);  // U = 0
  EXPECT_GT(table[1]["reduction_median"].get<double>(), 1.0);  // U = 0.25 helps on p1 ∈ [0, 1]
  EXPECT_TRUE(std::filesystem::exists(dir + "/cells/quarter_seed=2/summary.json"));
}

}  // namespace
}  // namespace registry_test
}  // namespace taskff
