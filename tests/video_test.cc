// Video tests (CTest label "render"; they need ffmpeg and ffprobe, which tools/setup.sh
// installs): the MP4 has the frames, size and rate asked; its frame 10 decoded is within
// 35 dB PSNR of PNG frame 10; a missing ffmpeg gives a notice and the frames; a kill during
// encoding and a failing ffmpeg leave no file under the final name.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "src/rendering/png_writer.h"
#include "src/rendering/render_motion.h"
#include "src/rendering/video_pipe.h"
#include "tests/test_util.h"

namespace taskff {
namespace video_test {
namespace {

using testing_util::RunShell;
using testing_util::RunTaskffTool;

std::string Dir(const std::string& name) {
  const std::string d = testing_util::FreshTempDir("taskff_video_" + name);
  std::filesystem::create_directories(d);
  return d;
}

MotionOptions SmallMotion(const std::string& video, bool frames) {
  MotionOptions o;
  o.render.width = 160;
  o.render.height = 120;
  o.fps = 12;
  o.video = video;
  o.frames = frames;
  return o;
}

// PSNR of two RGB images of the same size, in dB.
double Psnr(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b) {
  double se = 0;
  for (std::size_t i = 0; i < a.size(); ++i) se += std::pow(double(a[i]) - double(b[i]), 2);
  const double mse = se / a.size();
  return mse == 0 ? INFINITY : 10 * std::log10(255.0 * 255.0 / mse);
}

TEST(Video, HasTheFramesSizeAndRateAskedInH264Yuv420p) {
  ASSERT_TRUE(FfmpegAvailable()) << "ffmpeg is not installed (tools/setup.sh installs it)";
  const std::string dir = Dir("probe");
  ArmPlant plant;
  const MotionStats s = RenderMotion(plant, plant.TestMotion(), Eigen::VectorXd::Zero(plant.nu()),
                                     dir, SmallMotion(dir + "/motion.mp4", false));
  EXPECT_EQ(s.video, dir + "/motion.mp4");
  EXPECT_FALSE(std::filesystem::exists(dir + "/frame_00000.png"));  // the video alone
  const auto [code, out] = RunShell(
      "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
      "stream=codec_name,pix_fmt,width,height,r_frame_rate,nb_read_frames -of "
      "default=noprint_wrappers=1 " +
      dir + "/motion.mp4");
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("codec_name=h264"), std::string::npos) << out;
  EXPECT_NE(out.find("pix_fmt=yuv420p"), std::string::npos) << out;
  EXPECT_NE(out.find("width=160"), std::string::npos) << out;
  EXPECT_NE(out.find("height=120"), std::string::npos) << out;
  EXPECT_NE(out.find("r_frame_rate=12/1"), std::string::npos) << out;
  EXPECT_NE(out.find("nb_read_frames=" + std::to_string(s.frames)), std::string::npos) << out;
  EXPECT_EQ(s.frames, 25);  // [0, Tf] = [0, 2 s] at 12 fps
}

TEST(Video, FrameTenDecodedIsWithin35DbOfPngFrameTen) {
  ASSERT_TRUE(FfmpegAvailable());
  const std::string dir = Dir("psnr");
  ArmPlant plant;
  MotionOptions o = SmallMotion(dir + "/motion.mp4", true);  // the PNGs and the video
  o.render.width = 320;
  o.render.height = 240;
  Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(plant.nu(), 1, 12);
  RenderMotion(plant, plant.TestMotion(), u, dir, o);
  const auto [code, out] =
      RunShell("ffmpeg -v error -y -i " + dir + "/motion.mp4 -vf 'select=eq(n\\,10)' -frames:v 1 " +
               dir + "/decoded_10.png");
  ASSERT_EQ(code, 0) << out;
  int w = 0, h = 0, w2 = 0, h2 = 0;
  const std::vector<unsigned char> png = ReadPng(dir + "/frame_00010.png", &w, &h);
  const std::vector<unsigned char> decoded = ReadPng(dir + "/decoded_10.png", &w2, &h2);
  ASSERT_EQ(w, w2);
  ASSERT_EQ(h, h2);
  EXPECT_GE(Psnr(png, decoded), 35.0);
  // and frame 10 is not frame 0 (the comparison would not see a wrong frame otherwise)
  const std::vector<unsigned char> first = ReadPng(dir + "/frame_00000.png", &w, &h);
  EXPECT_LT(Psnr(first, decoded), Psnr(png, decoded) - 3);
}

TEST(Video, AnOddSizeIsRefusedNamingIt) {
  ArmPlant plant;
  const std::string dir = Dir("odd");
  MotionOptions o = SmallMotion(dir + "/m.mp4", false);
  o.render.width = 161;
  try {
    RenderMotion(plant, plant.TestMotion(), Eigen::VectorXd::Zero(plant.nu()), dir, o);
    FAIL() << "an odd width was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("161x120"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/m.mp4"));
}

TEST(Video, WithoutFfmpegANoticeAndTheFrames) {
  const std::string dir = Dir("missing");
  const auto [code, out] = RunShell("PATH=/nonexistent " + std::string(TASKFF_TOOL) +
                                    " render --fps 4 --size 160x120 --video " + dir + "/m.mp4");
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("ffmpeg not found, no video (the PNG frames are written)"), std::string::npos)
      << out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/m_frames/frame_00000.png")) << out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/m_frames/frame_00008.png")) << out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/m.mp4"));
}

TEST(Video, AKillDuringEncodingLeavesNoFileUnderTheFinalName) {
  ASSERT_TRUE(FfmpegAvailable());
  const std::string dir = Dir("kill");
  // A long render (high quality, 640 × 480, 60 fps); killed once ffmpeg has written its
  // temporary file, i.e. during the encoding.
  std::ofstream(dir + "/kill.sh")
      << "cd " << dir << "\n"
      << TASKFF_TOOL
      << " render --quality high --fps 60 --size 640x480 --video m.mp4 > log 2>&1 &\n"
      << "pid=$!\n"
      << "for i in $(seq 400); do ls -a | grep -q '^\\.m\\.mp4\\.partial-' && break; sleep 0.05; "
         "done\n"
      << "kill -9 $pid; wait $pid\n"
      << "ls -a | grep -c partial\n"
      << "ls m.mp4\n";
  const auto [code, out] = RunShell("bash " + dir + "/kill.sh");
  EXPECT_NE(out.find("1\n"), std::string::npos) << "the temporary never appeared: " << out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/m.mp4")) << out;
}

TEST(Video, AFailingFfmpegLeavesNoFileAndSaysSo) {
  ASSERT_TRUE(FfmpegAvailable());
  const std::string dir = Dir("fail");
  // An ffmpeg that reads a little and fails: a script named ffmpeg first on PATH.
  std::ofstream(dir + "/ffmpeg") << "#!/bin/sh\nhead -c 1000 > /dev/null\nexit 3\n";
  std::filesystem::permissions(dir + "/ffmpeg", std::filesystem::perms::owner_all);
  const auto [code, out] = RunShell("PATH=" + dir + ":$PATH " + std::string(TASKFF_TOOL) +
                                    " render --fps 4 --size 160x120 --video " + dir + "/m.mp4");
  EXPECT_NE(code, 0) << out;
  EXPECT_NE(out.find("no " + dir + "/m.mp4 written"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/m.mp4"));
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".m.mp4.partial"), std::string::npos);
}

}  // namespace
}  // namespace video_test
}  // namespace taskff
