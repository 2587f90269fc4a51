// Benchmark of the adaptive affine learner at the arm's sizes (NY = 56, NU = 12,
// Na = 45, Θ is 56 × 585): the parametric LM update [T 52], the Θ projection update
// [T 54] and the control computation [T 53]. The papers report 0.33 s, 0.55 s and
// 50 ms in Matlab on a 486/66; the target here is under 20 µs each, with no heap
// allocation inside the per-task updates — counted by replacing operator new.
//
// The least-squares forms (SPEC §8): the RLS model update, the control RLS update, and
// the certainty-equivalent solve over 250 and 500 tasks seen, against one arm task
// (ArmPlant::Run) in the same run. Target: the learner's work per task, amortized over
// ce_every = 5 tasks (the fig5_ls setting), at most the plant's task time (ratio ≤ 1.0); no heap
// allocation in the per-task RLS updates.
//
// Probed Gauss–Newton (SPEC §9): a task's own work (its model kept and the certainty-
// equivalent solve over the tasks kept, Explore less its probes) after 76 and 230 tasks
// (1000 and 3000 learning runs of scenes/fig5_probe.json), per run of the task's 13, against
// one arm run. Target: at most 2× the plant's time per run.
//
// A task's plan on identified_model's model (learners/model_plans.h; the papers' arm, its
// default plan: ρ = 3e-9, 20 LM iterations, forward differences), cold from U = 0 and warm
// from the plan of a task 0.05 rad away, in ms of one core and in model runs. Target (a new
// task's plan): 0.1 s of one core.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>

#include "learners/adaptive_affine.h"
#include "learners/model_plans.h"
#include "learners/probed_gauss_newton.h"
#include "src/numerics/random.h"
#include "src/plants/arm_plant.h"
#include "tools/bench_ratio.h"

namespace {
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

// An adaptive learner with a random nonzero state at the arm's sizes.
struct ArmSized {
  taskff::LearnerContext context;
  std::unique_ptr<taskff::AdaptiveAffine> learner;
  Eigen::VectorXd p, u, y;

  explicit ArmSized(taskff::Json options = taskff::Json::object(), int warm_up = 50) {
    context.np = 3;
    context.nu = 12;
    context.ny = 56;
    context.box_lower = Eigen::Vector3d(M_PI / 4, M_PI / 4, -M_PI / 2);
    context.box_upper = Eigen::Vector3d(3 * M_PI / 4, 3 * M_PI / 4, M_PI / 2);
    options.update(taskff::Json{{"rho", 1e-6}, {"mu", 1e-5}, {"deadzone", 0.0}});
    learner = std::make_unique<taskff::AdaptiveAffine>(options, context);
    taskff::Rng rng(1);
    u = Eigen::VectorXd(12);
    y = Eigen::VectorXd(56);
    // Warm the model up with random observations at random tasks (these are the tasks
    // seen by the certainty-equivalent solve).
    for (int k = 0; k < warm_up; ++k) {
      p.resize(3);  // one draw per statement: argument order is unspecified
      for (int i = 0; i < 2; ++i) p[i] = rng.Uniform(M_PI / 4, 3 * M_PI / 4);
      p[2] = rng.Uniform(-M_PI / 2, M_PI / 2);
      for (int i = 0; i < 12; ++i) u[i] = rng.Uniform(-1, 1);
      for (int i = 0; i < 56; ++i) y[i] = rng.Uniform(-0.1, 0.1);
      learner->Propose(p, u);
      learner->Observe(p, u, taskff::TaskResult{taskff::TaskStatus::kOk, y, ""});
    }
    p = Eigen::Vector3d(1.0, 1.8, 1.2);
  }
};

void BM_UpdateControl_T52(benchmark::State& state) {
  ArmSized s;
  for (auto _ : state) s.learner->UpdateControl(s.p);
}
BENCHMARK(BM_UpdateControl_T52);

void BM_Control_T53(benchmark::State& state) {
  ArmSized s;
  s.learner->UpdateControl(s.p);
  for (auto _ : state) {
    s.learner->Control(s.u);
    benchmark::DoNotOptimize(s.u.data());
  }
}
BENCHMARK(BM_Control_T53);

void BM_UpdateModel_T54(benchmark::State& state) {
  ArmSized s;
  for (auto _ : state) s.learner->UpdateModel(s.u, s.y);
}
BENCHMARK(BM_UpdateModel_T54);

const taskff::Json kRlsModel{{"model_update", "rls"}, {"forgetting", 1.0}};
const taskff::Json kRlsControl{{"control_update", "rls"}};

void BM_UpdateModel_Rls(benchmark::State& state) {
  ArmSized s(kRlsModel);
  for (auto _ : state) s.learner->UpdateModel(s.u, s.y);
}
BENCHMARK(BM_UpdateModel_Rls);

void BM_UpdateControl_Rls(benchmark::State& state) {
  ArmSized s(kRlsControl);
  for (auto _ : state) s.learner->UpdateControl(s.p);
}
BENCHMARK(BM_UpdateControl_Rls);

// The certainty-equivalent solve over state.range(0) tasks seen (and the one to run).
void BM_CertaintyEquivalentSolve(benchmark::State& state) {
  ArmSized s(taskff::Json{{"model_update", "rls"}, {"control_update", "certainty_equivalent"}},
             static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(s.learner->SolveCertaintyEquivalent(s.p));
}
BENCHMARK(BM_CertaintyEquivalentSolve)->Arg(250)->Arg(500)->Unit(benchmark::kMillisecond);

// scenes/fig5_probe.json's learner with state.range(0) random tasks kept; each iteration
// keeps one more and solves.
void BM_ProbedGaussNewtonTask(benchmark::State& state) {
  ArmSized arm;  // for its context
  taskff::ProbedGaussNewton learner(taskff::Json{{"nodes", {3, 3, 5}},
                                                 {"width", 4.0},
                                                 {"rho", 3e-9},
                                                 {"mu", 1e-7},
                                                 {"solve_every", 100000}},
                                    arm.context);
  taskff::Rng rng(2);
  Eigen::MatrixXd j(56, 12);
  auto add = [&] {
    Eigen::VectorXd p(3);
    for (int i = 0; i < 2; ++i) p[i] = rng.Uniform(M_PI / 4, 3 * M_PI / 4);
    p[2] = rng.Uniform(-M_PI / 2, M_PI / 2);
    for (int i = 0; i < j.size(); ++i) j.data()[i] = rng.Uniform(-0.01, 0.01);
    learner.AddTask(p, Eigen::VectorXd::Constant(12, rng.Uniform(-1, 1)),
                    Eigen::VectorXd::Constant(56, rng.Uniform(-0.1, 0.1)), j);
  };
  for (int k = 0; k < state.range(0); ++k) add();
  for (auto _ : state) {
    add();
    learner.Solve();
  }
}
BENCHMARK(BM_ProbedGaussNewtonTask)->Arg(76)->Arg(230)->Unit(benchmark::kMillisecond);

void BM_PlantRun(benchmark::State& state) {
  taskff::ArmPlant plant;
  const Eigen::VectorXd p = plant.TestMotion();
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(plant.nu(), 1.0);
  for (auto _ : state) benchmark::DoNotOptimize(plant.Run(p, u).y.data());
}
BENCHMARK(BM_PlantRun)->Unit(benchmark::kMillisecond);

// 0 cold, 1 warm (the learner's warm defaults), 2 warm as scenes/fig5_identified.json planned
// first: carried by the neighbour's ∂U*/∂p, 8 linearizations from damping 1e-8, forward
// differences; 3 as it planned next: 5, the first a fresh Jacobian; 4 as it plans now: the
// same by the tangent equations.
taskff::ModelPlanOptions PlanOptions(int kind) {
  taskff::ModelPlanOptions o;
  o.plan.rho = 3e-9;
  o.plan.solver.max_iterations = 20;
  o.plan.solver.cost_tolerance = 1e-9;
  o.warm = kind > 0;
  if (kind >= 2) {  // 2: the earlier fig5_identified settings; 3: today's
    o.plan.differences = taskff::Differences::kForward;
    o.tangent = true;
    o.warm_mu = 1e-8;
    o.warm_iterations = kind == 2 ? 8 : 5;
    o.broyden = 0;
  }
  if (kind >= 3) {
    o.fresh = true;
    o.heldout_current = true;
    o.heldout_iterations = 3;
  }
  if (kind == 4) o.plan.differences = taskff::Differences::kTangent;  // 4: the tangent Jacobian
  return o;
}

// state.range(0): PlanOptions' kind; warm from a plan made before, 0.05 rad away in every
// axis.
void BM_ModelPlan(benchmark::State& state) {
  const taskff::ArmPlant model;
  const Eigen::VectorXd p = model.TestMotion();
  const bool warm = state.range(0) > 0;
  taskff::ModelPlans seeded(PlanOptions(static_cast<int>(state.range(0))), model.task_box());
  if (warm) seeded.Propose(model, p + Eigen::VectorXd::Constant(p.size(), 0.05), false);
  double runs = 0, count = 0;
  for (auto _ : state) {
    taskff::ModelPlans plans = seeded;  // the same start every time
    const taskff::TaskPlan r = plans.Propose(model, p, false);
    runs += r.evaluations;
    count += 1;
  }
  state.counters["model_runs"] = runs / count;
}
BENCHMARK(BM_ModelPlan)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Arg(4)->Unit(benchmark::kMillisecond);

// A new task's plan as a held-out task (or a task to plan, not to learn from) gets it:
// ModelPlans::Predict, with PlanOptions' kind state.range(0) and state.range(1) held-out
// linearizations (scenes/fig5_identified.json: 4, 4), from the same neighbour 0.05 rad away;
// each iteration under a model key of its own (the memo answers a key it has seen with no
// runs).
void BM_ModelPredict(benchmark::State& state) {
  const taskff::ArmPlant model;
  const Eigen::VectorXd p = model.TestMotion();
  taskff::ModelPlanOptions options = PlanOptions(static_cast<int>(state.range(0)));
  options.heldout_iterations = static_cast<int>(state.range(1));
  taskff::ModelPlans plans(options, model.task_box());
  plans.Propose(model, p + Eigen::VectorXd::Constant(p.size(), 0.05), false);
  long key = 0;
  for (auto _ : state) benchmark::DoNotOptimize(plans.Predict(model, std::to_string(++key), p));
}
BENCHMARK(BM_ModelPredict)
    ->Args({3, 3})
    ->Args({4, 3})
    ->Args({4, 4})
    ->Args({4, 5})
    ->Unit(benchmark::kMillisecond);

long AllocationsIn100Tasks(const taskff::Json& options) {
  ArmSized s(options);
  const long before = allocations.load();
  for (int k = 0; k < 100; ++k) {
    s.learner->UpdateControl(s.p);
    s.learner->Control(s.u);
    s.learner->UpdateModel(s.u, s.y);
  }
  return allocations.load() - before;
}

// The plans' times against one arm run (plant, in s) measured in the same run.
void PrintPlans(const taskff::RatioReporter& reporter, double plant) {
  const double ms = 1e-3;
  const auto line = [&](const char* what, const char* name, const char* target) {
    const double s = reporter.time(name) * ms;
    std::printf("  %-47s %.1f ms, %.0f arm runs' time%s\n", what, s / ms, s / plant, target);
  };
  if (!(plant > 0 && reporter.time("BM_ModelPlan/0") > 0)) return;
  std::printf(
      "a task's plan on the papers' arm model (identified_model's defaults), against one arm\n"
      "run:\n");
  line("cold, from U = 0:", "BM_ModelPlan/0", "");
  line("warm, from a plan 0.05 rad away:", "BM_ModelPlan/1", "");
  line("carried by the slope, 8 linearizations:", "BM_ModelPlan/2", "");
  line("online, 5 fresh, forward differences:", "BM_ModelPlan/3", "");
  line("online as fig5_identified plans (tangent):", "BM_ModelPlan/4", "");
  std::printf("a new task's plan (Predict: a carried start, fresh linearizations):\n");
  line("3, forward differences (the scene before):", "BM_ModelPredict/3/3", "");
  line("3, tangent equations:", "BM_ModelPredict/4/3", "");
  line("4, tangent (as fig5_identified makes it):", "BM_ModelPredict/4/4", " (target <= 100 ms)");
  line("5, tangent:", "BM_ModelPredict/4/5", "");
}

}  // namespace

int main(int argc, char** argv) {
  // Allocation checks, outside the timing: 100 tasks of each set of per-task updates.
  std::printf("heap allocations in 100 tasks of [T 52] + [T 53] + [T 54]: %ld\n",
              AllocationsIn100Tasks(taskff::Json::object()));
  std::printf("heap allocations in 100 tasks with the RLS model: %ld\n",
              AllocationsIn100Tasks(kRlsModel));
  std::printf(
      "heap allocations in 100 tasks with the RLS model and control: %ld\n",
      AllocationsIn100Tasks(taskff::Json{{"model_update", "rls"}, {"control_update", "rls"}}));
  benchmark::Initialize(&argc, argv);
  taskff::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const double ns = 1e-9, ms = 1e-3;  // reporter times are in each benchmark's unit
  const double plant = reporter.time("BM_PlantRun") * ms;
  const double model = reporter.time("BM_UpdateModel_Rls") * ns;
  const double projection = reporter.time("BM_UpdateControl_T52") * ns;
  const double control_rls = reporter.time("BM_UpdateControl_Rls") * ns;
  const double solve500 = reporter.time("BM_CertaintyEquivalentSolve/500") * ms;
  const double probed1000 = reporter.time("BM_ProbedGaussNewtonTask/76") * ms;
  const double probed3000 = reporter.time("BM_ProbedGaussNewtonTask/230") * ms;
  if (plant > 0) {
    const int every = 5;  // scenes/fig5_ls.json
    const double ce = model + ((every - 1) * projection + solve500) / every;
    std::printf("\nper task, against one arm task (%.3f ms) measured in the same run:\n",
                plant / ms);
    std::printf("  RLS model + RLS control:                        %.4f ms, ratio %.3f\n",
                (model + control_rls) / ms, (model + control_rls) / plant);
    std::printf(
        "  RLS model + certainty equivalent every %d tasks\n"
        "  over 500 tasks seen (amortized):                %.4f ms, ratio %.3f (target <= 1.0)\n",
        every, ce / ms, ce / plant);
    const double runs = 13;  // a task of fig5_probe: its own run and 12 probes
    std::printf(
        "probed Gauss–Newton, its work per learning run (a task's over its 13 runs), against\n"
        "one arm run:\n"
        "  after 1000 runs (76 tasks kept):                %.4f ms, ratio %.3f (target <= 2.0)\n"
        "  after 3000 runs (230 tasks kept):               %.4f ms, ratio %.3f (target <= 2.0)\n",
        probed1000 / runs / ms, probed1000 / runs / plant, probed3000 / runs / ms,
        probed3000 / runs / plant);
  }
  PrintPlans(reporter, reporter.time("BM_PlantRun") * 1e-3);
  benchmark::Shutdown();
  return 0;
}
