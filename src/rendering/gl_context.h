// An off-screen OpenGL context, made current on the calling thread, for MuJoCo's
// renderer. Behind this small interface the backend is chosen at build time
// (TASKFF_GL_BACKEND): OSMesa, the default on Debian 12 (software, no display), or EGL
// surfaceless (Mesa ≥ 25.1 dropped OSMesa). The GL library is opened at run time, so a
// missing library is a clear error, not a loader failure at program start.
#pragma once

#include <memory>
#include <string>

namespace taskff {

class GlContext {
 public:
  virtual ~GlContext() = default;
  /// The backend's name ("osmesa", "egl").
  virtual const char* backend() const = 0;
  /// An OpenGL function of this context, or null.
  virtual void* GetProcAddress(const char* name) const = 0;

  /// Creates a context (with a default framebuffer of width × height where the
  /// backend needs one) and makes it current. Throws std::runtime_error naming the
  /// library or call that failed.
  static std::unique_ptr<GlContext> Create(int width, int height);
};

}  // namespace taskff
