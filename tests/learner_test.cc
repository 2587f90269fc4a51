// The registry and the state envelope shared by every learner.
#include <gtest/gtest.h>

#include "learners/learner_toolkit.h"
#include "learners/registry.h"
#include "src/plants/arm_plant.h"
#include "tests/affine_plant.h"

namespace taskff {
namespace learner_test {
namespace {

using testing_util::ErrorOf;

TEST(Registry, BuildsEveryLearnerByName) {
  testing_util::AffinePlant plant(2, 3, 1);
  LearnerContext c = LearnerContext::ForPlant(plant);
  c.model = std::make_shared<testing_util::AffinePlant>(plant);
  const std::vector<std::string> names = LearnerNames();
  EXPECT_EQ(names.size(), 9u);
  for (const std::string& name : names) {
    if (name == "identified_model") {  // its model has physical parameters: an arm
      const ArmPlant arm;
      LearnerContext a = LearnerContext::ForPlant(arm);
      a.model = std::make_shared<ArmPlant>(arm);
      EXPECT_EQ(MakeLearner(name, Json::object(), a)->name(), name);
      EXPECT_NE(ErrorOf([&] { MakeLearner(name, Json::object(), c); }).find("has no such value"),
                std::string::npos);
      continue;
    }
    Json options = Json::object();
    if (name == "fixed_interpolation" || name == "sensitivity") options["nodes"] = {2, 2};
    if (name == "best_fit")
      options = Json{{"nodes", {2, 2}}, {"training", 8}, {"max_iterations", 2}};
    const std::unique_ptr<Learner> learner = MakeLearner(name, options, c);
    EXPECT_EQ(learner->name(), name);
    EXPECT_EQ(learner->nu(), 2);
  }
  EXPECT_EQ(ErrorOf([&] { MakeLearner("newton", Json::object(), c); }),
            "unknown learner 'newton' (known: adaptive_affine, best_fit, ceiling, "
            "fixed_interpolation, identified_model, probed_gauss_newton, sensitivity, "
            "single_task, zero; a learner written in Python, named module:Class, runs with "
            "python3 -m taskff run)");
}

TEST(Registry, AResolverRegistersAnUnknownNameOnce) {
  const LearnerContext c = LearnerContext::ForPlant(testing_util::AffinePlant(2, 3, 1));
  int asked = 0;
  SetLearnerResolver([&](const std::string& name) {
    ++asked;
    if (name != "resolved.Zero") return false;
    LearnerRegistration r;
    r.make = [](const Json& o, const LearnerContext& context) {
      return MakeLearner("zero", o, context);
    };
    RegisterLearner(name, r);
    return true;
  });
  EXPECT_EQ(MakeLearner("resolved.Zero", Json::object(), c)->name(), "zero");
  EXPECT_EQ(MakeLearner("resolved.Zero", Json::object(), c)->name(), "zero");
  EXPECT_EQ(asked, 1);  // registered by the first call
  EXPECT_NE(ErrorOf([&] {
              MakeLearner("other.Name", Json::object(), c);
            }).find("unknown learner 'other.Name'"),
            std::string::npos);
  EXPECT_EQ(asked, 2);
  SetLearnerResolver(nullptr);
}

TEST(LearnerState, RefusesAStateOfAnotherLearnerOrOptions) {
  testing_util::AffinePlant plant(2, 3, 1);
  const LearnerContext c = LearnerContext::ForPlant(plant);
  auto a = MakeLearner("adaptive_affine", Json{{"rho", 1e-3}}, c);
  auto b = MakeLearner("adaptive_affine", Json{{"rho", 2e-3}}, c);
  auto z = MakeLearner("zero", Json::object(), c);
  EXPECT_EQ(ErrorOf([&] { z->LoadState(a->SaveState()); }),
            "learner state is of learner \"adaptive_affine\", not 'zero'");
  EXPECT_NE(ErrorOf([&] { b->LoadState(a->SaveState()); }).find("was saved with options"),
            std::string::npos);
}

// The smallest learner the interface allows: a constructor and a prediction (U = s·p₁).
// With "nan": a prediction that is not finite.
class Minimal final : public LearnerBase<Minimal> {
 public:
  static constexpr char kName[] = "minimal";
  Minimal(const Json& options, const LearnerContext& context)
      : LearnerBase(context, options), scale_(options.value("scale", 1.0)) {}

 protected:
  void DoPredict(const Eigen::Ref<const Eigen::VectorXd>& p,
                 Eigen::Ref<Eigen::VectorXd> u) const override {
    u.setConstant(scale_ * p[0]);
  }

 private:
  double scale_;
};

TEST(LearnerInterface, AMinimalLearnerIsAConstructorAndAPredictionWithEveryDefault) {
  const testing_util::AffinePlant plant(3, 5, 7);
  Minimal learner(Json{{"scale", 2.0}}, LearnerContext::ForPlant(plant));
  const Eigen::Vector2d p(0.25, 0.5);
  EXPECT_EQ(learner.name(), "minimal");
  EXPECT_EQ(learner.Propose(p), Eigen::VectorXd::Constant(3, 0.5));  // propose = predict
  const Eigen::VectorXd u = learner.Predict(p);
  const TaskResult ok{TaskStatus::kOk, Eigen::VectorXd::Ones(5), ""};
  EXPECT_EQ(learner.Observe(p, u, ok), Outcome::kNoUpdate);
  TaskResult diverged{TaskStatus::kDiverged, Eigen::VectorXd::Constant(5, NAN), "diverged"};
  EXPECT_EQ(learner.Observe(p, u, diverged), Outcome::kDivergedTask);
  learner.Explore(TaskRecord{p, u, ok}, nullptr);  // spends nothing: no probes touched
  EXPECT_TRUE(learner.Report().is_null());
  const std::unique_ptr<Learner> copy = learner.Clone();
  EXPECT_EQ(copy->name(), "minimal");
  EXPECT_EQ(copy->Predict(p), u);
  EXPECT_EQ(
      learner.SaveState(),
      (Json{{"learner", "minimal"}, {"options", {{"scale", 2.0}}}, {"state", Json::object()}}));
  copy->LoadState(learner.SaveState());
}

TEST(LearnerInterface, TheBaseChecksEverySizeAndValueOnceNamingTheLearner) {
  const testing_util::AffinePlant plant(3, 5, 7);
  Minimal learner(Json::object(), LearnerContext::ForPlant(plant));
  const Eigen::Vector2d p(0.25, 0.5);
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(3);
  const TaskResult ok{TaskStatus::kOk, Eigen::VectorXd::Ones(5), ""};
  EXPECT_EQ(ErrorOf([&] { learner.Predict(Eigen::Vector3d(0, 0, 0)); }),
            "learner 'minimal': Predict: p has 3 entries, not 2");
  EXPECT_EQ(ErrorOf([&] { learner.Propose(Eigen::Vector2d(NAN, 0)); }),
            "learner 'minimal': Propose: p is not finite");
  Eigen::VectorXd short_u(2);
  EXPECT_EQ(ErrorOf([&] { learner.Predict(p, short_u); }),
            "learner 'minimal': Predict: U has 2 entries, not 3");
  EXPECT_EQ(ErrorOf([&] { learner.Observe(p, Eigen::VectorXd::Zero(4), ok); }),
            "learner 'minimal': Observe: U has 4 entries, not 3");
  const TaskResult long_y{TaskStatus::kOk, Eigen::VectorXd::Ones(6), ""};
  EXPECT_EQ(ErrorOf([&] {
              learner.Explore(TaskRecord{p, u, long_y}, nullptr);
            }),
            "learner 'minimal': Explore: Y has 6 entries, not 5");
  const TaskResult diverged{TaskStatus::kDiverged, Eigen::VectorXd::Constant(5, NAN), "x"};
  EXPECT_EQ(ErrorOf([&] {
              learner.Refine(TaskRecord{p, u, diverged}, nullptr);
            }),
            "learner 'minimal': Refine: run 1 diverged");
  // A learner whose U is not finite is stopped where it gives it, with the task.
  Minimal nan(Json{{"scale", NAN}}, LearnerContext::ForPlant(plant));
  EXPECT_EQ(ErrorOf([&] { nan.Predict(p); }),
            "learner 'minimal': Predict gave a U that is not finite at p = [0.25, 0.5]");
}

TEST(SelfExcitation, BoundedByAmplitudeOverK) {
  Eigen::VectorXd xi(12);
  for (long k = 1; k <= 100; ++k) {
    SelfExcitation(3, k, 2.0, xi);
    EXPECT_LE(xi.cwiseAbs().maxCoeff(), 2.0 / k);
  }
  Eigen::VectorXd again(12);
  SelfExcitation(3, 100, 2.0, again);
  EXPECT_EQ(xi, again);
}

// The default grid: the papers' 3 × 3 × 5 on the arm's box, and a network every learner can
// hold on a box of five task parameters (a three-link arm's): at most kMaxDefaultNodes.
TEST(Registry, TheDefaultGridIsThePapersMeshAndStaysSmallOnLargerBoxes) {
  LearnerContext c;
  c.np = 3;
  c.box_lower = Eigen::Vector3d(M_PI / 4, M_PI / 4, -M_PI / 2);
  c.box_upper = Eigen::Vector3d(3 * M_PI / 4, 3 * M_PI / 4, M_PI / 2);
  EXPECT_EQ(DefaultRbfGrid(c), (std::vector<int>{3, 3, 5}));
  c.np = 5;
  c.box_lower.resize(5);
  c.box_upper.resize(5);
  c.box_lower << M_PI / 4, M_PI / 4, M_PI / 4, M_PI / 4, -M_PI / 2;
  c.box_upper << 3 * M_PI / 4, 3 * M_PI / 4, 3 * M_PI / 4, 3 * M_PI / 4, M_PI / 2;
  EXPECT_EQ(DefaultRbfGrid(c), (std::vector<int>{2, 2, 2, 3, 3}));  // 72 nodes, not 405
}

}  // namespace
}  // namespace learner_test
}  // namespace taskff
