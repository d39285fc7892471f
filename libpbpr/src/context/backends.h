#pragma once
// Factories of the three context implementations. Each throws ContextError
// with the reason its backend could not give a context; createContext()
// collects those reasons when it tries several.

#include <pbpr/context.h>

#include <memory>

namespace pbpr::detail {

std::unique_ptr<Context> createOsMesaContext(const ContextOptions& options);
std::unique_ptr<Context> createEglContext(const ContextOptions& options);
std::unique_ptr<Context> createGlfwContext(const ContextOptions& options);

/// Under AddressSanitizer (make sanitize): keeps every shared object loaded
/// so far (glvnd's vendor libraries, Mesa's driver, LLVM) mapped to the end
/// of the process. glvnd unloads them at eglTerminate, glfwTerminate or
/// exit, before LeakSanitizer's check at exit, whose reports of their
/// process-lifetime allocations then name no module ("<unknown module>")
/// and escape tests/sanitizers/lsan.supp, which suppresses the GL stack by
/// module. Does nothing in other builds.
void keepLoadedLibrariesMapped();

}  // namespace pbpr::detail
