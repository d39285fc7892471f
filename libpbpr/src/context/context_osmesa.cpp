// The OSMesa backend: Mesa's software rasterizer (llvmpipe) into memory.
// Rendering goes to framebuffer objects; the OSMesa buffer is only the 1 x 1
// surface the context needs to be made current.
#include <GL/osmesa.h>
#include <pbpr/error.h>

#include <array>
#include <string>

#include "context/backends.h"

namespace pbpr::detail {
namespace {

class OsMesaContext final : public PlatformContext {
 public:
  explicit OsMesaContext(OSMesaContext ctx) : ctx_(ctx) {}
  ~OsMesaContext() override { OSMesaDestroyContext(ctx_); }

  Backend backend() const override { return Backend::OsMesa; }
  platform::GlProc getProcAddress(const char* name) const override {
    return reinterpret_cast<platform::GlProc>(OSMesaGetProcAddress(name));
  }

 private:
  void makeCurrentImpl() override {
    if (!OSMesaMakeCurrent(ctx_, pixel_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
      throw ContextError("OSMesaMakeCurrent failed");
    }
  }

  void releaseCurrentImpl() override {
    // Mesa: no context and no buffer unbinds the calling thread's context.
    if (OSMesaGetCurrentContext() == ctx_) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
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
  OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (ctx == nullptr) {
    throw ContextError("OSMesaCreateContextAttribs gave no OpenGL " +
                       std::to_string(options.glMajor) + "." + std::to_string(options.glMinor) +
                       " core context (this libOSMesa may lack a core-profile driver)");
  }
  return std::make_unique<OsMesaContext>(ctx);
}

}  // namespace pbpr::detail
