// The registry and the state envelope shared by every learner.
#include "learners/learner.h"

#include <gtest/gtest.h>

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
  EXPECT_EQ(names.size(), 8u);
  for (const std::string& name : names) {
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
            "fixed_interpolation, probed_gauss_newton, sensitivity, "
            "single_task, zero; a learner written in Python runs from the taskff Python "
            "module)");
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

}  // namespace
}  // namespace learner_test
}  // namespace taskff
