// An off-screen OpenGL context, made current on the calling thread, for MuJoCo's
// renderer. Behind this small interface are two backends, both in every build: OSMesa,
// the default on Debian 12 (software, no display), and EGL surfaceless (Mesa ≥ 25.1
// dropped OSMesa). The build picks the default (TASKFF_GL_BACKEND), the environment
// variable TASKFF_GL_BACKEND=osmesa|egl another at run time, so that one build tests
// both. The GL library is opened at run time, so a missing library is a clear error,
// not a loader failure at program start.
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
  /// The backend is $TASKFF_GL_BACKEND if set, else DefaultBackend(); another value is
  /// std::invalid_argument naming it.
  static std::unique_ptr<GlContext> Create(int width, int height);
  /// The build's backend ("osmesa" or "egl", CMake's TASKFF_GL_BACKEND).
  static const char* DefaultBackend();
};

}  // namespace taskff
