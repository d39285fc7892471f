#pragma once
// The GL layer's side of drawing: fixed-function state as one value applied
// in one place, vertex layouts, texture and buffer binding, draws, clears
// and blits. The passes call these; only libpbpr/src/gl and
// libpbpr/src/context call OpenGL.

#include <cstddef>
#include <glm/glm.hpp>
#include <opencv2/core.hpp>

#include "gl/objects.h"

namespace pbpr::gl {

enum class Blend {
  Off,
  Additive,  ///< src + dst: the raster path's moment sums
  Over,      ///< src alpha over dst, alpha accumulated: strokes on a canvas
};

/// The fixed-function state a pass draws with. apply() sets every field, so
/// a pass never inherits what the previous one left.
struct PipelineState {
  bool depthTest = false;
  GLenum depthFunc = GL_LESS;
  bool depthWrite = true;
  Blend blend = Blend::Off;
  bool programPointSize = false;  ///< gl_PointSize from the vertex shader
  float pointSize = 1.0f;         ///< when programPointSize is off
  /// Writes (clears included) to GL_SRGB8_ALPHA8 attachments encode linear
  /// values to sRGB, and blending there happens in linear light
  /// (GL_FRAMEBUFFER_SRGB). Off, such attachments take values as they are.
  bool srgbWrites = false;
};
void apply(const PipelineState& state);

/// Vertex arrays and the buffers they read.
void bind(const VertexArray& vao);
void unbindVertexArray();
void bindArrayBuffer(const Buffer& buffer);
void bindElementBuffer(const Buffer& buffer);
/// Attribute `index` of the bound vertex array from the bound array buffer.
void vertexAttribute(GLuint index, GLint components, GLenum type, bool normalized,
                     std::size_t stride, std::size_t offset);
void disableVertexAttribute(GLuint index);

/// Texture `texture` on unit `unit` (GL_TEXTURE_2D).
void bindTexture(unsigned unit, const Texture2D& texture);

void drawArrays(GLenum mode, GLint first, GLsizei count);
/// `count` GL_UNSIGNED_INT indices of the bound element buffer.
void drawElements(GLenum mode, GLsizei count);

/// Clears colour attachment `index` of the bound draw framebuffer.
void clearColor(int index, const glm::vec4& value);
/// Clears the bound framebuffer's depth to far (depth writes on).
void clearDepth();

/// Colour attachment 0 of `from` into colour attachment 0 of `to`, same
/// size: the stored values as they are (sRGB writes off for the copy).
void blitColor(const Framebuffer& from, const Framebuffer& to);
/// The default framebuffer's back buffer as the read buffer (readPixels).
void readFromWindow();

/// Writes top-row-first RGBA8 pixels into a GL_RGBA8 texture of their size,
/// linear minification, nearest magnification.
void uploadRgba8(const Texture2D& texture, const cv::Mat& rgba);

/// Waits for the GPU (the profiler's per-pass times).
void finish();

}  // namespace pbpr::gl
