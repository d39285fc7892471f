#include "gl/program.h"

#include <pbpr/error.h>

#include <glm/gtc/type_ptr.hpp>

#include "gl/check.h"

namespace pbpr_shaders {
std::string_view find(std::string_view name);  // generated: shaders_embedded.cpp
}

namespace pbpr::gl {
namespace {

const char* stageName(GLenum stage) {
  switch (stage) {
    case GL_VERTEX_SHADER: return "vertex";
    case GL_GEOMETRY_SHADER: return "geometry";
    case GL_FRAGMENT_SHADER: return "fragment";
    case GL_COMPUTE_SHADER: return "compute";
    default: return "unknown";
  }
}

// Deletes the stage objects once the program is linked (or failed).
struct ShaderObjects {
  std::vector<GLuint> ids;
  ShaderObjects() = default;
  ShaderObjects(const ShaderObjects&) = delete;
  ShaderObjects& operator=(const ShaderObjects&) = delete;
  ~ShaderObjects() {
    for (GLuint id : ids) glDeleteShader(id);
  }
};

}  // namespace

std::string_view embeddedShader(std::string_view fileName) {
  const std::string_view text = pbpr_shaders::find(fileName);
  if (text.empty()) throw GlError("no embedded shader named '" + std::string(fileName) + "'");
  return text;
}

std::string ShaderSource::assemble() const {
  std::string out = "#version " + std::to_string(glslVersion) + " core\n";
  for (const auto& [name, value] : defines) out += "#define " + name + " " + value + "\n";
  // The binding table every stage shares with C++ (shaders/bindings.h).
  out += "#line 1\n";
  out += embeddedShader("bindings.h");
  out += "\n";
  for (const std::string& inc : includes) {
    out += "#line 1\n";
    out += embeddedShader(inc);
    out += "\n";
  }
  out += "#line 1\n";
  out += embeddedShader(file);
  return out;
}

Program::Program(const std::vector<ShaderSource>& stages) {
  ShaderObjects shaders;
  for (const ShaderSource& s : stages) {
    const std::string text = s.assemble();
    const char* ptr = text.c_str();
    const GLuint sh = glCreateShader(s.stage);
    shaders.ids.push_back(sh);
    glShaderSource(sh, 1, &ptr, nullptr);
    glCompileShader(sh);
    GLint ok = GL_FALSE;
    glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
      GLint len = 0;
      glGetShaderiv(sh, GL_INFO_LOG_LENGTH, &len);
      std::string log(static_cast<std::size_t>(std::max(len, 1)), '\0');
      glGetShaderInfoLog(sh, len, nullptr, log.data());
      throw GlError(std::string("compiling the ") + stageName(s.stage) + " shader " + s.file +
                    " failed:\n" + log.c_str());
    }
    glAttachShader(handle_.id(), sh);
  }
  glLinkProgram(handle_.id());
  GLint ok = GL_FALSE;
  glGetProgramiv(handle_.id(), GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint len = 0;
    glGetProgramiv(handle_.id(), GL_INFO_LOG_LENGTH, &len);
    std::string log(static_cast<std::size_t>(std::max(len, 1)), '\0');
    glGetProgramInfoLog(handle_.id(), len, nullptr, log.data());
    std::string files;
    for (const ShaderSource& s : stages) files += (files.empty() ? "" : ", ") + s.file;
    throw GlError("linking the program (" + files + ") failed:\n" + log.c_str());
  }
  for (GLuint sh : shaders.ids) glDetachShader(handle_.id(), sh);
  PBPR_GL_CHECK("building a shader program");
}

void Program::use() const {
  glUseProgram(handle_.id());
}

GLint Program::uniform(const char* name) const {
  for (const auto& [n, loc] : locations_) {
    if (n == name) return loc;
  }
  const GLint loc = glGetUniformLocation(handle_.id(), name);
  locations_.emplace_back(name, loc);
  return loc;
}

void Program::set(const char* name, float v) const {
  glUniform1f(uniform(name), v);
}
void Program::set(const char* name, int v) const {
  glUniform1i(uniform(name), v);
}
void Program::set(const char* name, unsigned v) const {
  glUniform1ui(uniform(name), v);
}
void Program::set(const char* name, const glm::vec2& v) const {
  glUniform2fv(uniform(name), 1, glm::value_ptr(v));
}
void Program::set(const char* name, const glm::ivec2& v) const {
  glUniform2iv(uniform(name), 1, glm::value_ptr(v));
}
void Program::set(const char* name, const glm::vec3& v) const {
  glUniform3fv(uniform(name), 1, glm::value_ptr(v));
}
void Program::set(const char* name, const glm::vec3* v, int count) const {
  if (count > 0) glUniform3fv(uniform(name), count, glm::value_ptr(v[0]));
}
void Program::set(const char* name, const glm::vec4& v) const {
  glUniform4fv(uniform(name), 1, glm::value_ptr(v));
}
void Program::set(const char* name, const glm::mat4& v) const {
  glUniformMatrix4fv(uniform(name), 1, GL_FALSE, glm::value_ptr(v));
}

ProgramVariants::ProgramVariants(std::vector<ShaderSource> stages,
                                 std::vector<std::string> switches)
    : stages_(std::move(stages)), switches_(std::move(switches)) {}

const Program& ProgramVariants::get(unsigned mask) const {
  std::unique_ptr<Program>& p = programs_[mask];
  if (!p) {
    std::vector<ShaderSource> stages = stages_;
    for (ShaderSource& s : stages) {
      for (std::size_t i = 0; i < switches_.size(); ++i)
        if (mask & (1u << i)) s.defines.emplace_back(switches_[i], "1");
    }
    p = std::make_unique<Program>(stages);
  }
  return *p;
}

}  // namespace pbpr::gl
