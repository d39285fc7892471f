// The GLFW backend: a window with an OpenGL core context, for the viewer.
// GLFW reports errors through a callback; the last one is kept so that a
// failure can say why.
#include <GLFW/glfw3.h>
#include <pbpr/error.h>

#include <cstdio>
#include <string>

#include "context/backends.h"

namespace pbpr::detail {
namespace {

std::string gLastGlfwError;
int gGlfwUsers = 0;

void onGlfwError(int code, const char* description) {
  gLastGlfwError = std::string(description) + " (GLFW error 0x" + [code] {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%X", static_cast<unsigned>(code));
    return std::string(buf);
  }() + ")";
}

class GlfwContext final : public PlatformContext {
 public:
  explicit GlfwContext(GLFWwindow* window) : window_(window) {}
  ~GlfwContext() override {
    glfwDestroyWindow(window_);
    if (--gGlfwUsers == 0) glfwTerminate();
  }

  Backend backend() const override { return Backend::Glfw; }
  GLFWwindow* window() const override { return window_; }
  platform::GlProc getProcAddress(const char* name) const override {
    return reinterpret_cast<platform::GlProc>(glfwGetProcAddress(name));
  }

 private:
  void makeCurrentImpl() override { glfwMakeContextCurrent(window_); }
  void releaseCurrentImpl() override {
    if (glfwGetCurrentContext() == window_) glfwMakeContextCurrent(nullptr);
  }

  GLFWwindow* window_;
};

}  // namespace

std::unique_ptr<PlatformContext> createGlfwContext(const ContextOptions& options) {
  if (options.windowWidth < 1 || options.windowHeight < 1) {
    throw UsageError("window size must be at least 1 x 1");
  }
  glfwSetErrorCallback(&onGlfwError);
  gLastGlfwError.clear();
  if (gGlfwUsers == 0 && !glfwInit()) {
    throw ContextError("glfwInit failed: " +
                       (gLastGlfwError.empty() ? std::string("no reason given") : gLastGlfwError) +
                       " (a window needs a display: set DISPLAY or run under xvfb-run)");
  }
  ++gGlfwUsers;
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, options.glMajor);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, options.glMinor);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, options.debug ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_VISIBLE, options.windowVisible ? GLFW_TRUE : GLFW_FALSE);
  GLFWwindow* window = glfwCreateWindow(options.windowWidth, options.windowHeight,
                                        options.windowTitle.c_str(), nullptr, nullptr);
  if (window == nullptr) {
    if (--gGlfwUsers == 0) glfwTerminate();
    throw ContextError("glfwCreateWindow failed: " +
                       (gLastGlfwError.empty() ? std::string("no reason given") : gLastGlfwError));
  }
  keepLoadedLibrariesMapped();
  return std::make_unique<GlfwContext>(window);
}

}  // namespace pbpr::detail
