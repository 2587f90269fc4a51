#include "src/rendering/renderer.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace taskff {

const ArmPlant* RenderableArm(const Plant& plant) { return dynamic_cast<const ArmPlant*>(&plant); }

namespace {

// Points on a ring around each joint and the tip, in the plane of motion (normal to the
// hinge axes), at the rotors' radius (0.16 m) and a little more: what must be in the frame
// of a pose.
void AddRings(const std::vector<Eigen::Vector3d>& joints, const Eigen::Vector3d& axis,
              std::vector<Eigen::Vector3d>* points) {
  constexpr double kRadius = 0.18;
  // x projected onto the plane (exactly x for the papers' axis z), and the normal's cross.
  const Eigen::Vector3d x =
      std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = (x - axis.dot(x) * axis).normalized(), e2 = axis.cross(e1);
  for (const Eigen::Vector3d& c : joints) {
    for (int k = 0; k < 8; ++k) {
      const double a = k * M_PI / 4;
      points->push_back(c + kRadius * (std::cos(a) * e1 + std::sin(a) * e2));
    }
  }
}

// The joints and tip of every pose on a grid over the task box's joint ranges (each
// joint's range over the starts and the goals), the arm at rest (γ = q), with a ring of
// points around each at the rotors' radius: what a camera fitted to the reach must see.
// The grid has kSteps + 1 angles per joint for two links (9 × 9), fewer for more, about
// 5000 poses in all.
std::vector<Eigen::Vector3d> ReachPoints(const ArmPlant& plant, ArmRenderer* renderer) {
  const TaskBox& box = plant.task_box();
  const int n = plant.links();
  Eigen::VectorXd lo = plant.Start(box.lower()).cwiseMin(plant.Goal(box.lower()));
  Eigen::VectorXd hi = plant.Start(box.upper()).cwiseMax(plant.Goal(box.upper()));
  lo = lo.cwiseMin(plant.Start(box.upper())).cwiseMin(plant.Goal(box.upper()));
  hi = hi.cwiseMax(plant.Start(box.lower())).cwiseMax(plant.Goal(box.lower()));
  const int steps = n <= 2 ? 8 : std::max(1, static_cast<int>(std::pow(5000.0, 1.0 / n)) - 1);
  std::vector<Eigen::Vector3d> points;
  std::vector<int> index(static_cast<std::size_t>(n), 0);  // the odometer, joint 1 slowest
  for (bool more = true; more;) {
    std::vector<double> q(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) q[i] = lo[i] + (hi[i] - lo[i]) * index[i] / steps;
    AddRings(renderer->LinkPoints(ArmPose::AtRest(q)), renderer->axis(), &points);
    more = false;
    for (int i = n; i-- > 0 && !more;) {
      if (++index[i] <= steps)
        more = true;
      else
        index[i] = 0;
    }
  }
  return points;
}

}  // namespace

void RenderOptions::Check() const {
  std::ostringstream os;
  if (width < 1 || height < 1)
    os << "frame size must be positive, got " << width << "x" << height;
  else if (width > 8192 || height > 8192)
    os << "frame size at most 8192x8192, got " << width << "x" << height;
  else if (camera != "oblique" && camera != "top")
    os << "camera must be oblique or top, got '" << camera << "'";
  if (!os.str().empty()) throw std::invalid_argument(os.str());
}

ArmRenderer::ArmRenderer(const ArmPlant& plant, const RenderOptions& options) : options_(options) {
  options_.Check();
  gl_ = GlContext::Create(options_.width, options_.height);
  model_ = CopyMujocoModel(plant.model());
  mjModel* m = model_.get();
  // The off-screen buffer must hold the frame: raise it if the model's is smaller.
  m->vis.global.offwidth = std::max(m->vis.global.offwidth, options_.width);
  m->vis.global.offheight = std::max(m->vis.global.offheight, options_.height);
  m->vis.quality.offsamples = options_.high_quality ? 4 : 0;
  m->vis.quality.shadowsize = options_.high_quality ? 1024 : 512;
  if (!options_.high_quality) {  // coarser tessellation of the cylinders and spheres
    m->vis.quality.numslices = 12;
    m->vis.quality.numstacks = 6;
    m->vis.quality.numquads = 1;
  }
  data_.reset(mj_makeData(m));
  ghost_.reset(mj_makeData(m));
  camera_id_ = mj_name2id(m, mjOBJ_CAMERA, options_.camera.c_str());
  if (camera_id_ < 0) throw std::runtime_error("model has no camera '" + options_.camera + "'");
  arm_ = plant.structure();                         // the copy's addresses are the plant model's
  const int q1 = mj_name2id(m, mjOBJ_JOINT, "q1");  // the hinges' axis: the first's, in the world
  mj_kinematics(m, data_.get());
  axis_ = Eigen::Vector3d(data_->xaxis + 3 * q1);

  reach_ = ReachPoints(plant, this);
  mjv_defaultCamera(&camera_);
  camera_.type = mjCAMERA_FIXED;
  camera_.fixedcamid = camera_id_;
  mjv_defaultOption(&vopt_);
  mjv_defaultScene(&scene_);
  mjv_makeScene(m, &scene_, 1000);
  scene_made_ = true;
  // Shadows, the floor's reflection and the skybox each cost another pass in software
  // GL: fast has none; high has shadows (and 4× multisampling) but no reflection (it
  // alone halves the frame rate) and no skybox (−15 %).
  scene_.flags[mjRND_SHADOW] = options_.high_quality ? 1 : 0;
  scene_.flags[mjRND_REFLECTION] = 0;
  scene_.flags[mjRND_SKYBOX] = 0;
  finish_ = reinterpret_cast<void (*)()>(gl_->GetProcAddress("glFinish"));
  if (finish_ == nullptr) throw std::runtime_error("the OpenGL context has no glFinish");
  mjr_defaultContext(&context_);
  mjr_makeContext(m, &context_, mjFONTSCALE_150);
  context_made_ = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN) {
    throw std::runtime_error("MuJoCo's off-screen buffer is not available in this OpenGL context");
  }
  if (context_.offWidth < options_.width || context_.offHeight < options_.height) {
    std::ostringstream os;
    os << "off-screen buffer is " << context_.offWidth << "x" << context_.offHeight
       << ", smaller than the frame " << options_.width << "x" << options_.height;
    throw std::runtime_error(os.str());
  }
}

ArmRenderer::~ArmRenderer() {
  if (context_made_) mjr_freeContext(&context_);
  if (scene_made_) mjv_freeScene(&scene_);
  ghost_.reset();
  data_.reset();
  model_.reset();
  gl_.reset();
}

void ArmRenderer::SetPose(mjData* d, const ArmPose& pose) const {
  if (static_cast<int>(pose.q.size()) != arm_.links ||
      static_cast<int>(pose.gamma.size()) != arm_.links) {
    throw std::invalid_argument("a pose of " + std::to_string(pose.q.size()) +
                                " joints for an arm of " + std::to_string(arm_.links));
  }
  const auto at = [](const std::vector<double>& v, int i, double otherwise) {
    return static_cast<std::size_t>(i) < v.size() ? v[static_cast<std::size_t>(i)] : otherwise;
  };
  for (int i = 0; i < arm_.links; ++i) {
    d->qpos[arm_.qadr[i]] = pose.q[i];
    d->qpos[arm_.gadr[i]] = pose.gamma[i];
    if (arm_.gearadr[i] >= 0) d->qpos[arm_.gearadr[i]] = at(pose.gear, i, pose.gamma[i]);
    if (arm_.fadr[i] >= 0) d->qpos[arm_.fadr[i]] = at(pose.flex, i, 0.0);
  }
  mj_kinematics(model_.get(), d);
  mj_camlight(model_.get(), d);
}

void ArmRenderer::FitTo(const std::vector<ArmPose>& poses) {
  reach_.clear();
  for (const ArmPose& pose : poses) AddRings(LinkPoints(pose), axis_, &reach_);
  fitted_aspect_ = 0;
}

void ArmRenderer::FitCamera(double aspect) {
  if (aspect == fitted_aspect_) return;
  fitted_aspect_ = aspect;
  mjModel* m = model_.get();
  double mat[9];
  mju_quat2Mat(mat, m->cam_quat + 4 * camera_id_);  // the camera's axes in the world
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r(mat);
  const Eigen::Vector3d right = r.col(0), up = r.col(1), back = r.col(2);
  const double ty = std::tan(m->cam_fovy[camera_id_] * M_PI / 360.0), tx = ty * aspect;
  // The reach in normalized image coordinates (−1 … 1) must fill x ∈ [−1, 1] and
  // y ∈ [−1, 1 − 2·kTop] (the top kTop of the frame is left to the overlay text), inside a
  // margin. Start from the model's camera and correct: shift across the view to centre
  // the reach's projection, move along it to scale it; a perspective view converges in a
  // few rounds.
  constexpr double kMargin = 1.06, kTop = 0.12;
  Eigen::Vector3d position(m->cam_pos + 3 * camera_id_);
  for (int round = 0; round < 8; ++round) {
    Eigen::Vector2d lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
    double depth = 0;
    for (const Eigen::Vector3d& p : reach_) {
      const Eigen::Vector3d d = p - position;
      const double z = std::max(-d.dot(back), 1e-3);
      const Eigen::Vector2d v(d.dot(right) / (z * tx), d.dot(up) / (z * ty));
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
      depth += z / reach_.size();
    }
    const Eigen::Vector2d centre = (lo + hi) / 2, half = (hi - lo) / 2;
    const double scale = kMargin * std::max(half.x(), half.y() / (1 - kTop));
    position += right * centre.x() * depth * tx + up * (centre.y() + kTop * scale) * depth * ty;
    position += back * (scale - 1) * depth;
  }
  for (int i = 0; i < 3; ++i) m->cam_pos[3 * camera_id_ + i] = position[i];
}

void ArmRenderer::Draw(const ArmPose& pose, const ArmPose* ghost, const std::string& overlay, int x,
                       int w) {
  mjModel* m = model_.get();
  FitCamera(static_cast<double>(w) / options_.height);
  SetPose(data_.get(), pose);
  mjv_updateScene(m, data_.get(), &vopt_, nullptr, &camera_, mjCAT_ALL, &scene_);
  if (ghost != nullptr) {
    SetPose(ghost_.get(), *ghost);
    const int first = scene_.ngeom;
    mjv_addGeoms(m, ghost_.get(), &vopt_, nullptr, mjCAT_DYNAMIC, &scene_);
    for (int i = first; i < scene_.ngeom; ++i) {
      scene_.geoms[i].rgba[3] = 0.25f;
      scene_.geoms[i].transparent = 1;
    }
  }
  const mjrRect viewport = {x, 0, w, options_.height};
  mjr_render(viewport, &scene_, &context_);
  if (!overlay.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, FitText(overlay, w).c_str(), nullptr,
                &context_);
  }
}

namespace {

// The words of a line of text, split at spaces outside brackets: "goal [70, 105] deg" is
// "goal", "[70, 105]", "deg", so that a wrapped line never splits a vector.
std::vector<std::string> Words(const std::string& line) {
  std::vector<std::string> words(1);
  int depth = 0;
  for (char c : line) {
    depth += (c == '[') - (c == ']');
    if (c == ' ' && depth <= 0) {
      if (!words.back().empty()) words.emplace_back();
    } else {
      words.back() += c;
    }
  }
  if (words.back().empty()) words.pop_back();
  return words;
}

}  // namespace

int ArmRenderer::TextWidth(const std::string& line) const {
  int width = 0;
  for (unsigned char c : line)
    width += c < 127 ? context_.charWidth[c] : context_.charWidth[static_cast<int>('m')];
  return width;
}

std::string ArmRenderer::FitText(const std::string& text, int w) const {
  const int room = w - 2 * context_.charHeight / 3;  // mjr_overlay's margin, on both sides
  std::string out, line;
  auto flush = [&] {
    out += (out.empty() ? "" : "\n") + line;
    line.clear();
  };
  std::stringstream lines(text);
  for (std::string input; std::getline(lines, input);) {
    if (TextWidth(input) <= room) {  // as written, spaces and all
      line = input;
      flush();
      continue;
    }
    for (const std::string& word : Words(input)) {
      if (!line.empty() && TextWidth(line + " " + word) > room) flush();
      line += (line.empty() ? "" : " ") + word;
    }
    flush();
  }
  return out;
}

void ArmRenderer::Read(std::vector<unsigned char>* rgb) {
  rgb->resize(static_cast<std::size_t>(options_.width) * options_.height * 3);
  const mjrRect viewport = {0, 0, options_.width, options_.height};
  mjr_readPixels(rgb->data(), nullptr, viewport, &context_);
}

void ArmRenderer::Finish() { finish_(); }

void ArmRenderer::Render(const ArmPose& pose, const ArmPose* ghost, const std::string& overlay,
                         std::vector<unsigned char>* rgb) {
  Draw(pose, ghost, overlay, 0, options_.width);
  Read(rgb);
}

std::vector<Eigen::Vector3d> ArmRenderer::LinkPoints(const ArmPose& pose) {
  SetPose(data_.get(), pose);
  std::vector<Eigen::Vector3d> points;
  const auto position = [&](int body) {
    return Eigen::Vector3d(data_->xpos[3 * body], data_->xpos[3 * body + 1],
                           data_->xpos[3 * body + 2]);
  };
  for (const int body : arm_.link_body) points.push_back(position(body));
  if (arm_.payload_body >= 0) {
    points.push_back(position(arm_.payload_body));
  } else {  // no payload body: the far end of the last link's geoms
    const int last = arm_.link_body.back();
    const mjModel* m = model_.get();
    Eigen::Vector3d tip = position(last);
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_bodyid[g] != last) continue;
      const Eigen::Vector3d centre(data_->geom_xpos + 3 * g);
      const Eigen::Vector3d end = 2 * centre - position(last);
      if ((end - position(last)).norm() > (tip - position(last)).norm()) tip = end;
    }
    points.push_back(tip);
  }
  return points;
}

Eigen::Vector2d ArmRenderer::Project(const ArmPose& pose, const Eigen::Vector3d& world) {
  FitCamera(static_cast<double>(options_.width) / options_.height);
  SetPose(data_.get(), pose);
  const Eigen::Vector3d c(data_->cam_xpos + 3 * camera_id_);
  // cam_xmat is row-major; its columns are the camera's x (right), y (up), z (back).
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r(data_->cam_xmat +
                                                                         9 * camera_id_);
  const Eigen::Vector3d v = r.transpose() * (world - c);
  const double t = std::tan(model_->cam_fovy[camera_id_] * M_PI / 360.0);
  const double aspect = static_cast<double>(options_.width) / options_.height;
  const double xn = v.x() / (-v.z() * t * aspect);
  const double yn = v.y() / (-v.z() * t);
  return Eigen::Vector2d((xn + 1) / 2 * options_.width, (1 - yn) / 2 * options_.height);
}

}  // namespace taskff
