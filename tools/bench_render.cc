// Rendering benchmark: frames per second end to end (simulate, render, read back,
// encode, write) for the papers' test motion at 640 × 480, fast and high quality, with
// the split per frame, and the ratio to rendering alone (draw + glFinish, no read-back,
// no encoding) measured in the same run. Targets: ≥ 100 frames/s fast, ≥ 30 high.
//   bench_render [--frames N] [--out DIR]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "src/rendering/render_motion.h"

int main(int argc, char** argv) {
  int fps = 150;  // 301 frames over Tf = 2 s
  std::string out = "out/bench_render";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--fps") == 0) fps = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--out") == 0) out = argv[i + 1];
  }
  taskff::ArmPlant plant;
  const Eigen::VectorXd p = plant.TestMotion();
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(plant.nu(), 2.0);
  std::printf("%-5s %8s %10s %9s %10s %9s %12s %8s\n", "", "frames", "frames/s", "render",
              "read-back", "encode", "render-only", "ratio");
  std::string backend;
  for (bool high : {false, true}) {
    taskff::MotionOptions o;
    o.render.high_quality = high;
    o.fps = fps;
    const std::string dir = out + (high ? "/high" : "/fast");
    std::filesystem::remove_all(dir);
    const taskff::MotionStats s = taskff::RenderMotion(plant, p, u, dir, o);
    backend = s.backend;
    // Rendering alone, same poses, same renderer settings.
    taskff::Trajectory traj;
    plant.Clone()->Run(p, u, &traj);
    taskff::ArmRenderer renderer(plant, o.render);
    const auto t0 = std::chrono::steady_clock::now();
    for (int f = 0; f < s.frames; ++f) {
      const taskff::ArmPose pose = taskff::PoseAt(traj, f / o.fps);
      renderer.Draw(pose, nullptr, "", 0, o.render.width);
      renderer.Finish();
    }
    const double alone =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double end_to_end = s.frames / s.total_s;
    std::printf("%-5s %8d %10.1f %7.2fms %8.2fms %7.2fms %10.1f/s %8.2f\n", high ? "high" : "fast",
                s.frames, end_to_end, 1e3 * s.render_s / s.frames, 1e3 * s.read_s / s.frames,
                1e3 * s.encode_s / s.frames, s.frames / alone, end_to_end / (s.frames / alone));
  }
  std::printf(
      "(render and read-back on the main thread; encode on a second thread, overlapped; backend "
      "%s)\n",
      backend.c_str());
  return 0;
}
