// A task's motion rendered to a numbered PNG sequence (frame_00000.png, …) over
// [0, Tf] at a given frame rate: simulate with the feedforward, sample the recorded
// trajectory at the frame times (linear interpolation between integrator steps),
// render, read back, and encode on a second thread while the next frame renders.
// Options: learned and zero feedforward side by side, a text overlay (time, task),
// the goal pose as a translucent ghost, and a video: the frames piped to ffmpeg as they
// are rendered (video_pipe.h), with or without the PNGs.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "src/plants/arm_plant.h"
#include "src/rendering/png_writer.h"
#include "src/rendering/renderer.h"

namespace taskff {

/// The most frames one render writes (fps × the motion's duration, plus one): 100 000
/// frames of 640 × 480 are about 5 GB of PNGs.
inline constexpr int kMaxFrames = 100000;

struct MotionOptions {
  RenderOptions render;
  double fps = 30;
  bool side_by_side = false;                  // left: U, right: zero feedforward
  std::string label = "learned feedforward";  // what U is, on the left panel
  bool overlay = true;
  bool ghost = true;
  bool frames = true;  // the PNG sequence frame_00000.png, … in out_dir
  std::string video;   // an MP4 to pipe the frames into ("" = none); needs ffmpeg
  PngOptions png;
};

struct MotionStats {
  int frames = 0;
  double simulate_s = 0;
  double render_s = 0;  // scene update and mjr_render
  double read_s = 0;    // mjr_readPixels
  double encode_s = 0;  // libpng and the pipe to ffmpeg, on the encoder thread
  double total_s = 0;
  std::string video;    // path of the MP4, if one was made
  std::string backend;  // the GL backend that rendered ("osmesa", "egl")
};

/// Renders task p with feedforward u into out_dir (the PNGs, if options.frames) and
/// options.video. The frames' folder must be new, empty or a render's (output_folder.h):
/// an earlier render's frames are removed first, so that it holds this render's alone.
/// Throws std::invalid_argument for bad options (fps ≤ 0, size, an odd size for a video,
/// more than kMaxFrames frames), a folder that is not a render's or a diverged task,
/// std::runtime_error for an unwritable folder, a rendering failure or a failed ffmpeg
/// (no video is then left under its name).
MotionStats RenderMotion(const ArmPlant& plant, const Eigen::VectorXd& p, const Eigen::VectorXd& u,
                         const std::string& out_dir, const MotionOptions& options);

/// One panel of a frame: a feedforward and what it is ("learned", a learner's label).
struct MotionPanel {
  std::string label;
  Eigen::VectorXd u;
};
/// Task p with each panel's feedforward, the panels side by side in every frame (equal
/// widths, one camera fitted to every panel's motion), into out_dir and options.video as
/// RenderMotion does (which is this with one panel, or two with side_by_side: U and zero
/// feedforward). options.side_by_side and options.label are not used. 1 to 8 panels.
MotionStats RenderMotionPanels(const ArmPlant& plant, const Eigen::VectorXd& p,
                               const std::vector<MotionPanel>& panels, const std::string& out_dir,
                               const MotionOptions& options);

struct StripOptions {
  RenderOptions render{320, 240};  // one cell of the sheet
  double every = 0.25;             // seconds between columns
  PngOptions png;
};

/// One row of a strip: a recorded motion and what its feedforward is.
struct StripRow {
  std::string label;  // "learned", "zero feedforward", a learner's label
  const Trajectory* motion;
};
/// A contact sheet of task p, written to the PNG `path`: per row, frames at t = 0, every,
/// 2·every, … ≤ Tf of its recorded motion (the first row on top, e.g. learned above zero
/// feedforward); each cell is labelled with its time, the first of each row with its
/// label; one camera fitted to every row's motion. Returns the number of columns. Throws
/// like RenderMotion (and for no rows or more than 16).
int RenderMotionStrip(const ArmPlant& plant, const Eigen::VectorXd& p,
                      const std::vector<StripRow>& rows, const std::string& path,
                      const StripOptions& options = StripOptions());

/// A run's motion_strip.png in its folder `dir`: its test motion as recorded
/// (test_motion_learned.csv above test_motion_zero.csv). Returns false, drawing nothing,
/// for a plant that is not the arm or has no test motion. Throws like RenderMotionStrip
/// (and std::runtime_error for a missing recording).
bool WriteRunStrip(const Plant& plant, const std::string& dir);
/// The same as a picture, not a result: if it cannot be drawn, a one-line notice on stderr
/// says why ("WHO: no motion_strip.png: …") and nothing is thrown.
void TryWriteRunStrip(const Plant& plant, const std::string& dir, const std::string& who);
/// The goal pose of task p, at rest: q = ν, and γ where the springs hold the links
/// against gravity (γ = ν for a horizontal arm).
ArmPose GoalPose(const ArmPlant& plant, const Eigen::VectorXd& p);
/// The poses a camera is fitted to for these motions (null ones skipped): each every
/// 0.05 s over [0, tf], and the goal (ArmRenderer::FitTo).
std::vector<ArmPose> MotionPoses(const std::vector<const Trajectory*>& motions, const ArmPose& goal,
                                 double tf);
/// The pose at time t of a recorded arm trajectory (linear interpolation).
ArmPose PoseAt(const Trajectory& trajectory, double t);

}  // namespace taskff
