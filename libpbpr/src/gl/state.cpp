#include "gl/state.h"

#include "gl/check.h"

namespace pbpr::gl {

namespace {
void setCap(GLenum cap, bool on) {
  if (on)
    glEnable(cap);
  else
    glDisable(cap);
}
}  // namespace

void apply(const PipelineState& s) {
  setCap(GL_DEPTH_TEST, s.depthTest);
  glDepthFunc(s.depthFunc);
  glDepthMask(s.depthWrite ? GL_TRUE : GL_FALSE);
  setCap(GL_CULL_FACE, false);
  setCap(GL_PROGRAM_POINT_SIZE, s.programPointSize);
  glPointSize(s.pointSize);
  setCap(GL_FRAMEBUFFER_SRGB, s.srgbWrites);
  switch (s.blend) {
    case Blend::Off: glDisable(GL_BLEND); break;
    case Blend::Additive:
      glEnable(GL_BLEND);
      glBlendEquation(GL_FUNC_ADD);
      glBlendFunc(GL_ONE, GL_ONE);
      break;
    case Blend::Over:
      glEnable(GL_BLEND);
      glBlendEquation(GL_FUNC_ADD);
      glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
      break;
  }
}

void bind(const VertexArray& vao) {
  recordBinding(ObjectKind::VertexArray, vao.id());
  glBindVertexArray(vao.id());
}
void unbindVertexArray() {
  glBindVertexArray(0);
}
void bindArrayBuffer(const Buffer& buffer) {
  recordBinding(ObjectKind::Buffer, buffer.id());
  glBindBuffer(GL_ARRAY_BUFFER, buffer.id());
}
void bindElementBuffer(const Buffer& buffer) {
  recordBinding(ObjectKind::Buffer, buffer.id());
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffer.id());
}

void vertexAttribute(GLuint index, GLint components, GLenum type, bool normalized,
                     std::size_t stride, std::size_t offset) {
  glEnableVertexAttribArray(index);
  glVertexAttribPointer(index, components, type, normalized ? GL_TRUE : GL_FALSE,
                        static_cast<GLsizei>(stride), reinterpret_cast<const void*>(offset));
}
void disableVertexAttribute(GLuint index) {
  glDisableVertexAttribArray(index);
}

void bindTexture(unsigned unit, const Texture2D& texture) {
  recordBinding(ObjectKind::Texture, texture.id());
  glActiveTexture(GL_TEXTURE0 + unit);
  glBindTexture(GL_TEXTURE_2D, texture.id());
}

void drawArrays(GLenum mode, GLint first, GLsizei count) {
  glDrawArrays(mode, first, count);
}
void drawElements(GLenum mode, GLsizei count) {
  glDrawElements(mode, count, GL_UNSIGNED_INT, nullptr);
}

void clearColor(int index, const glm::vec4& value) {
  const float v[4] = {value.r, value.g, value.b, value.a};
  glClearBufferfv(GL_COLOR, index, v);
}
void clearDepth() {
  glDepthMask(GL_TRUE);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
}

void blitColor(const Framebuffer& from, const Framebuffer& to) {
  recordBinding(ObjectKind::Framebuffer, from.id());
  recordBinding(ObjectKind::Framebuffer, to.id());
  glDisable(GL_FRAMEBUFFER_SRGB);  // a copy of the encoded values, not a decode and encode
  glBindFramebuffer(GL_READ_FRAMEBUFFER, from.id());
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, to.id());
  glDrawBuffer(GL_COLOR_ATTACHMENT0);
  glBlitFramebuffer(0, 0, from.width(), from.height(), 0, 0, to.width(), to.height(),
                    GL_COLOR_BUFFER_BIT, GL_NEAREST);
  PBPR_GL_CHECK("blitting colour");
}

void readFromWindow() {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
}

void uploadRgba8(const Texture2D& texture, const cv::Mat& rgba) {
  recordBinding(ObjectKind::Texture, texture.id());
  CV_Assert(rgba.type() == CV_8UC4 && rgba.isContinuous());
  glBindTexture(GL_TEXTURE_2D, texture.id());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, rgba.cols, rgba.rows, GL_RGBA, GL_UNSIGNED_BYTE,
                  rgba.data);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  PBPR_GL_CHECK("uploading a texture");
}

void finish() {
  glFinish();
}

}  // namespace pbpr::gl
