// Rendering benchmark: frames per second end to end (simulate, render, read back,
// encode, write) for the papers' test motion at 640 × 480, fast and high quality, with
// the split per frame, and the ratio to rendering alone (draw + glFinish, no read-back,
// no encoding) measured in the same run. Targets: ≥ 100 frames/s fast, ≥ 30 high.
// Then the video path (--video: the frames piped to ffmpeg, H.264, instead of PNGs) against
// the PNG path in the same run, at 640 × 480 fast, alternated three times each (target:
// ≥ 0.8 × the PNG path's frames per second).
//   bench_render [--fps N] [--out DIR]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "src/rendering/render_motion.h"
#include "src/rendering/video_pipe.h"

namespace {

// The video path against the PNG path: the best of three alternated runs each.
void CompareVideo(const taskff::ArmPlant& plant, const Eigen::VectorXd& p, const Eigen::VectorXd& u,
                  int fps, const std::string& out) {
  if (!taskff::FfmpegAvailable()) {
    std::printf("video: ffmpeg not found, not measured\n");
    return;
  }
  double best[2] = {0, 0};  // frames/s: PNG, video
  int frames = 0;
  for (int round = 0; round < 3; ++round) {
    for (int video = 0; video < 2; ++video) {
      taskff::MotionOptions o;
      o.fps = fps;
      o.frames = video == 0;
      if (video) o.video = out + "/video/motion.mp4";
      const std::string dir = out + (video ? "/video" : "/png");
      std::filesystem::remove_all(dir);
      std::filesystem::create_directories(dir);
      const taskff::MotionStats s = taskff::RenderMotion(plant, p, u, dir, o);
      frames = s.frames;
      best[video] = std::max(best[video], s.frames / s.total_s);
    }
  }
  std::printf("\nvideo vs PNG at 640x480 fast, %d frames, best of 3 alternated runs:\n", frames);
  std::printf(
      "  PNG frames   %8.1f frames/s\n  --video MP4  %8.1f frames/s   ratio %.2f (target >= 0.8)\n",
      best[0], best[1], best[1] / best[0]);
}

}  // namespace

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
  CompareVideo(plant, p, u, fps, out);
  return 0;
}
