// What a learner spends (SPEC §9): every plant run counted by purpose. Toy learners that
// probe, registered in this file only: a learner that probes k times a task gives exactly
// k probes a task in every file; probes outside Explore and a refinement over its budget
// are refused; the refinement of the analytic plant against its closed form; a cached
// offline result reports the runs of the computation that made it.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "learners/best_fit.h"
#include "learners/ceiling.h"
#include "learners/fixed_interpolation.h"
#include "learners/probed_gauss_newton.h"
#include "learners/registry.h"
#include "src/experiments/experiment.h"
#include "src/experiments/learning_probes.h"
#include "src/io/files.h"
#include "src/io/text.h"
#include "src/plants/analytic_plant.h"
#include "src/plants/task_plan.h"
#include "test_util.h"

namespace taskff {
namespace plant_runs_test {
namespace {

using testing_util::ErrorOf;

// U = 0; after every task, option "k" probes at U = 0.1 i (i = 1 … k), half of them as one
// batch. With "leak": keeps the probes and runs one in Predict (a learner that misbehaves).
class ProbingToy final : public LearnerBase<ProbingToy> {
 public:
  static constexpr char kName[] = "toy_probing";
  ProbingToy(const Json& options, const LearnerContext& context)
      : LearnerBase(context, Read(options)) {
    k_ = this->options().at("k").get<int>();
    leak_ = this->options().at("leak").get<bool>();
  }

 protected:
  void DoPredict(const Eigen::Ref<const Eigen::VectorXd>& p,
                 Eigen::Ref<Eigen::VectorXd> u) const override {
    u.setZero();
    if (leak_ && kept_ != nullptr) kept_->Run(p, u, "leak");
  }
  void DoExplore(const TaskRecord& task, Probes* probes) override {
    kept_ = probes;
    const int batch = k_ / 2;
    Eigen::MatrixXd tasks = task.p.replicate(1, batch), inputs(nu(), batch);
    for (int i = 0; i < batch; ++i) inputs.col(i).setConstant(0.1 * (i + 1));
    probes->RunMany(tasks, inputs, "batch");
    for (int i = batch; i < k_; ++i)
      probes->Run(task.p, Eigen::VectorXd::Constant(nu(), 0.1 * (i + 1)), "single");
  }

 private:
  static Json Read(const Json& options) {
    OptionReader r(options, LearnerWho(kName));
    r.Integer("k", 1, 0, 100);
    r.Bool("leak", false);
    return r.Finish();
  }
  int k_ = 1;
  bool leak_ = false;
  Probes* kept_ = nullptr;
};

// Predict as ProbingToy's; Refine applies U = 0 `over` more times than its budget allows.
class OverspendingToy final : public LearnerBase<OverspendingToy> {
 public:
  static constexpr char kName[] = "toy_overspending";
  OverspendingToy(const Json& options, const LearnerContext& context)
      : LearnerBase(context, OptionReader(options, LearnerWho(kName)).Finish()) {}

 protected:
  void DoPredict(const Eigen::Ref<const Eigen::VectorXd>&,
                 Eigen::Ref<Eigen::VectorXd> u) const override {
    u.setZero();
  }
  void DoRefine(const TaskRecord& first, Refinement* refinement) const override {
    for (int i = 0; i < 10; ++i) refinement->Apply(first.u);
  }
};

// U = 0, after running its offline model "k" times when built (at U = 0.1 i).
class ModelledToy final : public LearnerBase<ModelledToy> {
 public:
  static constexpr char kName[] = "toy_modelled";
  ModelledToy(const Json& options, const LearnerContext& context)
      : LearnerBase(context, Read(options)) {
    if (!context.model) return;  // options checked without a model
    std::unique_ptr<Plant> model = context.model->Clone();
    for (int i = 1; i <= this->options().at("k").get<int>(); ++i)
      model->Run((model->task_box().lower() + model->task_box().upper()) / 2,
                 Eigen::VectorXd::Constant(nu(), 0.1 * i));
  }

 protected:
  void DoPredict(const Eigen::Ref<const Eigen::VectorXd>&,
                 Eigen::Ref<Eigen::VectorXd> u) const override {
    u.setZero();
  }

 private:
  static Json Read(const Json& options) {
    OptionReader r(options, LearnerWho(kName));
    r.Integer("k", 1, 0, 100);
    return r.Finish();
  }
};

template <class L>
LearnerRegistration Toy(LearnerTraits::Model model = LearnerTraits::Model::kNone) {
  return {[](const Json& o, const LearnerContext& c) { return std::make_unique<L>(o, c); },
          nullptr,
          {model, false, false}};
}
const bool kRegistered =
    RegisterLearner("toy_probing", Toy<ProbingToy>()) &&
    RegisterLearner("toy_overspending", Toy<OverspendingToy>()) &&
    RegisterLearner("toy_modelled", Toy<ModelledToy>(LearnerTraits::Model::kScene));

std::string Dir(const std::string& name) {
  return testing_util::FreshTempDir("taskff_plant_runs_" + name);
}

RunOptions Options(const std::string& name) {
  RunOptions o;
  o.out_dir = Dir(name);
  o.threads = 2;
  o.progress = false;
  o.plots = false;
  return o;
}

Scene AnalyticScene(const Json& learner, int tasks, const std::string& heldout) {
  Json j{{"name", "runs"},
         {"seed", 4},
         {"plant", {{"type", "analytic"}, {"noise", 1e-3}}},
         {"tasks", {{"generator", "chained"}, {"count", tasks}}},
         {"learner", learner},
         {"heldout", Json::parse(heldout)},
         {"output", {{"checkpoint_every", 5}}}};
  return ParseScene(j, "runs.json");
}

std::vector<std::vector<std::string>> CsvRows(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  for (const std::string& line : SplitAt(ReadTextFile(path), '\n'))
    if (!line.empty()) rows.push_back(SplitAt(line, ','));
  return rows;
}

TEST(PlantRuns, KProbesATaskAreKProbesATaskInEveryFile) {
  ASSERT_TRUE(kRegistered);
  const Scene scene = AnalyticScene({{"name", "toy_probing"}, {"options", {{"k", 5}}}}, 12,
                                    R"({"count": 7, "at": [0, 4, 8]})");
  const RunOptions o = Options("k5");
  const RunResult r = RunScene(scene, o);
  const Json summary = Json::parse(ReadTextFile(o.out_dir + "/summary.json"));
  EXPECT_EQ(
      summary["plant_runs"],
      Json::parse(
          R"({"online": 12, "probe": 60, "offline": 0, "model": 0, "heldout": 35})"));  // 7 tasks
  // at U = 0 and at the checkpoints 0, 4, 8 and 12
  for (const Json& cp : summary["heldout"]["checkpoints"]) {
    const int t = cp["tasks"];
    EXPECT_EQ(cp["plant_runs"],
              Json({{"online", t}, {"probe", 5 * t}, {"offline", 0}, {"model", 0}}));
  }
  ASSERT_EQ(r.checkpoints.back().runs.total(), 72);
  // probes.csv: a row per probe, task by task, i = 1 … 5, the batch first.
  const auto rows = CsvRows(o.out_dir + "/probes.csv");
  ASSERT_EQ(rows.size(), 61u);
  EXPECT_EQ(rows[0], SplitAt("k,i,purpose,p1,p2,norm_y,norm_u", ','));
  for (int k = 1; k <= 12; ++k) {
    for (int i = 1; i <= 5; ++i) {
      const auto& row = rows[static_cast<std::size_t>(5 * (k - 1) + i)];
      EXPECT_EQ(row[0], std::to_string(k));
      EXPECT_EQ(row[1], std::to_string(i));
      EXPECT_EQ(row[2], i <= 2 ? "batch" : "single");
      EXPECT_EQ(row[6], FormatDouble(0.1 * i));  // ‖U‖ of the scalar probe input
    }
  }
  // heldout_curve.csv carries the learning runs of each checkpoint.
  const auto curve = CsvRows(o.out_dir + "/heldout_curve.csv");
  EXPECT_EQ(curve[0].back(), "learning_runs");
  EXPECT_EQ(curve.back().back(), "72");
}

TEST(PlantRuns, RunsOfAModelApartFromThePlantAreComputeNotLearningRuns) {
  // The scene's model (by default the plant's nominal) is not the plant: its runs are
  // counted as `model`, never in the learning runs; with "model": "plant" they are the
  // plant's own offline runs.
  ASSERT_TRUE(kRegistered);
  for (const bool plant_itself : {false, true}) {
    Json learner{{"name", "toy_modelled"}, {"options", {{"k", 7}}}};
    if (plant_itself) learner["model"] = "plant";
    const Scene scene = AnalyticScene(learner, 6, R"({"count": 3, "at": [3]})");
    const RunOptions o = Options(plant_itself ? "modelled_plant" : "modelled");
    const RunResult r = RunScene(scene, o);
    const Json summary = Json::parse(ReadTextFile(o.out_dir + "/summary.json"));
    Json expected =
        plant_itself ? R"({"online": 6, "probe": 0, "offline": 7, "model": 0, "heldout": 9})"_json
                     : R"({"online": 6, "probe": 0, "offline": 0, "model": 7, "heldout": 9})"_json;
    if (!plant_itself) expected["model_per_plant_run"] = 7.0 / 15.0;  // of the 6 + 9 runs
    EXPECT_EQ(summary["plant_runs"], expected);
    EXPECT_EQ(r.checkpoints.back().runs.total(), plant_itself ? 13 : 6);
    const Json timing = Json::parse(ReadTextFile(o.out_dir + "/timing.json"));
    EXPECT_GT(timing["model_runs_s"].get<double>(), 0.0) << timing;  // the 7 runs took time
  }
}

TEST(PlantRuns, ABatchOfProbesIsTheSameRunsAsOneByOneOnAnyNumberOfThreads) {
  // The noise stream is drawn in order whatever the threads did.
  AnalyticPlant a, b;
  a.SetMeasurementNoise(0.01, 5);
  b.SetMeasurementNoise(0.01, 5);
  LearningProbes probes(2);
  probes.Begin(&a, 1);
  Eigen::MatrixXd p(2, 7), u(1, 7);
  for (int i = 0; i < 7; ++i) {
    p.col(i) << 0.1 * i, 0.5;
    u(0, i) = i - 3.0;
  }
  const std::vector<TaskResult> batch = probes.RunMany(p, u, "x");
  probes.End();
  for (int i = 0; i < 7; ++i) EXPECT_EQ(batch[i].y, b.Run(p.col(i), u.col(i)).y) << i;
  EXPECT_EQ(probes.runs(), 7);
  EXPECT_NE(ErrorOf([&] { probes.Run(p.col(0), u.col(0), "x"); }).find("outside Explore"),
            std::string::npos);
  probes.Begin(&a, 2);
  EXPECT_EQ(ErrorOf([&] { probes.Run(p.col(0), u.col(0), "no spaces"); }),
            "probe purpose \"no spaces\": must be 1 to 40 letters, digits or _");
}

TEST(PlantRuns, TheHeldoutEvaluationRefusesAProbe) {
  const Scene scene =
      AnalyticScene({{"name", "toy_probing"}, {"options", {{"k", 1}, {"leak", true}}}}, 6,
                    R"({"count": 5, "at": [3]})");
  const std::string error = ErrorOf([&] { RunScene(scene, Options("leak")); });
  EXPECT_NE(error.find("a learner ran a probe outside Explore"), std::string::npos) << error;
}

TEST(PlantRuns, ARefinementOverItsBudgetIsRefused) {
  const Scene scene =
      AnalyticScene({{"name", "toy_overspending"}}, 4, R"({"count": 5, "at": [0], "refine": 3})");
  const std::string error = ErrorOf([&] { RunScene(scene, Options("overspending")); });
  EXPECT_NE(error.find("more than its budget of 2 runs after run 1"), std::string::npos) << error;
}

// The analytic plant of SPEC §2, written here on its own.
double AnalyticY(const Eigen::VectorXd& p, double u) {
  const double pi = 3.14159265358979323846;
  return 0.5 * std::exp(p[0]) + std::cos(pi * p[0]) * std::sin(pi * p[1]) -
         (1 - 0.5 * std::cos(pi * p[1])) * u;
}

// probed_gauss_newton refines a held-out task by damped Gauss–Newton steps with the nearest
// task's slope, updated by Broyden's rule: on this scalar plant, linear in U, the secant
// after run 2 is the exact slope G(p) = −(1 − 0.5 cos πp₂), so run 3 is the exact damped step
// from the better of runs 1 and 2. Recomputed here from the learner's state and the plant's
// formula, against heldout.csv and R_j of summary.json.
TEST(PlantRuns, RefinementOfTheAnalyticPlantFollowsItsClosedForm) {
  const double rho = 4e-4, mu_r = 1e-3;
  Json learner{
      {"name", "probed_gauss_newton"},
      {"options",
       {{"nodes", {6, 6}}, {"width", 0.3}, {"rho", rho}, {"mu", 1e-4}, {"refine_mu", mu_r}}}};
  Scene scene = AnalyticScene(learner, 25, R"({"count": 30, "at": [0, 10], "refine": 3})");
  scene.plant.noise = 0;  // the held-out set is noise-free anyway; learn without it too
  scene.plant.json["noise"] = 0;
  scene.plant.options["noise"] = 0;
  const RunOptions o = Options("refine");
  const RunResult r = RunScene(scene, o);
  const Json state = OpenSealedJson(ReadTextFile(o.out_dir + "/learner_state.json"),
                                    kLearnerStateFormat, kLearnerStateVersion, "state")
                         .at("learner")
                         .at("state");
  const Eigen::MatrixXd k = MatrixFromJson(state.at("K"), "K", 1, 36);
  const Eigen::MatrixXd seen = MatrixFromJson(state.at("p"), "p", 2, -1);
  const Eigen::MatrixXd jac = MatrixFromJson(state.at("jacobians"), "J", 1, seen.cols());
  const RbfNetwork net(TaskBox(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), {"p1", "p2"}), {6, 6},
                       0.3);
  const auto rows = CsvRows(o.out_dir + "/heldout.csv");  // i, p1, p2, y0, k0, k10, k25, r2, r3
  ASSERT_EQ(rows[0].back(), "norm_y_refined3");
  double sum0 = 0, sum[3] = {0, 0, 0};
  auto cost = [&](double y, double u) { return y * y + rho * u * u; };
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const Eigen::Vector2d p(std::stod(rows[i][1]), std::stod(rows[i][2]));
    Eigen::Index nearest = 0;
    (seen.colwise() - p).colwise().squaredNorm().minCoeff(&nearest);
    double g = jac(0, nearest);
    const double u1 = (k * net.Regressor(p))(0), y1 = AnalyticY(p, u1);
    const double u2 = u1 - (g * y1 + rho * u1) / (g * g + rho + mu_r), y2 = AnalyticY(p, u2);
    g = (y2 - y1) / (u2 - u1);  // Broyden in one dimension: the secant
    const bool second = cost(y2, u2) < cost(y1, u1);
    const double ub = second ? u2 : u1, yb = second ? y2 : y1;
    const double u3 = ub - (g * yb + rho * ub) / (g * g + rho + mu_r), y3 = AnalyticY(p, u3);
    EXPECT_NEAR(std::stod(rows[i][7]), std::abs(y2), 1e-9 * (1 + std::abs(y2))) << i;
    EXPECT_NEAR(std::stod(rows[i][8]), std::abs(y3), 1e-9 * (1 + std::abs(y3))) << i;
    sum0 += std::stod(rows[i][3]);
    sum[0] += std::abs(y1), sum[1] += std::abs(y2), sum[2] += std::abs(y3);
  }
  const std::vector<double>& by_runs = r.checkpoints.back().refinement;
  ASSERT_EQ(by_runs.size(), 3u);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(by_runs[j], sum0 / sum[j], 1e-9 * by_runs[j]) << j;
  EXPECT_GT(by_runs[2], by_runs[0]);  // the refinement helps
  const Json summary = Json::parse(ReadTextFile(o.out_dir + "/summary.json"));
  EXPECT_EQ(summary["heldout"]["refinement"]["3"], by_runs[2]);
  // Held-out runs: U = 0 and the checkpoints 0, 10 and 25, 30 each, and 2 refinement runs a
  // task (every step lowers the cost of a task linear in U: none stops early).
  EXPECT_EQ(summary["plant_runs"]["heldout"], 4 * 30 + 2 * 30);
  EXPECT_EQ(summary["plant_runs"]["probe"], 25);  // NU = 1 probe a task
}

// A plant counted by hand, to check the counting model against.
LearnerContext CountedContext(const Plant& plant, const std::string& cache) {
  LearnerContext c = LearnerContext::ForPlant(plant);
  c.SetModel(plant, "analytic test model");
  c.cache = OfflineCache(cache);
  c.threads = 2;
  return c;
}

// The counting model counts every run on every clone and thread (the truth); a second
// learner reading the first one's cache is credited the runs that made it.
template <class L>
void CachedRunsAreTheRunsThatMadeThem(const Json& options, const std::string& name,
                                      const std::function<void(const L&)>& use = nullptr) {
  const AnalyticPlant plant;
  const std::string cache = Dir("cache_" + name);
  const LearnerContext fresh = CountedContext(plant, cache);
  const L first(options, fresh);
  if (use) use(first);
  const long made = first.OfflineRuns();
  EXPECT_GT(made, 0) << name;
  const LearnerContext again = CountedContext(plant, cache);
  const L second(options, again);
  if (use) use(second);
  EXPECT_EQ(second.OfflineRuns(), made) << name << ": a cached result reports what it cost";
  EXPECT_GT(std::distance(std::filesystem::directory_iterator(cache),
                          std::filesystem::directory_iterator()),
            0);
}

TEST(PlantRuns, ACachedOfflineResultReportsTheRunsOfTheComputationThatMadeIt) {
  CachedRunsAreTheRunsThatMadeThem<BestFit>(
      {{"nodes", {3, 3}}, {"width", 0.5}, {"training", 12}, {"max_iterations", 3}}, "best_fit");
  CachedRunsAreTheRunsThatMadeThem<FixedInterpolation>(
      {{"nodes", {3, 3}}, {"width", 0.5}, {"max_iterations", 4}}, "fixed_interpolation");
  CachedRunsAreTheRunsThatMadeThem<Ceiling>(
      {{"rho", 1e-3}, {"max_iterations", 4}}, "ceiling",
      [](const Ceiling& c) { c.Optimum(Eigen::Vector2d(0.3, 0.8)); });
}

TEST(PlantRuns, TheBestFitReportCarriesItsRuns) {
  const AnalyticPlant plant;
  const LearnerContext c = CountedContext(plant, "");
  const BestFit fit({{"nodes", {3, 3}}, {"width", 0.5}, {"training", 12}, {"max_iterations", 3}},
                    c);
  EXPECT_EQ(fit.report().runs, fit.OfflineRuns());
  EXPECT_EQ(fit.Report()["runs"], fit.OfflineRuns());
}

TEST(PlantRuns, ACountingPlantCountsEveryCloneOnEveryThread) {
  const auto counter = std::make_shared<RunCounter>();
  const CountingPlant plant(std::make_unique<AnalyticPlant>(), counter);
  ForEachTaskParallel(plant, 40, 2, "", [](Plant* clone, int i) {
    clone->Run(Eigen::Vector2d(0.01 * i, 0.5), Eigen::VectorXd::Zero(1));
  });
  EXPECT_EQ(counter->value(), 40);
  EXPECT_NE(ErrorOf([&] {
              plant.Clone()->Run(Eigen::Vector2d(2, 0.5), Eigen::VectorXd::Zero(1));
            }).find("outside the task box"),
            std::string::npos);
  EXPECT_EQ(counter->value(), 40);  // a run refused is not a run
}

}  // namespace
}  // namespace plant_runs_test
}  // namespace taskff
