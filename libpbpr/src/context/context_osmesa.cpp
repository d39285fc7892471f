// The OSMesa backend: Mesa's software rasterizer (llvmpipe) into memory.
// Rendering goes to framebuffer objects; the OSMesa buffer is only the 1 x 1
// surface the context needs to be made current. libOSMesa is loaded when
// the first OSMesa context is made (it brings LLVM: 50 ms of every
// process's start here, when linked), and its five functions looked up.
#include <GL/osmesa.h>
#include <dlfcn.h>
#include <pbpr/error.h>

#include <array>
#include <string>

#include "context/backends.h"

namespace pbpr::detail {
namespace {

// The functions of libOSMesa this backend calls.
struct OsMesaApi {
  decltype(&OSMesaCreateContextAttribs) createContextAttribs = nullptr;
  decltype(&OSMesaDestroyContext) destroyContext = nullptr;
  decltype(&OSMesaMakeCurrent) makeCurrent = nullptr;
  decltype(&OSMesaGetCurrentContext) getCurrentContext = nullptr;
  decltype(&OSMesaGetProcAddress) getProcAddress = nullptr;
};

template <class F>
void lookUp(void* library, const char* name, F& out) {
  out = reinterpret_cast<F>(dlsym(library, name));
  if (out == nullptr) throw ContextError(std::string(PBPR_OSMESA_LIBRARY ": has no ") + name);
}

// libOSMesa, loaded once for the process; throws ContextError (the next
// backend is tried) when it cannot be.
const OsMesaApi& osMesa() {
  static const OsMesaApi api = [] {
    void* library = dlopen(PBPR_OSMESA_LIBRARY, RTLD_NOW | RTLD_GLOBAL);
    if (library == nullptr)
      throw ContextError(std::string("cannot load " PBPR_OSMESA_LIBRARY ": ") + dlerror());
    OsMesaApi a;
    lookUp(library, "OSMesaCreateContextAttribs", a.createContextAttribs);
    lookUp(library, "OSMesaDestroyContext", a.destroyContext);
    lookUp(library, "OSMesaMakeCurrent", a.makeCurrent);
    lookUp(library, "OSMesaGetCurrentContext", a.getCurrentContext);
    lookUp(library, "OSMesaGetProcAddress", a.getProcAddress);
    return a;
  }();
  return api;
}

class OsMesaContext final : public PlatformContext {
 public:
  explicit OsMesaContext(OSMesaContext ctx) : ctx_(ctx) {}
  ~OsMesaContext() override { osMesa().destroyContext(ctx_); }

  Backend backend() const override { return Backend::OsMesa; }
  platform::GlProc getProcAddress(const char* name) const override {
    return reinterpret_cast<platform::GlProc>(osMesa().getProcAddress(name));
  }

 private:
  void makeCurrentImpl() override {
    if (!osMesa().makeCurrent(ctx_, pixel_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
      throw ContextError("OSMesaMakeCurrent failed");
    }
  }

  void releaseCurrentImpl() override {
    // Mesa: no context and no buffer unbinds the calling thread's context.
    if (osMesa().getCurrentContext() == ctx_) osMesa().makeCurrent(nullptr, nullptr, 0, 0, 0);
  }

  OSMesaContext ctx_;
  std::array<unsigned char, 4> pixel_{};
};

}  // namespace

std::unique_ptr<PlatformContext> createOsMesaContext(const ContextOptions& options) {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         8,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         options.glMajor,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         options.glMinor,
                         0};
  OSMesaContext ctx = osMesa().createContextAttribs(attribs, nullptr);
  if (ctx == nullptr) {
    throw ContextError("OSMesaCreateContextAttribs gave no OpenGL " +
                       std::to_string(options.glMajor) + "." + std::to_string(options.glMinor) +
                       " core context (this libOSMesa may lack a core-profile driver)");
  }
  return std::make_unique<OsMesaContext>(ctx);
}

}  // namespace pbpr::detail
