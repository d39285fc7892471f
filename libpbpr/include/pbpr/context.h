#pragma once
// OpenGL contexts: one small interface, three implementations.
//
//   OSMesa  software, offscreen (Mesa llvmpipe), always headless
//   EGL     headless: the device platform on a machine with a GPU, Mesa's
//           surfaceless platform otherwise
//   GLFW    a window (the viewer); needs a display
//
// `Backend::Auto` tries EGL, then OSMesa. Every context is OpenGL 3.3 core
// or higher; the library's GL loader is fed by the context's own entry
// points when the context is made current. What a program drawing into its
// own window needs beyond this (the GLFW window, the entry points, the
// default framebuffer) is in <pbpr/platform/window.h>, which no public
// header includes.

#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace pbpr {

namespace detail {
class PlatformContext;
}

enum class Backend { Auto, Egl, OsMesa, Glfw };

/// "auto", "egl", "osmesa", "glfw".
std::string_view toString(Backend backend);

/// Parses a backend name (case-insensitive); throws UsageError naming the
/// valid choices when the name is unknown.
Backend parseBackend(std::string_view name);

/// The backend to use: `requested` when given, else the PBPR_BACKEND
/// environment variable when set (an invalid value throws UsageError), else
/// Backend::Auto.
Backend resolveBackend(std::optional<Backend> requested);

struct ContextOptions {
  Backend backend = Backend::Auto;
  int glMajor = 3;  ///< the minimum version asked for (core profile)
  int glMinor = 3;
  bool debug = false;  ///< a debug context, with GL debug output enabled

  // GLFW only.
  int windowWidth = 1024;
  int windowHeight = 768;
  std::string windowTitle = "libpbpr";
  bool windowVisible = true;
};

struct GlInfo {
  std::string backend;  ///< the context backend, e.g. "osmesa"
  std::string vendor;
  std::string renderer;
  std::string version;
  std::string glslVersion;
  int major = 0;
  int minor = 0;
  bool coreProfile = false;
  bool hasCompute = false;  ///< GL 4.3 or higher: compute shaders and SSBOs
};

/// A GL context, made by createContext(). Every context is one of the
/// library's backends (libpbpr/src/context): only they derive from it.
class Context {
 public:
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  virtual ~Context();

  virtual Backend backend() const = 0;

  /// Makes the context current on the calling thread and points the GL
  /// loader at it.
  void makeCurrent();

  /// Releases the context from the calling thread (nothing current there
  /// after), so that another thread can make it current: EGL refuses a
  /// context that is still current on another thread. Callers that move a
  /// context between threads (the Python module's renderer) release it at
  /// the end of each use.
  void releaseCurrent();

  /// Strings and version of the context (makes it current).
  GlInfo info();

 private:
  friend class detail::PlatformContext;
  Context() = default;
};

/// Creates a context; throws ContextError listing what was tried and why
/// each attempt failed, UsageError for an impossible request.
std::unique_ptr<Context> createContext(const ContextOptions& options = {});

/// `context` current on the calling thread for one scope and released at
/// its end, so that the next scope may make it current on another thread
/// (EGL refuses a context current elsewhere). A release that fails leaves
/// it current; the next makeCurrent() on another thread reports it.
class CurrentContext {
 public:
  explicit CurrentContext(Context& context);
  ~CurrentContext();
  CurrentContext(const CurrentContext&) = delete;
  CurrentContext& operator=(const CurrentContext&) = delete;

 private:
  Context& context_;
};

/// Switches GL error checks on or off for this process (off by default;
/// PBPR_GL_CHECKS=1 in the environment switches them on; tests turn them
/// on). When on, every checked GL call site throws GlError on a GL error.
void setGlErrorChecks(bool enabled);
bool glErrorChecks();

}  // namespace pbpr
