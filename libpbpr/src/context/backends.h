#pragma once
// What the three context implementations are: a PlatformContext each (the
// public Context plus the platform side that <pbpr/platform/window.h>
// reaches), made by their factories. Each factory throws ContextError with
// the reason its backend could not give a context; createContext() collects
// those reasons when it tries several.

#include <pbpr/context.h>
#include <pbpr/platform/window.h>

#include <memory>

namespace pbpr::detail {

/// The base of every backend: Context is constructible only from here, so
/// every Context the library hands out is one of these.
class PlatformContext : public Context {
 public:
  /// The window, for GLFW contexts; nullptr otherwise.
  virtual GLFWwindow* window() const { return nullptr; }
  /// Address of a GL function of this context; nullptr when it has none.
  virtual platform::GlProc getProcAddress(const char* name) const = 0;

 protected:
  PlatformContext() = default;

 private:
  friend class pbpr::Context;  // makeCurrent() and releaseCurrent() call these
  virtual void makeCurrentImpl() = 0;
  virtual void releaseCurrentImpl() = 0;
};

/// The platform side of a context made by createContext().
inline PlatformContext& platformOf(Context& context) {
  return static_cast<PlatformContext&>(context);
}
inline const PlatformContext& platformOf(const Context& context) {
  return static_cast<const PlatformContext&>(context);
}

std::unique_ptr<PlatformContext> createOsMesaContext(const ContextOptions& options);
std::unique_ptr<PlatformContext> createEglContext(const ContextOptions& options);
std::unique_ptr<PlatformContext> createGlfwContext(const ContextOptions& options);

/// Under AddressSanitizer (make sanitize): keeps every shared object loaded
/// so far (glvnd's vendor libraries, Mesa's driver, LLVM) mapped to the end
/// of the process. glvnd unloads them at eglTerminate, glfwTerminate or
/// exit, before LeakSanitizer's check at exit, whose reports of their
/// process-lifetime allocations then name no module ("<unknown module>")
/// and escape tests/sanitizers/lsan.supp, which suppresses the GL stack by
/// module. Does nothing in other builds.
void keepLoadedLibrariesMapped();

}  // namespace pbpr::detail
