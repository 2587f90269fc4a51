#include "src/rendering/render_motion.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "src/io/files.h"
#include "src/io/output_folder.h"
#include "src/io/text.h"
#include "src/rendering/video_pipe.h"

namespace taskff {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Frames handed from the renderer to the encoder thread; a small pool of buffers is
// recycled so no frame allocates after the first few.
// The sink writes frame `index` (width × height × 3 bytes, bottom-up): a PNG, the video
// pipe, or both.
class EncoderQueue {
 public:
  using Sink = std::function<void(int index, const unsigned char* rgb)>;
  EncoderQueue(int width, int height, Sink sink)
      : width_(width), height_(height), sink_(std::move(sink)), thread_([this] { Run(); }) {}
  ~EncoderQueue() { Finish(); }

  std::vector<unsigned char> Buffer() {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [this] { return !free_.empty() || allocated_ < 3; });
    if (free_.empty()) {
      ++allocated_;
      return std::vector<unsigned char>(static_cast<std::size_t>(width_) * height_ * 3);
    }
    std::vector<unsigned char> b = std::move(free_.back());
    free_.pop_back();
    return b;
  }
  void Push(int index, std::vector<unsigned char> frame) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      jobs_.push_back({index, std::move(frame)});
    }
    cv_.notify_all();
  }
  // Waits for every frame; rethrows the encoder's error.
  void Finish() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
    if (!error_.empty()) {
      const std::string e = error_;
      error_.clear();
      throw std::runtime_error(e);
    }
  }
  double encode_s() const { return encode_s_; }

 private:
  void Run() {
    while (true) {
      std::pair<int, std::vector<unsigned char>> job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [this] { return done_ || !jobs_.empty(); });
        if (jobs_.empty()) return;
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      const Clock::time_point t0 = Clock::now();
      try {
        if (error_.empty()) sink_(job.first, job.second.data());
      } catch (const std::exception& e) {
        error_ = e.what();
      }
      encode_s_ += Seconds(t0, Clock::now());
      {
        std::lock_guard<std::mutex> lock(mutex_);
        free_.push_back(std::move(job.second));
      }
      cv_.notify_all();
    }
  }

  int width_, height_;
  Sink sink_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::pair<int, std::vector<unsigned char>>> jobs_;
  std::vector<std::vector<unsigned char>> free_;
  int allocated_ = 0;
  bool done_ = false;
  std::string error_;
  double encode_s_ = 0;
  std::thread thread_;  // last: starts after the members it uses
};

// "p = [1.047, 1.833, 1.222] rad: start [0, 60] deg -> goal [70, 105] deg": the task as
// the program takes it (radians), and its joint angles in degrees.
std::string TaskText(const ArmPlant& plant, const Eigen::VectorXd& p) {
  const auto vector = [](const Eigen::VectorXd& q, double scale, const char* format) {
    std::string s = "[";
    char b[32];
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      std::snprintf(b, sizeof b, format, i ? ", " : "", q[i] * scale);
      s += b;
    }
    return s + "]";
  };
  const double deg = 180 / M_PI;
  return "p = " + vector(p, 1.0, "%s%.3f") + " rad: start " +
         vector(plant.Start(p), deg, "%s%.0f") + " deg -> goal " +
         vector(plant.Goal(p), deg, "%s%.0f") + " deg";
}

}  // namespace

std::vector<ArmPose> MotionPoses(const std::vector<const Trajectory*>& motions, const ArmPose& goal,
                                 double tf) {
  std::vector<ArmPose> poses = {goal};
  for (const Trajectory* motion : motions) {
    if (motion == nullptr) continue;
    for (double t = 0; t <= tf + 1e-9; t += 0.05) poses.push_back(PoseAt(*motion, t));
  }
  return poses;
}

ArmPose GoalPose(const ArmPlant& plant, const Eigen::VectorXd& p) {
  const Eigen::VectorXd nu = plant.Goal(p), hold = plant.GravityTorque(nu);
  ArmPose goal;
  for (int i = 0; i < plant.links(); ++i) {
    goal.q.push_back(nu[i]);
    goal.gamma.push_back(nu[i] + hold[i] / plant.physical().at(ArmValue::kStiffness,
                                                               static_cast<int>(i)));  // at rest
  }
  return goal;
}

ArmPose PoseAt(const Trajectory& trajectory, double t) {
  const std::size_t rows = trajectory.rows();
  std::vector<std::size_t> q, g;
  for (std::size_t j = 1; std::find(trajectory.columns.begin(), trajectory.columns.end(),
                                    "q" + std::to_string(j)) != trajectory.columns.end();
       ++j) {
    q.push_back(trajectory.column("q" + std::to_string(j)));
    g.push_back(trajectory.column("gamma" + std::to_string(j)));
  }
  const std::size_t ct = trajectory.column("t");
  const double h = trajectory.at(1, ct) - trajectory.at(0, ct);
  double x = t / h;
  if (x < 0) x = 0;
  if (x > rows - 1) x = static_cast<double>(rows - 1);
  const std::size_t i = std::min(rows - 2, static_cast<std::size_t>(x));
  const double w = x - i;
  auto lerp = [&](std::size_t c) {
    return (1 - w) * trajectory.at(i, c) + w * trajectory.at(i + 1, c);
  };
  ArmPose pose;
  for (std::size_t j = 0; j < q.size(); ++j) {
    pose.q.push_back(lerp(q[j]));
    pose.gamma.push_back(lerp(g[j]));
    // A passive joint recorded under its channel (gear<j>, flex<j>), where the arm has one.
    const auto passive = [&](const std::string& name, double otherwise) {
      const auto c = std::find(trajectory.columns.begin(), trajectory.columns.end(), name);
      return c == trajectory.columns.end()
                 ? otherwise
                 : lerp(static_cast<std::size_t>(c - trajectory.columns.begin()));
    };
    pose.gear.push_back(passive("gear" + std::to_string(j + 1), pose.gamma.back()));
    pose.flex.push_back(passive("flex" + std::to_string(j + 1), 0.0));
  }
  return pose;
}

namespace {

// frame_00000.png, …: the name of frame `index`.
std::string FrameName(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05d.png", index);
  return name;
}

void CheckMotionOptions(const MotionOptions& options) {
  if (!(options.fps > 0) || !std::isfinite(options.fps) || options.fps > 10000) {
    std::ostringstream os;
    os << "fps must be in (0, 10000], got " << options.fps;
    throw std::invalid_argument(os.str());
  }
  options.render.Check();
  if (options.side_by_side && options.render.width < 2)
    throw std::invalid_argument("side by side needs a width ≥ 2");
}

}  // namespace

namespace {

// The overlay of panel i of n at time t: one panel has the time and the task; side by
// side, the first has its label and the time, the last its label and the task (the
// middle ones their label).
std::string PanelText(const std::vector<MotionPanel>& panels, std::size_t i, double t,
                      double motion_time, const std::string& task) {
  char time[64];
  if (panels.size() == 1) {
    std::snprintf(time, sizeof time, "t = %.2f s%s\n", t, t >= motion_time ? "  (after T)" : "");
    return time + task;
  }
  std::snprintf(time, sizeof time, "\nt = %.2f s", t);
  if (i == 0) return panels[i].label + time;
  return panels[i].label + (i + 1 == panels.size() ? "\n" + task : "");
}

}  // namespace

MotionStats RenderMotion(const ArmPlant& plant, const Eigen::VectorXd& p, const Eigen::VectorXd& u,
                         const std::string& out_dir, const MotionOptions& options) {
  std::vector<MotionPanel> panels = {{options.label, u}};
  if (options.side_by_side)
    panels.push_back({"zero feedforward", Eigen::VectorXd::Zero(plant.nu())});
  return RenderMotionPanels(plant, p, panels, out_dir, options);
}

namespace {

// The render's folder, claimed and cleared, owning its frames (and the video, if inside it).
void ClaimFrames(const std::string& out_dir, const MotionOptions& options, int frames,
                 std::optional<OutputFolder>* folder) {
  if (!options.frames) return;
  folder->emplace(out_dir, OutputKind::kRender);
  (*folder)->Clear();  // an earlier render's frames: what is left is this render's
  std::vector<std::string> own;
  for (int f = 0; f < frames; ++f) own.push_back(FrameName(f));
  const std::filesystem::path video(options.video);
  if (!options.video.empty() && PathWithin(video.parent_path().string(), out_dir) &&
      PathWithin(out_dir, video.parent_path().string()))
    own.push_back(video.filename().string());
  (*folder)->Own(own);
}

// Every panel's motion, noise-free; a diverged one is refused, naming its feedforward.
std::vector<Trajectory> PanelMotions(const ArmPlant& plant, const Eigen::VectorXd& p,
                                     const std::vector<MotionPanel>& panels) {
  std::unique_ptr<Plant> sim = plant.Clone();
  sim->SetMeasurementNoise(0.0, 0);
  std::vector<Trajectory> motions(panels.size());
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const TaskResult r = sim->Run(p, panels[i].u, &motions[i]);
    if (!r.ok())
      throw std::invalid_argument("the task diverged, nothing to render (feedforward '" +
                                  panels[i].label + "'): " + r.message);
  }
  return motions;
}

// Every frame of the panels' motions, drawn, read back and handed to the PNG and video
// encoders; their times into *stats.
void RenderFrames(const ArmPlant& plant, const Eigen::VectorXd& p,
                  const std::vector<MotionPanel>& panels, const std::vector<Trajectory>& motions,
                  const std::string& out_dir, const MotionOptions& options, MotionStats* stats) {
  const int w = options.render.width, n = static_cast<int>(panels.size());
  const double tf = plant.options().motion_time + plant.options().observe_time;
  ArmRenderer renderer(plant, options.render);
  stats->backend = renderer.backend();
  const ArmPose goal = GoalPose(plant, p);
  std::vector<const Trajectory*> shown;
  for (const Trajectory& m : motions) shown.push_back(&m);
  renderer.FitTo(MotionPoses(shown, goal, tf));
  const std::string task = TaskText(plant, p);
  std::unique_ptr<VideoPipe> video;
  if (!options.video.empty())
    video = std::make_unique<VideoPipe>(options.video, options.render.width, options.render.height,
                                        options.fps);
  const auto sink = [&](int index, const unsigned char* rgb) {
    if (options.frames)
      WritePngBottomUp(out_dir + "/" + FrameName(index), rgb, options.render.width,
                       options.render.height, options.png);
    if (video) video->Write(rgb);
  };
  EncoderQueue encoder(options.render.width, options.render.height, sink);
  for (int f = 0; f < stats->frames; ++f) {
    const double t = f / options.fps;
    std::vector<unsigned char> frame = encoder.Buffer();
    const Clock::time_point t0 = Clock::now();
    for (int i = 0; i < n; ++i) {  // panel i: [i·w/n, (i+1)·w/n)
      const std::string text =
          options.overlay ? PanelText(panels, i, t, plant.options().motion_time, task) : "";
      renderer.Draw(PoseAt(motions[i], t), options.ghost ? &goal : nullptr, text, i * w / n,
                    (i + 1) * w / n - i * w / n);
    }
    renderer.Finish();
    const Clock::time_point t1 = Clock::now();
    renderer.Read(&frame);
    stats->render_s += Seconds(t0, t1);
    stats->read_s += Seconds(t1, Clock::now());
    encoder.Push(f, std::move(frame));
  }
  encoder.Finish();
  stats->encode_s = encoder.encode_s();
  if (video) {
    video->Finish();
    stats->video = options.video;
  }
}

}  // namespace

MotionStats RenderMotionPanels(const ArmPlant& plant, const Eigen::VectorXd& p,
                               const std::vector<MotionPanel>& panels, const std::string& out_dir,
                               const MotionOptions& options) {
  CheckMotionOptions(options);
  const int w = options.render.width, n = static_cast<int>(panels.size());
  if (n < 1 || n > 8 || w < n)
    throw std::invalid_argument("1 to 8 panels, each at least a pixel wide: " + std::to_string(n) +
                                " panels in a width of " + std::to_string(w));
  const Clock::time_point start = Clock::now();
  MotionStats stats;
  const double tf = plant.options().motion_time + plant.options().observe_time;
  stats.frames = static_cast<int>(std::floor(tf * options.fps + 1e-9)) + 1;
  if (stats.frames > kMaxFrames) {
    throw std::invalid_argument("fps " + FormatDouble(options.fps) + " over a motion of " +
                                FormatDouble(tf) + " s is " + std::to_string(stats.frames) +
                                " frames, more than the limit of " + std::to_string(kMaxFrames));
  }
  std::optional<OutputFolder> folder;  // one writer, and only a render's folder
  ClaimFrames(out_dir, options, stats.frames, &folder);
  const std::vector<Trajectory> motions = PanelMotions(plant, p, panels);
  stats.simulate_s = Seconds(start, Clock::now());

  RenderFrames(plant, p, panels, motions, out_dir, options, &stats);
  if (folder) folder->Seal();
  stats.total_s = Seconds(start, Clock::now());
  return stats;
}

int RenderMotionStrip(const ArmPlant& plant, const Eigen::VectorXd& p,
                      const std::vector<StripRow>& rows, const std::string& path,
                      const StripOptions& options) {
  options.render.Check();
  if (!(options.every > 0) || !std::isfinite(options.every)) {
    throw std::invalid_argument("strip: the time between frames must be positive");
  }
  if (rows.empty() || rows.size() > 16)
    throw std::invalid_argument("strip: 1 to 16 rows, got " + std::to_string(rows.size()));
  const double tf = plant.options().motion_time + plant.options().observe_time;
  const int columns = static_cast<int>(std::floor(tf / options.every + 1e-9)) + 1;
  const int w = options.render.width, h = options.render.height, n = static_cast<int>(rows.size());
  ArmRenderer renderer(plant, options.render);
  const ArmPose goal = GoalPose(plant, p);
  std::vector<const Trajectory*> motions;
  for (const StripRow& row : rows) motions.push_back(row.motion);
  renderer.FitTo(MotionPoses(motions, goal, tf));
  std::vector<unsigned char> sheet(static_cast<std::size_t>(columns) * w * n * h * 3), cell;
  for (int row = 0; row < n; ++row) {
    for (int c = 0; c < columns; ++c) {
      const double t = c * options.every;
      // The row's label and the time on one line in the first cell (two lines drew the
      // time's box over the arm), the time alone in the others.
      char time[32];
      std::snprintf(time, sizeof time, "t = %.2f s", t);
      const std::string text = (c > 0 ? "" : rows[row].label + "   ") + time;
      renderer.Render(PoseAt(*rows[row].motion, t), &goal, text, &cell);
      const int y0 = (n - 1 - row) * h;  // bottom-up: the first row is on top
      for (int y = 0; y < h; ++y) {
        std::copy_n(&cell[static_cast<std::size_t>(y) * w * 3], w * 3,
                    &sheet[(static_cast<std::size_t>(y0 + y) * columns * w +
                            static_cast<std::size_t>(c) * w) *
                           3]);
      }
    }
  }
  WritePngBottomUp(path, sheet.data(), columns * w, n * h, options.png);
  return columns;
}

}  // namespace taskff

namespace taskff {

bool WriteRunStrip(const Plant& plant, const std::string& dir) {
  const std::optional<Eigen::VectorXd> test = plant.test_motion();
  const ArmPlant* arm = RenderableArm(plant);
  if (!test || arm == nullptr) return false;  // nothing recorded, or nothing to draw it with
  const Trajectory learned = ReadTrajectoryCsv(dir + "/test_motion_learned.csv");
  const Trajectory zero = ReadTrajectoryCsv(dir + "/test_motion_zero.csv");
  RenderMotionStrip(*arm, *test, {{"learned", &learned}, {"zero feedforward", &zero}},
                    dir + "/motion_strip.png");
  return true;
}

void TryWriteRunStrip(const Plant& plant, const std::string& dir, const std::string& who) {
  try {
    WriteRunStrip(plant, dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: no motion_strip.png: %s\n", who.c_str(), e.what());
  }
}

}  // namespace taskff
