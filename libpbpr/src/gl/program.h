#pragma once
// Shader programs built from the shader files embedded at build time.
//
// Shader files under libpbpr/src/shaders carry no #version line: the one
// mechanism that adds it, with feature switches as #defines, is ShaderSource.

#include <glm/glm.hpp>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gl/objects.h"

namespace pbpr::gl {

/// The text of an embedded shader file; throws GlError when unknown.
std::string_view embeddedShader(std::string_view fileName);

/// One stage's source: the #version line, #defines, the binding table
/// (shaders/bindings.h), the included files,
/// then the file.
struct ShaderSource {
  GLenum stage;      ///< GL_VERTEX_SHADER, GL_FRAGMENT_SHADER, ...
  std::string file;  ///< embedded file name, e.g. "points.vert"
  std::vector<std::pair<std::string, std::string>> defines{};
  int glslVersion = 330;                ///< 330 for the baseline, 430 for compute
  std::vector<std::string> includes{};  ///< embedded files placed before `file` (e.g. common.glsl)

  std::string assemble() const;
};

class Program {
 public:
  explicit Program(NoCreateT) noexcept : handle_(NoCreate) {}
  /// Compiles and links; throws GlError with the compiler's log and the
  /// file name when a stage fails.
  explicit Program(const std::vector<ShaderSource>& stages);

  GLuint id() const noexcept { return handle_.id(); }
  void use() const;

  /// Uniform location, cached; -1 (ignored by GL) when inactive.
  GLint uniform(const char* name) const;
  void set(const char* name, float v) const;
  void set(const char* name, int v) const;
  void set(const char* name, unsigned v) const;
  void set(const char* name, const glm::vec2& v) const;
  void set(const char* name, const glm::ivec2& v) const;
  void set(const char* name, const glm::vec3& v) const;
  void set(const char* name, const glm::vec4& v) const;
  void set(const char* name, const glm::mat4& v) const;
  /// A uniform array of `count` vec3s from `v`.
  void set(const char* name, const glm::vec3* v, int count) const;

 private:
  Handle<ProgramTraits> handle_;
  mutable std::vector<std::pair<std::string, GLint>> locations_;
};

/// A program's compile-time variants: each switch of `switches` is a
/// #define (value 1) that a variant's every stage gets when the switch's bit
/// is set. A runtime switch (a uniform `if`) costs a software rasterizer
/// both of its sides, a variant only its own. Compiled on first use.
class ProgramVariants {
 public:
  ProgramVariants(std::vector<ShaderSource> stages, std::vector<std::string> switches);
  /// The variant with switch i on where bit i of `mask` is set.
  const Program& get(unsigned mask) const;

 private:
  std::vector<ShaderSource> stages_;
  std::vector<std::string> switches_;
  mutable std::map<unsigned, std::unique_ptr<Program>> programs_;
};

}  // namespace pbpr::gl
