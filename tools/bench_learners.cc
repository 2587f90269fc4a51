// Benchmark of the adaptive affine learner at the arm's sizes (NY = 56, NU = 12,
// Na = 45, Θ is 56 × 585): the parametric LM update [T 52], the Θ projection update
// [T 54] and the control computation [T 53]. The papers report 0.33 s, 0.55 s and
// 50 ms in Matlab on a 486/66; the target here is under 20 µs each, with no heap
// allocation inside the per-task updates — counted by replacing operator new.
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>

#include <benchmark/benchmark.h>

#include "learners/adaptive_affine.h"
#include "src/random.h"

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

  ArmSized() {
    context.np = 3;
    context.nu = 12;
    context.ny = 56;
    context.box_lower = Eigen::Vector3d(M_PI / 4, M_PI / 4, -M_PI / 2);
    context.box_upper = Eigen::Vector3d(3 * M_PI / 4, 3 * M_PI / 4, M_PI / 2);
    learner = std::make_unique<taskff::AdaptiveAffine>(
        taskff::Json{{"rho", 1e-6}, {"mu", 1e-5}, {"deadzone", 0.0}}, context);
    taskff::Rng rng(1);
    p = Eigen::Vector3d(1.0, 1.8, 1.2);
    u = Eigen::VectorXd(12);
    y = Eigen::VectorXd(56);
    // Warm the model up with a few random observations.
    for (int k = 0; k < 50; ++k) {
      for (int i = 0; i < 12; ++i) u[i] = rng.Uniform(-1, 1);
      for (int i = 0; i < 56; ++i) y[i] = rng.Uniform(-0.1, 0.1);
      learner->UpdateControl(p);
      learner->UpdateModel(u, y);
    }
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

}  // namespace

int main(int argc, char** argv) {
  // Allocation check, outside the timing: one full task's updates.
  {
    ArmSized s;
    const long before = allocations.load();
    for (int k = 0; k < 100; ++k) {
      s.learner->UpdateControl(s.p);
      s.learner->Control(s.u);
      s.learner->UpdateModel(s.u, s.y);
    }
    std::printf("heap allocations in 100 tasks of [T 52] + [T 53] + [T 54]: %ld\n",
                allocations.load() - before);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
