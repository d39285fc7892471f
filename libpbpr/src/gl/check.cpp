#include "gl/check.h"

#include <pbpr/error.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "gl/gl.h"

namespace pbpr::gl {
namespace {

bool checksFromEnvironment() {
  const char* v = std::getenv("PBPR_GL_CHECKS");
  return v != nullptr && std::strcmp(v, "0") != 0 && *v != '\0';
}

const char* errorName(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    case GL_STACK_UNDERFLOW: return "GL_STACK_UNDERFLOW";
    case GL_STACK_OVERFLOW: return "GL_STACK_OVERFLOW";
    default: return "unknown GL error";
  }
}

void GLAD_API_PTR debugCallback(GLenum, GLenum type, GLuint id, GLenum severity, GLsizei,
                                const GLchar* message, const void*) {
  if (severity == GL_DEBUG_SEVERITY_NOTIFICATION) return;
  std::fprintf(stderr, "pbpr: GL debug [%s id %u]: %s\n",
               type == GL_DEBUG_TYPE_ERROR ? "error" : "message", id, message);
}

}  // namespace

std::atomic<bool> gChecksEnabled{checksFromEnvironment()};

void checkErrors(const char* what, const char* file, int line) {
  std::string errors;
  for (int i = 0; i < 16; ++i) {  // bounded: a lost context can repeat forever
    const GLenum e = glGetError();
    if (e == GL_NO_ERROR) break;
    if (!errors.empty()) errors += ", ";
    errors += errorName(e);
  }
  if (!errors.empty()) {
    throw GlError(std::string(errors) + " while " + what + " (" + file + ":" +
                  std::to_string(line) + ")");
  }
}

void enableDebugOutput() {
  if (!GLAD_GL_KHR_debug && !GLAD_GL_VERSION_4_3) return;
  glEnable(GL_DEBUG_OUTPUT);
  glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
  glDebugMessageCallback(debugCallback, nullptr);
}

}  // namespace pbpr::gl
