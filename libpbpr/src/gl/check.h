#pragma once
// GL error checks: cheap to switch on, always on in tests.
//
//   PBPR_GL_CHECK("what was being done");
//
// drains glGetError() and throws GlError naming the errors, the call site
// and what was being done, when checks are enabled (pbpr::setGlErrorChecks
// or PBPR_GL_CHECKS=1). When disabled it costs one relaxed atomic load.

#include <atomic>

namespace pbpr::gl {

extern std::atomic<bool> gChecksEnabled;

void checkErrors(const char* what, const char* file, int line);

/// Routes KHR_debug messages of the current context to stderr (debug
/// contexts only; a no-op where GL_KHR_debug is absent).
void enableDebugOutput();

}  // namespace pbpr::gl

#define PBPR_GL_CHECK(what)                                         \
  do {                                                              \
    if (::pbpr::gl::gChecksEnabled.load(std::memory_order_relaxed)) \
      ::pbpr::gl::checkErrors((what), __FILE__, __LINE__);          \
  } while (0)
