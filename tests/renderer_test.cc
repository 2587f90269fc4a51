// Rendering tests (CTest label "render"): pixels where the links must be, the frame
// sequence, determinism, rows the right way up, and bad input.
#include "src/rendering/renderer.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "src/rendering/render_motion.h"
#include "tests/test_util.h"

namespace taskff {
namespace renderer_test {
namespace {

struct Rgb {
  int r, g, b;
};

Rgb At(const std::vector<unsigned char>& top_down, int width, int col, int row) {
  const unsigned char* p = &top_down[(static_cast<std::size_t>(row) * width + col) * 3];
  return {p[0], p[1], p[2]};
}

std::string Dir(const std::string& name) {
  return testing_util::FreshTempDir("taskff_render_" + name);
}

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ArmPose Pose(double q1, double q2) { return ArmPose::AtRest({q1, q2}); }

TEST(Renderer, LinksAreWhereTheCameraProjectsThemAndTheRowsAreUpright) {
  ArmPlant plant;
  RenderOptions o;
  o.width = 320;
  o.height = 240;
  ArmRenderer renderer(plant, o);
  const ArmPose pose = Pose(0.3, 1.2);
  std::vector<unsigned char> rgb;
  renderer.Render(pose, nullptr, "", &rgb);
  const std::string png = Dir("pose") + ".png";
  WritePngBottomUp(png, rgb.data(), o.width, o.height);
  int w = 0, h = 0;
  const std::vector<unsigned char> image = ReadPng(png, &w, &h);  // top-down, as viewers show it
  ASSERT_EQ(w, 320);
  ASSERT_EQ(h, 240);
  const std::vector<Eigen::Vector3d> pts = renderer.LinkPoints(pose);
  // Link 1 (blue, 0.20 0.45 0.80) at 35 % and 65 % of shoulder → elbow; link 2
  // (orange, 0.90 0.50 0.15) likewise between elbow and tip.
  for (double s : {0.35, 0.65}) {
    const Eigen::Vector2d a = renderer.Project(pose, pts[0] + s * (pts[1] - pts[0]));
    const Rgb c1 = At(image, w, static_cast<int>(a.x()), static_cast<int>(a.y()));
    EXPECT_GT(c1.b, c1.r + 40) << "link 1 at " << a.transpose();
    EXPECT_GT(c1.b, c1.g) << "link 1 at " << a.transpose();
    const Eigen::Vector2d b = renderer.Project(pose, pts[1] + s * (pts[2] - pts[1]));
    const Rgb c2 = At(image, w, static_cast<int>(b.x()), static_cast<int>(b.y()));
    EXPECT_GT(c2.r, c2.b + 60) << "link 2 at " << b.transpose();
    EXPECT_GT(c2.r, c2.g) << "link 2 at " << b.transpose();
  }
  // Elsewhere: the grey floor (R ≈ G ≈ B) at a floor point far from the arm, and the
  // black background above the floor's far edge at the top of the image — so an image
  // written upside down (floor on top) fails here.
  const Eigen::Vector2d floor = renderer.Project(pose, Eigen::Vector3d(-1.2, -0.6, -0.3));
  const Rgb f = At(image, w, static_cast<int>(floor.x()), static_cast<int>(floor.y()));
  EXPECT_GT(f.r, 100);
  EXPECT_LT(std::abs(f.r - f.b), 30);
  const Rgb top = At(image, w, 5, 3);
  EXPECT_LT(top.r + top.g + top.b, 30) << "top-left pixel should be background";
  const Rgb bottom = At(image, w, w / 2, h - 3);
  EXPECT_GT(bottom.r, 100) << "bottom-middle pixel should be floor";
}

TEST(Renderer, AThreeLinkArmIsDrawnLinkByLinkAndItsMotionRendered) {
  ArmOptions options;
  options.model_path = TASKFF_SOURCE_DIR "/models/arm3.xml";
  const ArmPlant plant(options);
  RenderOptions o;
  o.width = 320;
  o.height = 240;
  ArmRenderer renderer(plant, o);
  const ArmPose pose = ArmPose::AtRest({0.2, 1.0, 1.2});
  std::vector<unsigned char> rgb;
  renderer.Render(pose, nullptr, "", &rgb);
  const std::string png = Dir("three") + ".png";
  WritePngBottomUp(png, rgb.data(), o.width, o.height);
  int w = 0, h = 0;
  const std::vector<unsigned char> image = ReadPng(png, &w, &h);
  const std::vector<Eigen::Vector3d> pts = renderer.LinkPoints(pose);
  ASSERT_EQ(pts.size(), 4u);                         // three joints and the tip
  EXPECT_NEAR((pts[3] - pts[2]).norm(), 0.5, 1e-9);  // the third link's length
  // Link 3 (green, 0.25 0.65 0.30) halfway between its joint and the tip.
  const Eigen::Vector2d c = renderer.Project(pose, 0.5 * (pts[2] + pts[3]));
  const Rgb link3 = At(image, w, static_cast<int>(c.x()), static_cast<int>(c.y()));
  EXPECT_GT(link3.g, link3.r + 40) << c.transpose();
  EXPECT_GT(link3.g, link3.b + 40) << c.transpose();
  // Its test motion as frames: every joint moves (the poses differ joint by joint).
  MotionOptions m;
  m.render = o;
  m.fps = 2;
  const MotionStats stats = RenderMotion(plant, plant.TestMotion(),
                                         Eigen::VectorXd::Zero(plant.nu()), Dir("three_frames"), m);
  EXPECT_EQ(stats.frames, 5);
}

TEST(Renderer, SequenceHasTheRightFramesInOrderAndIsDeterministic) {
  ArmPlant plant;
  MotionOptions o;
  o.render.width = 160;
  o.render.height = 120;
  o.fps = 10;
  o.overlay = false;
  o.ghost = false;
  const Eigen::VectorXd p = plant.TestMotion();
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(12, 2.0);
  const std::string a = Dir("seq_a"), b = Dir("seq_b");
  const MotionStats s = RenderMotion(plant, p, u, a, o);
  RenderMotion(plant, p, u, b, o);
  EXPECT_EQ(s.frames, 21);                                            // [0, Tf = 2] at 10 fps
  const std::vector<std::string> files = testing_util::EntriesOf(a);  // all but its marker
  for (const std::string& f : files) EXPECT_EQ(std::filesystem::path(f).extension(), ".png") << f;
  EXPECT_EQ(files.size(), 21u);
  for (int f = 0; f < 21; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%05d.png", f);
    ASSERT_TRUE(std::filesystem::exists(a + name)) << name;
    EXPECT_EQ(Bytes(a + name), Bytes(b + name)) << name;  // same inputs, identical files
  }
  // Order: frame k shows the pose at t = k / fps.
  Trajectory traj;
  plant.Clone()->Run(p, u, &traj);
  ArmRenderer renderer(plant, o.render);
  const double tf = plant.options().motion_time + plant.options().observe_time;
  renderer.FitTo(MotionPoses({&traj}, GoalPose(plant, p), tf));  // the sequence's camera
  for (int f : {0, 7, 20}) {
    std::vector<unsigned char> rgb;
    renderer.Render(PoseAt(traj, f / o.fps), nullptr, "", &rgb);
    const std::string direct = Dir("direct") + ".png";
    WritePngBottomUp(direct, rgb.data(), 160, 120, o.png);
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%05d.png", f);
    EXPECT_EQ(Bytes(direct), Bytes(a + name)) << "frame " << f;
  }
  EXPECT_NE(Bytes(a + "/frame_00000.png"), Bytes(a + "/frame_00020.png"));
}

TEST(Renderer, FramesLargerThanTheModelsBufferAreRendered) {
  ArmPlant plant;
  ASSERT_EQ(plant.model().vis.global.offwidth, 1920);
  RenderOptions o;
  o.width = 2000;  // wider than the model's 1920: the buffer is raised
  o.height = 100;
  ArmRenderer renderer(plant, o);
  std::vector<unsigned char> rgb;
  renderer.Render(Pose(0.0, 1.0), nullptr, "", &rgb);
  EXPECT_EQ(rgb.size(), 2000u * 100 * 3);
}

using testing_util::ErrorOf;

TEST(Renderer, BadInput) {
  ArmPlant plant;
  const Eigen::VectorXd p = plant.TestMotion(), u = Eigen::VectorXd::Zero(12);
  MotionOptions o;
  o.fps = 0;
  EXPECT_EQ(ErrorOf([&] { RenderMotion(plant, p, u, Dir("bad"), o); }),
            "fps must be in (0, 10000], got 0");
  o.fps = -5;
  EXPECT_EQ(ErrorOf([&] { RenderMotion(plant, p, u, Dir("bad"), o); }),
            "fps must be in (0, 10000], got -5");
  o.fps = 30;
  o.render.width = 0;
  EXPECT_EQ(ErrorOf([&] { RenderMotion(plant, p, u, Dir("bad"), o); }),
            "frame size must be positive, got 0x480");
  o.render.width = 640;
  o.render.height = -3;
  EXPECT_EQ(ErrorOf([&] { RenderMotion(plant, p, u, Dir("bad"), o); }),
            "frame size must be positive, got 640x-3");
  o.render.height = 480;
  EXPECT_NE(ErrorOf([&] {
              RenderMotion(plant, p, u, "/proc/taskff_frames", o);
            }).find("output folder '/proc/taskff_frames' cannot be written"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              RenderMotion(plant, p, Eigen::VectorXd::Constant(12, 1e300), Dir("bad"), o);
            }).find("the task diverged, nothing to render"),
            std::string::npos);
}

TEST(Renderer, NoHalfWrittenFrame) {
  std::vector<unsigned char> rgb(4 * 4 * 3, 128);
  const std::string dir = Dir("half");
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/frame_00000.png";
  // A directory in the way of the rename: the write fails and leaves no file named
  // like a frame, neither the frame nor its temporary.
  std::filesystem::create_directories(path);
  EXPECT_THROW(WritePngBottomUp(path, rgb.data(), 4, 4), std::runtime_error);
  EXPECT_TRUE(std::filesystem::is_directory(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST(Renderer, CommandRefusesAStateOfAnotherPlant) {
  const std::string out = Dir("cli_state");
  const auto run = testing_util::RunTaskffTool;
  auto r = run("run " TASKFF_SOURCE_DIR "/scenes/illustrative.json --out " + out +
               " --no-plots --set tasks.count=3 --set 'heldout.at=[]' --set heldout.count=2");
  ASSERT_EQ(r.first, 0) << r.second;
  r = run("render --state " + out + "/learner_state.json --out " + out + "/frames");
  EXPECT_EQ(r.first, 2);
  EXPECT_NE(r.second.find("is of a 'analytic' plant, not the arm"), std::string::npos) << r.second;
  r = run("render --out " + out + "/frames --size 640by480");
  EXPECT_EQ(r.first, 2);
  EXPECT_NE(r.second.find("--size must be WxH"), std::string::npos) << r.second;
  r = run("render --out " + out + "/frames2 --fps 5 --size 64x48 --u 1,2,3,4,5,6,7,8,9,10,11,12");
  EXPECT_EQ(r.first, 0) << r.second;
  EXPECT_TRUE(std::filesystem::exists(out + "/frames2/frame_00010.png"));
}

}  // namespace
}  // namespace renderer_test
}  // namespace taskff

namespace taskff {
namespace renderer_test {
namespace {

// The tests run on the backend this build was configured with, or the one
// TASKFF_GL_BACKEND names (tools/test.sh runs them again under EGL that way).
TEST(Renderer, RendersWithTheConfiguredBackend) {
  const char* env = std::getenv("TASKFF_GL_BACKEND");
  const std::string expected = env != nullptr && *env != '\0' ? env : TASKFF_GL_BACKEND_NAME;
  const ArmPlant plant;
  RenderOptions o;
  o.width = 32;
  o.height = 24;
  ArmRenderer renderer(plant, o);
  EXPECT_EQ(renderer.backend(), expected);
}

// The overlay is fitted to its viewport: at 640 × 480 side by side, the task line of the
// right panel (320 pixels) is wrapped, every word kept, every line inside the panel.
TEST(Renderer, OverlayTextIsWrappedToTheViewportWidth) {
  const ArmPlant plant;
  RenderOptions o;  // 640 × 480
  ArmRenderer renderer(plant, o);
  const std::string task = "zero feedforward\nstart [0, 60] deg -> goal [70, 105] deg";
  const int margin = 2 * 10;  // what mjr_overlay's margin could be at most, both sides
  ASSERT_GT(renderer.TextWidth("start [0, 60] deg -> goal [70, 105] deg"),
            320 - margin);  // the case at hand
  for (int width : {640, 320, 160}) {
    const std::string fitted = renderer.FitText(task, width);
    std::stringstream lines(fitted), words_in(task), words_out(fitted);
    EXPECT_EQ(fitted.find("[70,\n"), std::string::npos) << fitted;  // a vector stays on one line
    for (std::string line; std::getline(lines, line);) {
      EXPECT_LE(renderer.TextWidth(line), width - margin / 2) << width << ": '" << line << "'";
    }
    std::string a, b;
    while (words_in >> a) {
      ASSERT_TRUE(static_cast<bool>(words_out >> b)) << width;
      EXPECT_EQ(a, b) << width;
    }
    EXPECT_FALSE(static_cast<bool>(words_out >> b)) << width;
  }
  EXPECT_EQ(renderer.FitText("t = 1.50 s  (after T)", 640),
            "t = 1.50 s  (after T)");  // fits: as written
}

// The contact sheet: 2 rows × 9 columns (every 0.25 s over Tf = 2 s); a cell is exactly the
// frame of its trajectory at its time, learned on top.
TEST(Renderer, MotionStripHasTheFramesOfBothMotionsInPlace) {
  ArmPlant plant;
  const Eigen::VectorXd p = plant.TestMotion();
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(plant.nu(), 3.0);
  Trajectory learned, zero;
  plant.Run(p, u, &learned);
  plant.Run(p, Eigen::VectorXd::Zero(plant.nu()), &zero);
  StripOptions o;
  o.render.width = 64;
  o.render.height = 48;
  const std::string dir = Dir("strip");
  std::filesystem::create_directories(dir);
  ASSERT_EQ(RenderMotionStrip(plant, p, {{"learned", &learned}, {"zero feedforward", &zero}},
                              dir + "/strip.png", o),
            9);
  int width = 0, height = 0;
  const std::vector<unsigned char> sheet = ReadPng(dir + "/strip.png", &width, &height);
  ASSERT_EQ(width, 9 * 64);
  ASSERT_EQ(height, 2 * 48);
  ArmRenderer renderer(plant, o.render);
  ArmPose goal = Pose(p[2], p[1]);
  renderer.FitTo(MotionPoses({&learned, &zero}, goal,
                             plant.options().motion_time + plant.options().observe_time));
  auto cell_matches = [&](const Trajectory& t, int row, int col, const std::string& text) {
    std::vector<unsigned char> rgb;
    renderer.Render(PoseAt(t, 0.25 * col), &goal, text, &rgb);
    int mismatched = 0;
    for (int y = 0; y < 48; ++y) {  // rgb is bottom-up, the sheet top-down
      for (int x = 0; x < 64; ++x) {
        const unsigned char* a = &rgb[(static_cast<std::size_t>(47 - y) * 64 + x) * 3];
        const unsigned char* b =
            &sheet[(static_cast<std::size_t>(row * 48 + y) * width + col * 64 + x) * 3];
        mismatched += a[0] != b[0] || a[1] != b[1] || a[2] != b[2];
      }
    }
    return mismatched;
  };
  EXPECT_EQ(cell_matches(learned, 0, 4, "t = 1.00 s"), 0);
  EXPECT_EQ(cell_matches(zero, 1, 4, "t = 1.00 s"), 0);
  EXPECT_GT(cell_matches(zero, 0, 4, "t = 1.00 s"), 0);  // the rows differ: U = 3 moves the arm
}

// The camera fitted to a motion: every joint of every pose in the frame, below the
// overlay's band, and the motion filling it (the joints' centres span ≥ 70 % of the width
// or of the height below the band; the rest is the rotors' radius and the margin), for
// both cameras.
TEST(Renderer, TheCameraIsFittedToTheMotion) {
  ArmPlant plant;
  const Eigen::VectorXd p = plant.TestMotion();
  Trajectory zero;
  plant.Run(p, Eigen::VectorXd::Zero(plant.nu()), &zero);
  for (const char* camera : {"oblique", "top"}) {
    RenderOptions o;
    o.width = 320;
    o.height = 240;
    o.camera = camera;
    ArmRenderer renderer(plant, o);
    const std::vector<ArmPose> poses = MotionPoses({&zero}, GoalPose(plant, p), 2.0);
    renderer.FitTo(poses);
    Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
    for (const ArmPose& pose : poses) {
      for (const Eigen::Vector3d& joint : renderer.LinkPoints(pose)) {
        const Eigen::Vector2d px = renderer.Project(pose, joint);
        lo = lo.cwiseMin(px);
        hi = hi.cwiseMax(px);
      }
    }
    EXPECT_GE(lo.x(), 0) << camera;
    EXPECT_GE(lo.y(), 0.1 * o.height) << camera << ": under the overlay's band";
    EXPECT_LE(hi.x(), o.width) << camera;
    EXPECT_LE(hi.y(), o.height) << camera;
    const double fill =
        std::max((hi.x() - lo.x()) / o.width, (hi.y() - lo.y()) / (0.88 * o.height));
    EXPECT_GE(fill, 0.7) << camera << ": the joints span " << (hi - lo).transpose();
  }
}

TEST(Renderer, SideBySideNeedsAFeedforwardToCompare) {
  const auto r = testing_util::RunTaskffTool("render --side-by-side --out " + Dir("sbs"));
  EXPECT_EQ(r.first, 2);
  EXPECT_NE(r.second.find("--side-by-side compares a feedforward"), std::string::npos) << r.second;
}

// Every run of the arm draws motion_strip.png, and --no-plots draws none.
TEST(Renderer, RunWritesTheMotionStrip) {
  for (const bool plots : {true, false}) {
    const std::string out = Dir(plots ? "run_strip" : "run_nostrip");
    const auto r = testing_util::RunTaskffTool(
        "run " TASKFF_SOURCE_DIR "/scenes/fig5.json --out " + out +
        " --set tasks.count=3 --set heldout.count=2 --set 'heldout.at=[]'" +
        (plots ? "" : " --no-plots"));
    ASSERT_EQ(r.first, 0) << r.second;
    EXPECT_EQ(std::filesystem::exists(out + "/motion_strip.png"), plots) << out;
  }
}

}  // namespace
}  // namespace renderer_test
}  // namespace taskff
