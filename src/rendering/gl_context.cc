#include "src/rendering/gl_context.h"

#include <dlfcn.h>

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace taskff {
namespace {

// --- EGL, surfaceless (EGL_MESA_platform_surfaceless) ------------------------------
using EGLDisplay = void*;
using EGLContext = void*;
using EGLConfig = void*;
using EGLint = int;
constexpr EGLint kEglPlatformSurfaceless = 0x31DD;  // EGL_PLATFORM_SURFACELESS_MESA
constexpr EGLint kEglPlatformDevice = 0x313F;       // EGL_PLATFORM_DEVICE_EXT
constexpr EGLint kEglNone = 0x3038;
constexpr EGLint kEglRenderableType = 0x3040;
constexpr EGLint kEglOpenGlBit = 0x0008;
constexpr EGLint kEglSurfaceType = 0x3033;
constexpr EGLint kEglPbufferBit = 0x0001;
constexpr unsigned kEglOpenGlApi = 0x30A2;

class EglContext final : public GlContext {
 public:
  EglContext() {
    lib_ = dlopen("libEGL.so.1", RTLD_NOW | RTLD_GLOBAL);
    if (lib_ == nullptr)
      throw std::runtime_error(std::string("EGL library not found: ") + dlerror());
    auto sym = [&](const char* name) {
      void* f = dlsym(lib_, name);
      if (f == nullptr) throw std::runtime_error(std::string("EGL: missing ") + name);
      return f;
    };
    auto get_platform_display = reinterpret_cast<EGLDisplay (*)(unsigned, void*, const EGLint*)>(
        sym("eglGetPlatformDisplay"));
    auto initialize =
        reinterpret_cast<unsigned (*)(EGLDisplay, EGLint*, EGLint*)>(sym("eglInitialize"));
    auto choose =
        reinterpret_cast<unsigned (*)(EGLDisplay, const EGLint*, EGLConfig*, EGLint, EGLint*)>(
            sym("eglChooseConfig"));
    auto bind = reinterpret_cast<unsigned (*)(unsigned)>(sym("eglBindAPI"));
    auto create =
        reinterpret_cast<EGLContext (*)(EGLDisplay, EGLConfig, EGLContext, const EGLint*)>(
            sym("eglCreateContext"));
    auto make_current =
        reinterpret_cast<unsigned (*)(EGLDisplay, void*, void*, EGLContext)>(sym("eglMakeCurrent"));
    destroy_ = reinterpret_cast<unsigned (*)(EGLDisplay, EGLContext)>(sym("eglDestroyContext"));
    terminate_ = reinterpret_cast<unsigned (*)(EGLDisplay)>(sym("eglTerminate"));
    const std::string platform = Platform();
    auto get_proc = reinterpret_cast<void* (*)(const char*)>(sym("eglGetProcAddress"));
    display_ = platform == "device"
                   ? DeviceDisplay(get_platform_display, get_proc)
                   : get_platform_display(kEglPlatformSurfaceless, nullptr, nullptr);
    EGLint major = 0, minor = 0;
    if (display_ == nullptr || !initialize(display_, &major, &minor)) {
      throw std::runtime_error(
          "EGL: cannot initialize the " + platform +
          " display (TASKFF_EGL_PLATFORM selects surfaceless, Mesa's, or device, "
          "for NVIDIA's and other vendors' drivers)");
    }
    const EGLint attributes[] = {kEglRenderableType, kEglOpenGlBit, kEglSurfaceType, kEglPbufferBit,
                                 kEglNone};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!choose(display_, attributes, &config, 1, &count) || count < 1) {
      throw std::runtime_error("EGL: no OpenGL config");
    }
    bind(kEglOpenGlApi);
    context_ = create(display_, config, nullptr, nullptr);
    if (context_ == nullptr || !make_current(display_, nullptr, nullptr, context_)) {
      throw std::runtime_error("EGL: cannot create or make current an OpenGL context");
    }
  }
  ~EglContext() override {
    if (context_ != nullptr) destroy_(display_, context_);
    if (display_ != nullptr) terminate_(display_);
  }
  const char* backend() const override { return "egl"; }

  // TASKFF_EGL_PLATFORM: "surfaceless" (the default: Mesa, llvmpipe on the CPU) or "device"
  // (EGL_EXT_platform_device: NVIDIA's and other vendors' EGL, device TASKFF_EGL_DEVICE).
  static std::string Platform() {
    const char* env = std::getenv("TASKFF_EGL_PLATFORM");
    const std::string platform = env != nullptr && *env != '\0' ? env : "surfaceless";
    if (platform != "surfaceless" && platform != "device") {
      throw std::runtime_error("TASKFF_EGL_PLATFORM must be surfaceless or device, got '" +
                               platform + "'");
    }
    return platform;
  }

  template <typename GetPlatformDisplay, typename GetProc>
  static EGLDisplay DeviceDisplay(GetPlatformDisplay get_platform_display, GetProc get_proc) {
    auto query =
        reinterpret_cast<unsigned (*)(EGLint, void**, EGLint*)>(get_proc("eglQueryDevicesEXT"));
    if (query == nullptr)
      throw std::runtime_error("EGL: no eglQueryDevicesEXT (EGL_EXT_device_enumeration)");
    void* devices[16];
    EGLint count = 0;
    if (!query(16, devices, &count) || count < 1)
      throw std::runtime_error("EGL: no EGL device found");
    const char* env = std::getenv("TASKFF_EGL_DEVICE");
    const int index = env != nullptr ? std::atoi(env) : 0;
    if (index < 0 || index >= count) {
      throw std::runtime_error("TASKFF_EGL_DEVICE = " + std::string(env) + " is not one of the " +
                               std::to_string(count) + " EGL devices (0 … " +
                               std::to_string(count - 1) + ")");
    }
    return get_platform_display(kEglPlatformDevice, devices[index], nullptr);
  }
  void* GetProcAddress(const char* name) const override {
    auto get = reinterpret_cast<void* (*)(const char*)>(dlsym(lib_, "eglGetProcAddress"));
    return get != nullptr ? get(name) : nullptr;
  }

 private:
  void* lib_ = nullptr;
  EGLDisplay display_ = nullptr;
  EGLContext context_ = nullptr;
  unsigned (*destroy_)(EGLDisplay, EGLContext) = nullptr;
  unsigned (*terminate_)(EGLDisplay) = nullptr;
};

// --- OSMesa ------------------------------------------------------------------------
constexpr unsigned kOsmesaRgba = 0x1908;      // GL_RGBA
constexpr unsigned kGlUnsignedByte = 0x1401;  // GL_UNSIGNED_BYTE

class OsMesaContext final : public GlContext {
 public:
  OsMesaContext(int width, int height) : buffer_(static_cast<std::size_t>(width) * height * 4) {
    // RTLD_GLOBAL: MuJoCo's GL loader looks up OSMesaGetProcAddress in the process.
    lib_ = dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_GLOBAL);
    if (lib_ == nullptr) {
      throw std::runtime_error(std::string("OSMesa library not found (install libosmesa6): ") +
                               dlerror());
    }
    auto create = reinterpret_cast<void* (*)(unsigned, int, int, int, void*)>(
        dlsym(lib_, "OSMesaCreateContextExt"));
    auto make_current = reinterpret_cast<unsigned char (*)(void*, void*, unsigned, int, int)>(
        dlsym(lib_, "OSMesaMakeCurrent"));
    destroy_ = reinterpret_cast<void (*)(void*)>(dlsym(lib_, "OSMesaDestroyContext"));
    if (create == nullptr || make_current == nullptr || destroy_ == nullptr) {
      throw std::runtime_error(
          "OSMesa library lacks OSMesaCreateContextExt/MakeCurrent/DestroyContext");
    }
    context_ = create(kOsmesaRgba, 24, 8, 0, nullptr);
    if (context_ == nullptr) throw std::runtime_error("OSMesaCreateContextExt failed");
    if (!make_current(context_, buffer_.data(), kGlUnsignedByte, width, height)) {
      destroy_(context_);
      context_ = nullptr;
      throw std::runtime_error("OSMesaMakeCurrent failed");
    }
  }
  ~OsMesaContext() override {
    if (context_ != nullptr) destroy_(context_);
    // The library stays loaded: MuJoCo keeps function pointers into it.
  }
  const char* backend() const override { return "osmesa"; }
  void* GetProcAddress(const char* name) const override {
    auto get = reinterpret_cast<void* (*)(const char*)>(dlsym(lib_, "OSMesaGetProcAddress"));
    return get != nullptr ? get(name) : nullptr;
  }

 private:
  void* lib_ = nullptr;
  void* context_ = nullptr;
  void (*destroy_)(void*) = nullptr;
  std::vector<unsigned char> buffer_;
};

}  // namespace

const char* GlContext::DefaultBackend() { return TASKFF_GL_EGL ? "egl" : "osmesa"; }

std::unique_ptr<GlContext> GlContext::Create(int width, int height) {
  const char* env = std::getenv("TASKFF_GL_BACKEND");
  const std::string backend = env != nullptr && *env != '\0' ? env : DefaultBackend();
  if (backend == "egl") return std::make_unique<EglContext>();
  if (backend == "osmesa") return std::make_unique<OsMesaContext>(width, height);
  throw std::invalid_argument("TASKFF_GL_BACKEND='" + backend + "': must be osmesa or egl");
}

}  // namespace taskff
