#include <pbpr/context.h>
#include <pbpr/error.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <string>
#include <vector>

#include "context/backends.h"

#if defined(__SANITIZE_ADDRESS__)
#include <dlfcn.h>
#include <link.h>
#endif
#include "gl/check.h"
#include "gl/gl.h"

namespace pbpr {
namespace {

// The context the global GL loader currently points at. One process talks
// to one context at a time; switching contexts reloads the entry points.
const Context* gLoadedFor = nullptr;
thread_local const detail::PlatformContext* tLoading = nullptr;

GLADapiproc loadThroughContext(const char* name) {
  return reinterpret_cast<GLADapiproc>(tLoading->getProcAddress(name));
}

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

const char* glString(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s != nullptr ? reinterpret_cast<const char*>(s) : "";
}

}  // namespace

std::string_view toString(Backend backend) {
  switch (backend) {
    case Backend::Auto: return "auto";
    case Backend::Egl: return "egl";
    case Backend::OsMesa: return "osmesa";
    case Backend::Glfw: return "glfw";
  }
  return "unknown";
}

Backend parseBackend(std::string_view name) {
  const std::string n = lower(name);
  if (n == "auto") return Backend::Auto;
  if (n == "egl") return Backend::Egl;
  if (n == "osmesa") return Backend::OsMesa;
  if (n == "glfw") return Backend::Glfw;
  throw UsageError("unknown GL backend '" + std::string(name) +
                   "': choose one of auto, egl, osmesa, glfw");
}

Backend resolveBackend(std::optional<Backend> requested) {
  if (requested) return *requested;
  const char* env = std::getenv("PBPR_BACKEND");
  if (env == nullptr || *env == '\0') return Backend::Auto;
  try {
    return parseBackend(env);
  } catch (const UsageError& e) {
    throw UsageError(std::string("PBPR_BACKEND: ") + e.what());
  }
}

Context::~Context() {
  if (gLoadedFor == this) gLoadedFor = nullptr;
}

void Context::makeCurrent() {
  detail::PlatformContext& platform = detail::platformOf(*this);
  platform.makeCurrentImpl();
  if (gLoadedFor == this) return;
  tLoading = &platform;
  const int version = gladLoadGL(&loadThroughContext);
  tLoading = nullptr;
  if (version == 0) {
    throw ContextError("the GL loader found no OpenGL entry points in the " +
                       std::string(toString(backend())) + " context");
  }
  gLoadedFor = this;
}

void Context::releaseCurrent() {
  // The loader keeps its entry points: they hold for the context.
  detail::platformOf(*this).releaseCurrentImpl();
}

GlInfo Context::info() {
  makeCurrent();
  GlInfo info;
  info.backend = std::string(toString(backend()));
  info.vendor = glString(GL_VENDOR);
  info.renderer = glString(GL_RENDERER);
  info.version = glString(GL_VERSION);
  info.glslVersion = glString(GL_SHADING_LANGUAGE_VERSION);
  glGetIntegerv(GL_MAJOR_VERSION, &info.major);
  glGetIntegerv(GL_MINOR_VERSION, &info.minor);
  GLint mask = 0;
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &mask);
  info.coreProfile = (mask & GL_CONTEXT_CORE_PROFILE_BIT) != 0;
  info.hasCompute = info.major > 4 || (info.major == 4 && info.minor >= 3);
  return info;
}

GLFWwindow* platform::window(const Context& context) {
  return detail::platformOf(context).window();
}

platform::GlProc platform::getProcAddress(const Context& context, const char* name) {
  return detail::platformOf(context).getProcAddress(name);
}

void platform::clearDefaultFramebuffer(Context& context, float r, float g, float b) {
  context.makeCurrent();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glClearColor(r, g, b, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  PBPR_GL_CHECK("clearing the default framebuffer");
}

std::unique_ptr<Context> createContext(const ContextOptions& options) {
  if (options.glMajor < 3 || (options.glMajor == 3 && options.glMinor < 3)) {
    throw UsageError("libpbpr needs OpenGL 3.3 core or higher; asked for " +
                     std::to_string(options.glMajor) + "." + std::to_string(options.glMinor));
  }
  struct Attempt {
    Backend backend;
    std::unique_ptr<detail::PlatformContext> (*create)(const ContextOptions&);
  };
  const Attempt egl{Backend::Egl, &detail::createEglContext};
  const Attempt osmesa{Backend::OsMesa, &detail::createOsMesaContext};
  const Attempt glfw{Backend::Glfw, &detail::createGlfwContext};
  std::vector<Attempt> attempts;
  switch (options.backend) {
    case Backend::Auto:
      attempts.push_back(egl);
      attempts.push_back(osmesa);
      break;
    case Backend::Egl: attempts.push_back(egl); break;
    case Backend::OsMesa: attempts.push_back(osmesa); break;
    case Backend::Glfw: attempts.push_back(glfw); break;
  }

  std::string failures;
  for (const Attempt& a : attempts) {
    try {
      std::unique_ptr<Context> context = a.create(options);
      context->makeCurrent();
      const GlInfo info = context->info();
      if (info.major < options.glMajor ||
          (info.major == options.glMajor && info.minor < options.glMinor) || !info.coreProfile) {
        throw ContextError("got OpenGL " + info.version + (info.coreProfile ? " core" : "") +
                           ", need " + std::to_string(options.glMajor) + "." +
                           std::to_string(options.glMinor) + " core");
      }
      if (options.debug) gl::enableDebugOutput();
      return context;
    } catch (const ContextError& e) {
      failures += "\n  " + std::string(toString(a.backend)) + ": " + e.what();
    }
  }
  throw ContextError("no OpenGL " + std::to_string(options.glMajor) + "." +
                     std::to_string(options.glMinor) + " core context could be created (backend " +
                     std::string(toString(options.backend)) + "); tried:" + failures);
}

// The GL core's switch (gl/check.h), offered with the contexts it checks.
void setGlErrorChecks(bool enabled) {
  gl::gChecksEnabled.store(enabled);
}
bool glErrorChecks() {
  return gl::gChecksEnabled.load();
}

CurrentContext::CurrentContext(Context& context) : context_(context) {
  context_.makeCurrent();
}

CurrentContext::~CurrentContext() {
  try {
    context_.releaseCurrent();
  } catch (const Error&) {
    // Still current here: the next makeCurrent() on another thread says so.
  }
}

}  // namespace pbpr

namespace pbpr::detail {

void keepLoadedLibrariesMapped() {
#if defined(__SANITIZE_ADDRESS__)
  std::vector<std::string> names;
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* out) {
        if (info->dlpi_name != nullptr && info->dlpi_name[0] != '\0')
          static_cast<std::vector<std::string>*>(out)->emplace_back(info->dlpi_name);
        return 0;
      },
      &names);
  for (const std::string& name : names)
    dlopen(name.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
#endif
}

}  // namespace pbpr::detail
