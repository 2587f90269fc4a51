#include "learners/adaptive_affine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "src/plants/analytic_plant.h"
#include "tests/affine_plant.h"
#include "tests/learn_util.h"

namespace taskff {
namespace adaptive_affine_test {
namespace {

using testing_util::AffinePlant;
using testing_util::ErrorOf;
using testing_util::Learn;

Json AffineOptions() {
  return Json{{"nodes", {3, 3}},
              {"width", 0.75},
              {"rho", 1e-3},
              {"mu", 1e-2},
              {"deadzone", 1e-12},
              {"excitation", 0.3},
              {"excitation_decay", "none"},
              {"seed", 5}};
}

Eigen::MatrixXd FourTasks() {
  Eigen::MatrixXd points(2, 4);
  points << 0.1, 0.8, 0.35, 0.9, 0.2, 0.3, 0.75, 0.95;
  return points;
}

TEST(AdaptiveAffine, ConvergesToTheExactParametricOptimumOnAnAffinePlant) {
  // The plant's G and Z lie in the network's span, and the four tasks have independent
  // regressors, so some K gives U*(p_i) at all four: the learner must find it, from
  // Θ = 0 and K = 0. The excitation does not decay here: with |ξ| ≤ a/k its energy is
  // finite, Θ is identified only along the directions excited, and the fixed point
  // ĜᵀŶ + ρU = 0 of a wrong Ĝ is not the optimum. Predict() carries no excitation.
  AffinePlant plant(2, 3, 11);
  AdaptiveAffine learner(AffineOptions(), LearnerContext::ForPlant(plant));
  const Eigen::MatrixXd points = FourTasks();
  Learn(&learner, &plant, points, 40000, 3);
  for (int i = 0; i < points.cols(); ++i) {
    const Eigen::VectorXd p = points.col(i);
    const Eigen::VectorXd u_star = plant.Optimum(p, 1e-3);
    const double err = (learner.Predict(p) - u_star).norm() / u_star.norm();
    std::printf("task %d: |U - U*|/|U*| = %.2e\n", i, err);
    EXPECT_LT(err, 1e-6);
  }
  // And the model is right where it was excited.
  Eigen::MatrixXd g;
  Eigen::VectorXd z;
  learner.ModelAt(points.col(0), &g, &z);
  EXPECT_LT((g - plant.G(points.col(0))).norm(), 1e-6);
}

TEST(AdaptiveAffine, InsideTheDeadzoneTheStateIsUnchangedExactly) {
  AffinePlant plant(2, 3, 11);
  Json options = AffineOptions();
  options["deadzone"] = 1e9;  // every error is inside
  AdaptiveAffine learner(options, LearnerContext::ForPlant(plant));
  Learn(&learner, &plant, FourTasks(), 5, 3);
  const Eigen::VectorXd p = FourTasks().col(1);
  const Eigen::VectorXd u = learner.Propose(p);
  const Json before = learner.SaveState();
  EXPECT_EQ(learner.Observe(p, u, plant.Run(p, u)), Outcome::kInsideDeadzone);
  EXPECT_EQ(learner.SaveState(), before);
}

TEST(AdaptiveAffine, DivergedTaskTakesNoUpdate) {
  AffinePlant plant(2, 3, 11);
  AdaptiveAffine learner(AffineOptions(), LearnerContext::ForPlant(plant));
  const Eigen::VectorXd p = FourTasks().col(0);
  const Eigen::VectorXd u = learner.Propose(p);
  const Json before = learner.SaveState();
  TaskResult failed;
  failed.status = TaskStatus::kDiverged;
  failed.y = Eigen::VectorXd::Constant(3, NAN);
  EXPECT_EQ(learner.Observe(p, u, failed), Outcome::kDivergedTask);
  EXPECT_EQ(learner.SaveState(), before);
}

// Learns 37 tasks, saves the state through text as on disk, restores it into a fresh
// learner, and checks that both then propose bit-identical inputs for 12 more tasks.
void ExpectIdenticalProposalsAfterReload(const Json& options) {
  AffinePlant plant(2, 3, 11);
  AdaptiveAffine a(options, LearnerContext::ForPlant(plant));
  Learn(&a, &plant, FourTasks(), 37, 3);
  AdaptiveAffine b(options, LearnerContext::ForPlant(plant));
  b.LoadState(Json::parse(a.SaveState().dump()));
  AffinePlant plant_b = plant;
  for (int k = 0; k < 12; ++k) {
    const Eigen::VectorXd p = FourTasks().col(k % 4);
    const Eigen::VectorXd ua = a.Propose(p), ub = b.Propose(p);
    ASSERT_EQ(ua, ub) << options.dump() << ", task " << k;
    a.Observe(p, ua, plant.Run(p, ua));
    b.Observe(p, ub, plant_b.Run(p, ub));
  }
}

TEST(AdaptiveAffine, SaveThenRestoreGivesBitIdenticalProposals) {
  ExpectIdenticalProposalsAfterReload(AffineOptions());
}

TEST(AdaptiveAffine, BadOptions) {
  AffinePlant plant(2, 3, 11);
  const LearnerContext c = LearnerContext::ForPlant(plant);
  auto error = [&](Json o) { return ErrorOf([&] { AdaptiveAffine learner(o, c); }); };
  EXPECT_EQ(error({{"rho", -1}}), "learner 'adaptive_affine': option 'rho' = -1.0: must be ≥ 0");
  EXPECT_EQ(error({{"width", 0}}),
            "learner 'adaptive_affine': option 'width' = 0.0: must be positive");
  EXPECT_EQ(error({{"width", {1, 0}}}),
            "learner 'adaptive_affine': option 'width' = [1.0,0.0]: every entry must be positive");
  EXPECT_EQ(error({{"width", {1, 1, 1}}}),
            "learner 'adaptive_affine': option 'width' = [1,1,1]: must be a number or an array of "
            "one width per "
            "task parameter (2)");
  EXPECT_EQ(
      error({{"nodes", Json::array()}}),
      "learner 'adaptive_affine': option 'nodes' = []: must be a non-empty array of integers");
  EXPECT_EQ(error({{"nodes", {3, 3, 3}}}),
            "learner 'adaptive_affine': option 'nodes' = [3,3,3]: needs one entry per task "
            "parameter (2)");
  EXPECT_EQ(error({{"rh0", 1}}),
            "learner 'adaptive_affine': option 'rh0' = 1: unknown option (did you mean 'rho'?)");
  EXPECT_EQ(error({{"kernel", "cubic"}}),
            "kernel must be gaussian, multiquadric or inverse_multiquadric, got 'cubic'");
  EXPECT_EQ(
      error({{"rho", 0}, {"mu", 0}}),
      "learner 'adaptive_affine': option 'mu' = 0.0: rho + mu must be positive (the LM matrix "
      "must be invertible)");
}

// --- the least-squares forms (SPEC §8) ---------------------------------------------------

Json LsOptions(const std::string& model, const std::string& control) {
  Json o = AffineOptions();
  o["model_update"] = model;
  o["control_update"] = control;
  return o;
}

// The exact Θ of the affine plant for the learner's network and c: block j holds
// [Z_j / c, G_j], the RBF coefficients of Z and G (found by interpolating at the nodes).
Eigen::MatrixXd ExactTheta(const AffinePlant& plant, const RbfNetwork& net, double c) {
  const int nu = plant.nu(), ny = plant.ny(), na = net.size();
  Eigen::MatrixXd values(ny * (nu + 1), na);
  for (int j = 0; j < na; ++j) {
    const Eigen::VectorXd q = net.centers().row(j).transpose();
    Eigen::MatrixXd block(ny, nu + 1);
    block << plant.Z(q) / c, plant.G(q);
    values.col(j) = Eigen::Map<const Eigen::VectorXd>(block.data(), block.size());
  }
  const Eigen::MatrixXd w = InterpolateAtNodes(net, values);
  Eigen::MatrixXd theta(ny, na * (nu + 1));
  for (int j = 0; j < na; ++j) {
    theta.middleCols(j * (nu + 1), nu + 1) =
        Eigen::Map<const Eigen::MatrixXd>(w.col(j).data(), ny, nu + 1);
  }
  return theta;
}

TEST(AdaptiveAffineLs, RlsModelEqualsTheBatchRidgeSolutionOnTheSameData) {
  // λ = 1, no deadzone: Θ = argmin Σ‖Y_k − ΘΦ̄_k‖² + δ‖Θ‖²_F over the tasks seen, with
  // Φ̄_k = Φ(p_k) ⊗ [c; U_k] rebuilt here from what the learner was given.
  AffinePlant plant(2, 3, 11);
  Json o = LsOptions("rls", "projection");
  o["deadzone"] = 0.0;
  o["delta"] = 1e-2;
  o["c"] = 2.0;
  AdaptiveAffine learner(o, LearnerContext::ForPlant(plant));
  const int n = learner.network().size() * 3;
  Eigen::MatrixXd gram = 1e-2 * Eigen::MatrixXd::Identity(n, n),
                  cross = Eigen::MatrixXd::Zero(3, n);
  Rng rng(4);
  for (int k = 0; k < 60; ++k) {
    // Drawn one statement at a time: the order in which a call's arguments are evaluated
    // is unspecified (GCC and clang differ); p2 first is the order these tests were set on.
    const double p2 = rng.Uniform();
    const double p1 = rng.Uniform();
    const Eigen::Vector2d p(p1, p2);
    const Eigen::VectorXd u = learner.Propose(p);
    const TaskResult r = plant.Run(p, u);
    ASSERT_EQ(learner.Observe(p, u, r), Outcome::kUpdated);
    const Eigen::VectorXd phi = learner.network().Regressor(p);
    Eigen::VectorXd phibar(n);
    for (int j = 0; j < phi.size(); ++j) phibar.segment(3 * j, 3) << 2.0 * phi[j], phi[j] * u;
    gram += phibar * phibar.transpose();
    cross += r.y * phibar.transpose();
  }
  const Eigen::MatrixXd batch = gram.ldlt().solve(cross.transpose()).transpose();
  const double err = (learner.model() - batch).cwiseAbs().maxCoeff();
  std::printf("RLS model vs batch ridge after 60 tasks: max |ΔΘ| = %.2e\n", err);
  EXPECT_LT(err, 1e-9);
}

TEST(AdaptiveAffineLs, OneCertaintyEquivalentSolveWithTheExactModelGivesTheOptimum) {
  // With Θ exact and μ = 0, the solve over four tasks with independent regressors gives
  // K with KΦ(p_i) = U*(p_i) = −(ρI + GᵀG)⁻¹GᵀZ at each: the closed form K* (up to ε).
  AffinePlant plant(2, 3, 11);
  Json o = LsOptions("projection", "certainty_equivalent");
  o["mu"] = 0.0;
  o["ce_ridge"] = 1e-12;
  AdaptiveAffine learner(o, LearnerContext::ForPlant(plant));
  const Eigen::MatrixXd points = FourTasks();
  Json saved = learner.SaveState();
  saved["state"]["Theta"] = MatrixToJson(ExactTheta(plant, learner.network(), 1.0), "Theta");
  saved["state"]["seen"] = MatrixToJson(points.leftCols(3), "seen");
  learner.LoadState(saved);
  ASSERT_TRUE(learner.SolveCertaintyEquivalent(points.col(3)));
  for (int i = 0; i < 4; ++i) {
    const Eigen::VectorXd u_star = plant.Optimum(points.col(i), 1e-3);
    const double err = (learner.Predict(points.col(i)) - u_star).norm() / u_star.norm();
    std::printf("task %d: |KΦ − U*|/|U*| = %.2e\n", i, err);
    EXPECT_LT(err, 1e-8);
  }
}

// ce_between = none: K is what the last solve left, on every task until the next solve.
TEST(AdaptiveAffineLs, BetweenSolvesKStaysAsTheSolveLeftIt) {
  AffinePlant plant(2, 3, 11);
  Json o = LsOptions("rls", "certainty_equivalent");
  o["ce_every"] = 5;
  o["ce_between"] = "none";
  AdaptiveAffine learner(o, LearnerContext::ForPlant(plant));
  const Eigen::MatrixXd points = FourTasks();
  Learn(&learner, &plant, points, 12, 3);  // solves before tasks 1, 6 and 11
  const Eigen::MatrixXd after_solve = learner.weights();
  for (int k = 0; k < 3; ++k) {  // tasks 13–15: no solve
    const Eigen::VectorXd p = points.col(k);
    const Eigen::VectorXd u = learner.Propose(p);
    learner.Observe(p, u, plant.Run(p, u));
    EXPECT_EQ(learner.weights(), after_solve) << "task " << 13 + k;
  }
  const Eigen::VectorXd p = points.col(3);
  learner.Propose(p);  // task 16: a solve
  EXPECT_NE(learner.weights(), after_solve);
  Json with_step = o;
  with_step["ce_between"] = "projection";
  AdaptiveAffine stepping(with_step, LearnerContext::ForPlant(plant));
  Learn(&stepping, &plant, points, 12, 3);
  const Eigen::MatrixXd k12 = stepping.weights();
  stepping.Propose(points.col(0));
  EXPECT_NE(stepping.weights(), k12);  // the projection step moved it
}

TEST(AdaptiveAffineLs, LeastSquaresFormsConvergeToTheOptimumFromNothing) {
  // From Θ = 0, K = 0, on the four tasks, each control form must reach U*(p_i). With
  // the RLS model (λ = 1: the plant is exact; a small δ: a weak prior) 3000 tasks do.
  // (With the papers' projection model the certainty-equivalent control needs the 40000
  // tasks of the projection test above, 5.7e-9, and 96 s, since each solve covers every
  // task seen; control rls stays at 0.24 there. Not repeated here.)
  AffinePlant plant(2, 3, 11);
  const Eigen::MatrixXd points = FourTasks();
  struct Case {
    const char* model;
    const char* control;
    int tasks;
  };
  for (const Case& c : {Case{"rls", "rls", 3000}, Case{"rls", "certainty_equivalent", 3000}}) {
    Json o = LsOptions(c.model, c.control);
    if (std::string(c.model) == "rls") o["delta"] = 1e-8;
    if (std::string(c.control) == "rls") o["control_forgetting"] = 0.95;  // U0 + s moves
    AdaptiveAffine learner(o, LearnerContext::ForPlant(plant));
    Learn(&learner, &plant, points, c.tasks, 3);
    double worst = 0;
    for (int i = 0; i < 4; ++i) {
      const Eigen::VectorXd u_star = plant.Optimum(points.col(i), 1e-3);
      worst = std::max(worst, (learner.Predict(points.col(i)) - u_star).norm() / u_star.norm());
    }
    std::printf("model %s, control %s, %d tasks: worst |U − U*|/|U*| = %.2e\n", c.model, c.control,
                c.tasks, worst);
    EXPECT_LT(worst, 1e-7) << c.model << " / " << c.control;
  }
}

TEST(AdaptiveAffineLs, SaveThenRestoreGivesBitIdenticalProposals) {
  for (const char* control : {"projection", "rls", "certainty_equivalent"}) {
    ExpectIdenticalProposalsAfterReload(LsOptions("rls", control));
  }
}

TEST(AdaptiveAffineLs, BadOptions) {
  AffinePlant plant(2, 3, 11);
  const LearnerContext c = LearnerContext::ForPlant(plant);
  auto error = [&](Json o) { return ErrorOf([&] { AdaptiveAffine learner(o, c); }); };
  const std::string who = "learner 'adaptive_affine': option ";
  EXPECT_EQ(error({{"model_update", "lms"}}),
            who + "'model_update' = \"lms\": must be projection or rls");
  EXPECT_EQ(error({{"control_update", "ce"}}),
            who + "'control_update' = \"ce\": must be projection, rls or certainty_equivalent");
  EXPECT_EQ(error({{"model_update", "rls"}, {"forgetting", 0}}),
            who + "'forgetting' = 0.0: must be in (0, 1]");
  EXPECT_EQ(error({{"model_update", "rls"}, {"forgetting", 1.01}}),
            who + "'forgetting' = 1.01: must be in (0, 1]");
  EXPECT_EQ(error({{"model_update", "rls"}, {"delta", -1}}),
            who + "'delta' = -1.0: must be positive");
  EXPECT_EQ(error({{"forgetting", 0.9}}),
            who + "'forgetting' = 0.9: applies only with model_update = rls");
  EXPECT_EQ(error({{"control_update", "rls"}, {"control_forgetting", 2}}),
            who + "'control_forgetting' = 2.0: must be in (0, 1]");
  EXPECT_EQ(error({{"control_update", "rls"}, {"control_delta", 0}}),
            who + "'control_delta' = 0.0: must be positive");
  EXPECT_EQ(error({{"control_delta", 1}}),
            who + "'control_delta' = 1: applies only with control_update = rls");
  EXPECT_EQ(error({{"control_update", "certainty_equivalent"}, {"ce_every", 0}}),
            who + "'ce_every' = 0: must be ≥ 1");
  EXPECT_EQ(error({{"control_update", "certainty_equivalent"}, {"ce_ridge", 0}}),
            who + "'ce_ridge' = 0.0: must be positive");
  EXPECT_EQ(error({{"ce_every", 5}}),
            who + "'ce_every' = 5: applies only with control_update = certainty_equivalent");
  EXPECT_EQ(
      error({{"ce_between", "none"}}),
      who + "'ce_between' = \"none\": applies only with control_update = certainty_equivalent");
  EXPECT_EQ(error({{"control_update", "certainty_equivalent"}, {"ce_between", "lm"}}),
            who + "'ce_between' = \"lm\": must be projection or none");

  EXPECT_EQ(error({{"detector", "cusum"}}),
            who + "'detector' = \"cusum\": applies only with model_update = rls");
  EXPECT_EQ(error({{"detector", "page"}}), who + "'detector' = \"page\": must be none or cusum");
  EXPECT_EQ(error({{"model_update", "rls"}, {"detector_threshold", 3}}),
            who + "'detector_threshold' = 3: applies only with detector = cusum");
  EXPECT_EQ(error({{"model_update", "rls"}, {"detector", "cusum"}, {"detector_inflate", 0.5}}),
            who + "'detector_inflate' = 0.5: must be 0 (reset) or > 1");
}

}  // namespace
}  // namespace adaptive_affine_test
}  // namespace taskff
