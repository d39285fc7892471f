#pragma once
// The platform layer: what a program that draws into its own window needs
// beyond the public API. pbpr-viewer includes it (a GLFW window, Dear
// ImGui's OpenGL backend drawing the library's display texture); a program
// that renders offscreen never does. No header of the public API includes
// this one, and nothing in it is needed to render or read images.

#include <pbpr/context.h>
#include <pbpr/display.h>

#include <cstdint>

struct GLFWwindow;

namespace pbpr::platform {

/// A GL entry point, as the context's loader returns it.
using GlProc = void (*)();

/// The window of a GLFW context (Backend::Glfw); nullptr for the headless ones.
GLFWwindow* window(const Context& context);

/// Address of a GL function in `context`; nullptr when it has none. What a
/// UI toolkit's own GL loader may be fed with.
GlProc getProcAddress(const Context& context, const char* name);

/// Makes `context` current, binds its default framebuffer (the window, for
/// GLFW) and clears it to an RGB colour in [0, 1].
void clearDefaultFramebuffer(Context& context, float r, float g, float b);

/// The GL name of the texture, as the integer UI toolkits take (ImTextureID);
/// 0 before the first upload.
std::uintptr_t textureName(const DisplayTexture& texture);

}  // namespace pbpr::platform
