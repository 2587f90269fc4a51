// The rendering layer (src/rendering/, taskff_render): OpenGL contexts (OSMesa, EGL),
// the arm's renderer, PNG frames, motions and strips; above plants, below nothing but
// the program.
//
// Off-screen rendering of the flexible arm with MuJoCo's renderer (SPEC §1).
//
// Lifetimes are paired and freed in reverse order: GL context → model copy → mjData →
// mjvScene → mjrContext. The model's off-screen buffer is raised to the requested size
// if it is smaller; the buffer in use is checked after mjr_setBuffer, not assumed.
// Quality: "fast" — no multisampling, a 512 shadow map; "high" — 4× multisampling and
// a 1024 shadow map, no floor reflection. Frames come back as RGB8 rows bottom-up, as OpenGL reads
// them.
//
// The camera is fitted to the arm's reach: the model's camera (oblique or top) keeps its
// direction and field of view, and is moved along its view axis and across it so that
// the poses to be shown, with the rotors and a margin, fill the viewport being drawn
// below the overlay's band (for its aspect: a half-width panel is fitted on its own).
// The poses: those given to FitTo (a motion's, every row of a strip's), else every pose
// of the task box (the shoulder from 0 over the goals' range, the elbow over the start
// and goal range).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "src/plants/arm_plant.h"
#include "src/plants/mujoco_util.h"
#include "src/rendering/gl_context.h"

namespace taskff {

struct RenderOptions {
  int width = 640;
  int height = 480;
  bool high_quality = false;
  std::string camera = "oblique";  // a camera of the model: "oblique" or "top"
  /// Throws std::invalid_argument naming the option and value.
  void Check() const;
};

/// Arm pose: joint angles q1 … qN and rotor angles γ1 … γN.
struct ArmPose {
  std::vector<double> q;
  std::vector<double> gamma;
  /// The passive joints (SPEC §11) per link, where the arm has them (empty: 0, and a gear at
  /// its rotor's angle).
  std::vector<double> gear = {}, flex = {};
  /// At rest: γ = q.
  static ArmPose AtRest(std::vector<double> q) { return {q, q}; }
};

/// What a plant renders as: the renderer draws the MuJoCo arm (its joints q1 … qN and
/// rotors γ1 … γN), so a plant that is the arm renders as itself; any other plant has
/// nothing to draw (nullptr). The one place that asks a plant what it is.
const ArmPlant* RenderableArm(const Plant& plant);

class ArmRenderer {
 public:
  ArmRenderer(const ArmPlant& plant, const RenderOptions& options);
  ~ArmRenderer();
  ArmRenderer(const ArmRenderer&) = delete;
  ArmRenderer& operator=(const ArmRenderer&) = delete;

  int width() const { return options_.width; }
  int height() const { return options_.height; }
  const char* backend() const { return gl_->backend(); }

  /// Draws `pose` into the viewport [x, x + w) × [0, height) of the frame; `ghost`
  /// (optional) is the goal pose, drawn translucent; `overlay` (optional) is text in
  /// the top-left corner, wrapped to fit the viewport (FitText).
  void Draw(const ArmPose& pose, const ArmPose* ghost, const std::string& overlay, int x, int w);
  /// Overlay text fitted to a viewport w pixels wide: each line wrapped at spaces so
  /// that it fits (a single word wider than the viewport stays whole on its own line).
  /// Draw applies it to every overlay.
  std::string FitText(const std::string& text, int w) const;
  /// Width in pixels of one line of overlay text.
  int TextWidth(const std::string& line) const;
  /// Renders one full-frame pose and reads it back (rgb: width·height·3, bottom-up).
  void Render(const ArmPose& pose, const ArmPose* ghost, const std::string& overlay,
              std::vector<unsigned char>* rgb);
  /// Reads the current frame back.
  void Read(std::vector<unsigned char>* rgb);
  /// Waits until OpenGL has drawn everything (software GL defers the rasterization
  /// to the read-back otherwise; this separates the two in timings).
  void Finish();

  /// Pixel (column, row from the top) of a world point, for the camera and a
  /// full-frame viewport, given the pose that was drawn.
  Eigen::Vector2d Project(const ArmPose& pose, const Eigen::Vector3d& world);
  /// Fits the camera to these poses (a motion's frames, its goal) instead of the task box.
  void FitTo(const std::vector<ArmPose>& poses);
  /// World positions of the joints (shoulder, elbow, …) and the tip for a pose.
  std::vector<Eigen::Vector3d> LinkPoints(const ArmPose& pose);
  int links() const { return arm_.links; }
  /// The hinges' axis in the world: the normal of the plane of motion.
  const Eigen::Vector3d& axis() const { return axis_; }

 private:
  void SetPose(mjData* d, const ArmPose& pose) const;
  // Moves the camera so that the reach fills a viewport of this aspect (width / height).
  void FitCamera(double aspect);

  RenderOptions options_;
  std::unique_ptr<GlContext> gl_;
  MjModelPtr model_;
  MjDataPtr data_;
  MjDataPtr ghost_;
  int camera_id_ = -1;
  ArmStructure arm_;  // the model's joints, rotors and links
  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitZ();
  std::vector<Eigen::Vector3d> reach_;  // points the camera must see: every pose's links
  double fitted_aspect_ = 0;
  mjvCamera camera_;
  mjvOption vopt_;
  mjvScene scene_;
  mjrContext context_;
  bool scene_made_ = false;
  bool context_made_ = false;
  void (*finish_)() = nullptr;
};

}  // namespace taskff
