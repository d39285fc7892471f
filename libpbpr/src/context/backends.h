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

}  // namespace pbpr::detail
