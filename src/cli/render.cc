// taskff render: one task's motion to PNG frames or a video, off-screen (OSMesa or EGL, no
// display): the learned feedforward of a saved state, given weights, or zero.
#include <cstdio>
#include <filesystem>

#include "src/cli/cli.h"
#ifdef TASKFF_WITH_RENDER
#include "src/experiments/experiment.h"
#include "src/io/files.h"
#include "src/plants/arm_plant.h"
#include "src/rendering/render_motion.h"
#include "src/rendering/video_pipe.h"
#endif

namespace taskff::cli {

namespace {

#ifdef TASKFF_WITH_RENDER
struct RenderArgs {
  std::vector<double> task;
  std::string state;
  std::string model = DefaultArmModelPath();
  std::vector<double> u;
  std::string out;
  std::string size = "640x480";
  double fps = 30;
  std::string quality = "fast";
  std::string camera = "oblique";
  bool side_by_side = false;
  bool no_overlay = false;
  bool no_ghost = false;
  bool mp4 = false;
  std::string video;
};

// The frames' options from render's arguments, each checked.
MotionOptions RenderOptionsOf(const RenderArgs& a) {
  if (!a.state.empty() && !a.u.empty())
    throw std::invalid_argument("--state and --u exclude each other");
  if (a.side_by_side && a.state.empty() && a.u.empty()) {
    throw std::invalid_argument(
        "--side-by-side compares a feedforward (left) with zero feedforward (right): give it with "
        "--state or --u");
  }
  MotionOptions options;
  const std::size_t x = a.size.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument("");
    std::size_t used = 0;
    options.render.width = std::stoi(a.size.substr(0, x), &used);
    if (used != x) throw std::invalid_argument("");
    options.render.height = std::stoi(a.size.substr(x + 1), &used);
    if (used != a.size.size() - x - 1) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw std::invalid_argument("--size must be WxH, e.g. 640x480, got '" + a.size + "'");
  }
  if (a.quality != "fast" && a.quality != "high") {
    throw std::invalid_argument("--quality must be fast or high, got '" + a.quality + "'");
  }
  options.render.high_quality = a.quality == "high";
  options.render.camera = a.camera;
  options.fps = a.fps;
  options.side_by_side = a.side_by_side;
  options.label = a.u.empty() ? "learned feedforward" : "given feedforward (--u)";
  options.overlay = !a.no_overlay;
  options.ghost = !a.no_ghost;
  if (a.out.empty() && a.video.empty())
    throw std::invalid_argument("give --out DIR or --video FILE");
  if (a.mp4 && !a.video.empty())
    throw std::invalid_argument("--mp4 and --video exclude each other");
  options.video = a.mp4 ? a.out + "/motion.mp4" : a.video;
  options.frames = a.video.empty();
  if (!options.video.empty() && !FfmpegAvailable()) {
    std::fprintf(stderr,
                 "taskff render: ffmpeg not found, no video (the PNG frames are written)\n");
    options.video.clear();
    options.frames = true;
  }
  return options;
}

// Where the PNG frames go: --out, or beside the --video file (FILE's name + _frames) when
// ffmpeg is missing and no --out is given.
std::string FramesFolder(const RenderArgs& a) {
  if (!a.out.empty()) return a.out;
  std::filesystem::path v(a.video);
  return (v.parent_path() / (v.stem().string() + "_frames")).string();
}

int RunRender(const RenderArgs& a) {
  const MotionOptions options = RenderOptionsOf(a);
  std::unique_ptr<ArmPlant> arm;
  std::unique_ptr<Learner> learner;
  if (!a.state.empty()) {
    SavedLearner saved = LoadSavedLearner(a.state, DefaultCacheDir());
    const ArmPlant* plant = RenderableArm(*saved.plant);
    if (plant == nullptr) {
      throw std::invalid_argument("state file '" + a.state + "' is of a '" + saved.plant->name() +
                                  "' plant, not the arm: nothing to render");
    }
    arm = std::make_unique<ArmPlant>(*plant);
    learner = std::move(saved.learner);
  } else {
    ArmOptions arm_options;
    arm_options.model_path = a.model;
    arm = std::make_unique<ArmPlant>(arm_options);
  }
  const Eigen::VectorXd p = a.task.empty() ? arm->TestMotion() : ToVector(a.task);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(arm->nu());
  if (learner) {
    if (p.size() != learner->np()) {
      throw std::invalid_argument("--task has " + std::to_string(p.size()) +
                                  " values, the learner expects " + std::to_string(learner->np()));
    }
    u = learner->Predict(p);
  }
  if (!a.u.empty()) u = ToVector(a.u);
  const std::string out = FramesFolder(a);
  if (!a.state.empty() && options.frames) RefuseOutputOverInputs("render", out, {a.state});
  const MotionStats s = RenderMotion(*arm, p, u, out, options);
  std::printf("%d frames %dx%d at %g fps in %s (%s, %s)\n", s.frames, options.render.width,
              options.render.height, options.fps,
              options.frames ? out.c_str() : options.video.c_str(), a.quality.c_str(),
              s.backend.c_str());
  std::printf(
      "  %.1f frames/s end to end; per frame: render %.2f ms, read-back %.2f ms, encode %.2f ms "
      "(other thread)\n",
      s.frames / s.total_s, 1e3 * s.render_s / s.frames, 1e3 * s.read_s / s.frames,
      1e3 * s.encode_s / s.frames);
  if (!s.video.empty()) std::printf("  %s\n", s.video.c_str());
  return kExitOk;
}

class Render final : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    RenderArgs* a = &args_;
    CLI::App* r =
        app.add_subcommand("render", "Render one task's motion to a numbered PNG sequence.");
    r->add_option("--task", a->task,
                  "Task parameters, in radians (the papers' arm: p1,p2,p3; default: the arm's "
                  "test motion)")
        ->delimiter(',');
    r->add_option("--model", a->model, "MJCF model file of the arm (without --state)")
        ->capture_default_str();
    r->add_option("--state", a->state, "Feedforward from a saved learner (learner_state.json)");
    r->add_option("--u", a->u, "Explicit feedforward weights U")->delimiter(',');
    r->add_option("--out", a->out,
                  "Output folder for frame_00000.png, ... (with --video: only where ffmpeg is "
                  "missing; default FILE's name + _frames)");
    r->add_option("--size", a->size, "Frame size WxH")->capture_default_str();
    r->add_option("--fps", a->fps, "Frames per second")->capture_default_str();
    r->add_option("--quality", a->quality,
                  "fast (no multisampling, small shadow map) or high (4x MSAA)")
        ->capture_default_str();
    r->add_option("--camera", a->camera, "oblique or top")->capture_default_str();
    r->add_flag("--side-by-side", a->side_by_side,
                "Learned (left) and zero feedforward (right) in one frame");
    r->add_flag("--no-overlay", a->no_overlay, "No time and task text");
    r->add_flag("--no-ghost", a->no_ghost, "No translucent goal pose");
    r->add_option("--video", a->video,
                  "Pipe the frames to ffmpeg into this MP4 (H.264, yuv420p) instead of PNGs; "
                  "where ffmpeg is missing, a notice and the PNG frames");
    r->add_flag("--mp4", a->mp4, "The PNG frames and OUT/motion.mp4 (where ffmpeg is installed)");
    return r;
  }
  int Run() override { return RunRender(args_); }

 private:
  RenderArgs args_;
};
#else
// Built without the render library: the subcommand says so.
class Render final : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    CLI::App* r = app.add_subcommand("render", "Not built here (TASKFF_BUILD_RENDER=OFF).");
    r->allow_extras();
    return r;
  }
  int Run() override {
    std::fprintf(stderr, "taskff: render is not built here (TASKFF_BUILD_RENDER=OFF)\n");
    return kExitBadInput;
  }
};
#endif

}  // namespace

std::unique_ptr<Command> RenderCommand() { return std::make_unique<Render>(); }

}  // namespace taskff::cli
