// The EGL backend, headless. On a machine with a GPU it takes the first
// hardware device of EGL_EXT_platform_device; otherwise (or when that fails)
// Mesa's surfaceless platform, which here is llvmpipe; the default display
// last. No window system is involved.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <pbpr/error.h>

#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "context/backends.h"

namespace pbpr::detail {
namespace {

std::string eglErrorName(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    default: return "EGL error " + std::to_string(e);
  }
}

// EGL hands out one EGLDisplay per platform and native display, and
// eglTerminate ends it for every context on it: count our users of each.
std::map<EGLDisplay, int>& displayUsers() {
  static std::map<EGLDisplay, int> users;
  return users;
}

void releaseDisplay(EGLDisplay display) {
  auto it = displayUsers().find(display);
  if (it == displayUsers().end() || --it->second == 0) {
    if (it != displayUsers().end()) displayUsers().erase(it);
    eglTerminate(display);
  }
}

bool hasExtension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

class EglContext final : public PlatformContext {
 public:
  EglContext(EGLDisplay display, EGLContext context, EGLSurface surface, std::string platform)
      : display_(display), context_(context), surface_(surface), platform_(std::move(platform)) {}
  ~EglContext() override {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
    eglDestroyContext(display_, context_);
    releaseDisplay(display_);
  }

  Backend backend() const override { return Backend::Egl; }
  platform::GlProc getProcAddress(const char* name) const override {
    return reinterpret_cast<platform::GlProc>(eglGetProcAddress(name));
  }

 private:
  void makeCurrentImpl() override {
    if (!eglMakeCurrent(display_, surface_, surface_, context_)) {
      throw ContextError("eglMakeCurrent failed: " + eglErrorName(eglGetError()));
    }
  }

  void releaseCurrentImpl() override {
    if (eglGetCurrentContext() != context_) return;  // not current here: nothing to release
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT)) {
      throw ContextError("eglMakeCurrent (release) failed: " + eglErrorName(eglGetError()));
    }
  }

  EGLDisplay display_;
  EGLContext context_;
  EGLSurface surface_;
  std::string platform_;
};

// Initialises `display` and makes a core context on it; throws ContextError.
std::unique_ptr<PlatformContext> contextOn(EGLDisplay display, const std::string& platform,
                                           const ContextOptions& options) {
  if (display == EGL_NO_DISPLAY) throw ContextError(platform + ": no display");
  EGLint major = 0;
  EGLint minor = 0;
  if (!eglInitialize(display, &major, &minor)) {
    throw ContextError(platform + ": eglInitialize failed: " + eglErrorName(eglGetError()));
  }
  ++displayUsers()[display];
  auto fail = [&](const std::string& what) {
    const std::string why = eglErrorName(eglGetError());
    releaseDisplay(display);
    throw ContextError(platform + ": " + what + ": " + why);
  };
  if (!eglBindAPI(EGL_OPENGL_API)) fail("eglBindAPI(EGL_OPENGL_API)");

  // Rendering goes to framebuffer objects, so the config only has to allow
  // desktop GL; EGL_SURFACE_TYPE would default to windows, which a headless
  // display has none of.
  const EGLint configAttribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                  EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (!eglChooseConfig(display, configAttribs, &config, 1, &count) || count < 1) {
    fail("no EGLConfig for desktop OpenGL with pbuffers");
  }
  const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                   options.glMajor,
                                   EGL_CONTEXT_MINOR_VERSION,
                                   options.glMinor,
                                   EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                   EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                   EGL_CONTEXT_OPENGL_DEBUG,
                                   options.debug ? EGL_TRUE : EGL_FALSE,
                                   EGL_NONE};
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, contextAttribs);
  if (context == EGL_NO_CONTEXT) {
    fail("eglCreateContext for OpenGL " + std::to_string(options.glMajor) + "." +
         std::to_string(options.glMinor) + " core");
  }
  EGLSurface surface = EGL_NO_SURFACE;
  if (!hasExtension(eglQueryString(display, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context")) {
    const EGLint pbufferAttribs[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
    surface = eglCreatePbufferSurface(display, config, pbufferAttribs);
    if (surface == EGL_NO_SURFACE) {
      eglDestroyContext(display, context);
      fail("no surfaceless contexts and no 1 x 1 pbuffer");
    }
  }
  keepLoadedLibrariesMapped();
  return std::make_unique<EglContext>(display, context, surface, platform);
}

}  // namespace

std::unique_ptr<PlatformContext> createEglContext(const ContextOptions& options) {
  const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  std::string failures;

  // 1. A hardware device (a GPU), when the platform offers device enumeration.
  if (getPlatformDisplay != nullptr && hasExtension(clientExtensions, "EGL_EXT_platform_device")) {
    auto queryDevices =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    auto queryDeviceString = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
        eglGetProcAddress("eglQueryDeviceStringEXT"));
    EGLint n = 0;
    if (queryDevices != nullptr && queryDeviceString != nullptr && queryDevices(0, nullptr, &n) &&
        n > 0) {
      std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(n));
      queryDevices(n, devices.data(), &n);
      for (EGLint i = 0; i < n; ++i) {
        const char* ext = queryDeviceString(devices[static_cast<std::size_t>(i)], EGL_EXTENSIONS);
        if (hasExtension(ext, "EGL_MESA_device_software") ||
            !hasExtension(ext, "EGL_EXT_device_drm")) {
          continue;  // software devices are reached through the surfaceless platform below
        }
        const std::string name = "device platform, device " + std::to_string(i);
        try {
          return contextOn(getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT,
                                              devices[static_cast<std::size_t>(i)], nullptr),
                           name, options);
        } catch (const ContextError& e) {
          failures += std::string(failures.empty() ? "" : "; ") + e.what();
        }
      }
    }
  }
  // 2. Mesa's surfaceless platform (software here).
  if (getPlatformDisplay != nullptr &&
      hasExtension(clientExtensions, "EGL_MESA_platform_surfaceless")) {
    try {
      return contextOn(
          getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
          "surfaceless platform", options);
    } catch (const ContextError& e) {
      failures += std::string(failures.empty() ? "" : "; ") + e.what();
    }
  }
  // 3. Whatever the default display is.
  try {
    return contextOn(eglGetDisplay(EGL_DEFAULT_DISPLAY), "default display", options);
  } catch (const ContextError& e) {
    failures += std::string(failures.empty() ? "" : "; ") + e.what();
  }
  throw ContextError(failures);
}

}  // namespace pbpr::detail
