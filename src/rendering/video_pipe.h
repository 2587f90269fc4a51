// Frames piped to ffmpeg as they are rendered (as MuJoCo's `record` sample does): raw
// RGB in, H.264 in MP4 out, yuv420p so that ordinary players and browsers play it.
//
// ffmpeg is started without a shell (posix_spawnp, each argument its own word), writes to
// a temporary name beside the final one (".NAME.partial-PID"), and the file is renamed to
// its final name only when ffmpeg has finished with success: a failure, an exception or a
// kill never leaves a partial file under the final name.
#pragma once

#include <sys/types.h>

#include <string>

namespace taskff {

/// True if an executable `ffmpeg` is on PATH.
bool FfmpegAvailable();

class VideoPipe {
 public:
  /// Starts ffmpeg for frames of width × height (both even: yuv420p halves the chroma) at
  /// fps into `path`. Frames arrive bottom-up (OpenGL's order). Throws std::invalid_argument
  /// for an odd size, std::runtime_error if ffmpeg cannot be started or the folder written.
  VideoPipe(const std::string& path, int width, int height, double fps);
  /// Without Finish(): stops ffmpeg and removes the temporary file.
  ~VideoPipe();
  VideoPipe(const VideoPipe&) = delete;
  VideoPipe& operator=(const VideoPipe&) = delete;

  /// One frame, width × height × 3 bytes, bottom-up. Throws std::runtime_error if ffmpeg
  /// stopped reading.
  void Write(const unsigned char* rgb);
  /// Waits for ffmpeg and renames the file to its final name. Throws std::runtime_error
  /// (the temporary removed) if ffmpeg failed.
  void Finish();

  const std::string& path() const { return path_; }
  int frames() const { return frames_; }

 private:
  void Abort();

  std::string path_, temporary_;
  std::size_t frame_bytes_;
  int fd_ = -1;     // ffmpeg's stdin
  pid_t pid_ = -1;  // ffmpeg
  int frames_ = 0;
};

}  // namespace taskff
