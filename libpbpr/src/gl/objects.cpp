#include "gl/objects.h"

#include <pbpr/error.h>
#include <pbpr/gl_objects.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <string>

#include "gl/check.h"

namespace pbpr::gl {

namespace {
std::atomic<long> gLive[kObjectKinds];

long live(ObjectKind kind) {
  return gLive[static_cast<int>(kind)].load(std::memory_order_relaxed);
}
}  // namespace

void countLive(ObjectKind kind, int delta) noexcept {
  gLive[static_cast<int>(kind)].fetch_add(delta, std::memory_order_relaxed);
}

namespace {
thread_local BindingRecord* gOpenRecord = nullptr;
}  // namespace

BindingRecord::BindingRecord() noexcept : outer_(gOpenRecord) {
  gOpenRecord = this;
}

BindingRecord::~BindingRecord() {
  gOpenRecord = outer_;
}

void recordBinding(ObjectKind kind, GLuint id) {
  if (gOpenRecord != nullptr && id != 0) gOpenRecord->names_.push_back({kind, id});
}

void Buffer::setData(GLenum target, const void* data, std::size_t bytes, GLenum usage) {
  recordBinding(ObjectKind::Buffer, handle_.id());
  glBindBuffer(target, handle_.id());
  glBufferData(target, static_cast<GLsizeiptr>(bytes), data, usage);
  PBPR_GL_CHECK("allocating a buffer");
  size_ = bytes;
}

void Buffer::setSubData(GLenum target, std::size_t offset, const void* data, std::size_t bytes) {
  if (offset + bytes > size_)
    throw Error("updating a buffer: bytes " + std::to_string(offset) + " to " +
                std::to_string(offset + bytes) + " of " + std::to_string(size_));
  recordBinding(ObjectKind::Buffer, handle_.id());
  glBindBuffer(target, handle_.id());
  glBufferSubData(target, static_cast<GLintptr>(offset), static_cast<GLsizeiptr>(bytes), data);
  PBPR_GL_CHECK("updating a buffer");
}

namespace {
void formatOf(GLenum internalFormat, GLenum& format, GLenum& type) {
  switch (internalFormat) {
    case GL_R32F:
      format = GL_RED;
      type = GL_FLOAT;
      return;
    case GL_RG32F:
      format = GL_RG;
      type = GL_FLOAT;
      return;
    case GL_RGBA16F:
    case GL_RGBA32F:
      format = GL_RGBA;
      type = GL_FLOAT;
      return;
    case GL_R32UI:
      format = GL_RED_INTEGER;
      type = GL_UNSIGNED_INT;
      return;
    default:
      format = GL_RGBA;
      type = GL_UNSIGNED_BYTE;
      return;
  }
}
}  // namespace

Texture2D::Texture2D(int width, int height, GLenum internalFormat)
    : width_(width), height_(height), format_(internalFormat) {
  GLenum format = 0;
  GLenum type = 0;
  formatOf(internalFormat, format, type);
  glBindTexture(GL_TEXTURE_2D, handle_.id());
  glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internalFormat), width, height, 0, format, type,
               nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  PBPR_GL_CHECK("allocating a 2D texture");
}

void Texture2D::sampleOnlyLevel(int level) {
  recordBinding(ObjectKind::Texture, id());
  GLint bound = 0;
  glGetIntegerv(GL_TEXTURE_BINDING_2D, &bound);
  glBindTexture(GL_TEXTURE_2D, id());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, level);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, level);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(bound));
  PBPR_GL_CHECK("choosing a texture's mipmap level");
}

Texture2D Texture2D::fromGray8(const cv::Mat& gray, int mipLevels) {
  CV_Assert(gray.type() == CV_8UC1 && gray.isContinuous());
  Texture2D t(gray.cols, gray.rows, GL_R8);
  glBindTexture(GL_TEXTURE_2D, t.id());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, gray.cols, gray.rows, GL_RED, GL_UNSIGNED_BYTE,
                  gray.data);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  if (mipLevels > 0) {
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, mipLevels);
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  } else {
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  }
  PBPR_GL_CHECK("uploading a brush texture");
  return t;
}

Framebuffer::Framebuffer(int width, int height, std::initializer_list<GLenum> colorFormats,
                         bool withDepth)
    : depth_(NoCreate), width_(width), height_(height) {
  glBindFramebuffer(GL_FRAMEBUFFER, handle_.id());
  GLenum index = 0;
  for (GLenum f : colorFormats) {
    colors_.emplace_back(width, height, f);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + index, GL_TEXTURE_2D,
                           colors_.back().id(), 0);
    ++index;
  }
  if (withDepth) {
    depth_ = Renderbuffer();
    glBindRenderbuffer(GL_RENDERBUFFER, depth_.id());
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_.id());
  }
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw GlError("framebuffer of " + std::to_string(width) + " x " + std::to_string(height) +
                  " is incomplete (status 0x" +
                  [status] {
                    char buf[16];
                    std::snprintf(buf, sizeof buf, "%04X", status);
                    return std::string(buf);
                  }() +
                  ")");
  }
  PBPR_GL_CHECK("creating a framebuffer");
}

void Framebuffer::bind() const {
  recordBinding(ObjectKind::Framebuffer, handle_.id());
  glBindFramebuffer(GL_FRAMEBUFFER, handle_.id());
  glViewport(0, 0, width_, height_);
  GLenum buffers[8];
  const std::size_t n = std::min<std::size_t>(colors_.size(), 8);
  for (std::size_t i = 0; i < n; ++i) buffers[i] = GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(i);
  glDrawBuffers(static_cast<GLsizei>(n), buffers);
}

TargetLimits queryTargetLimits() {
  TargetLimits l;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &l.maxTextureSize);
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &l.maxRenderbufferSize);
  GLint viewport[2] = {0, 0};
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, viewport);
  l.maxViewportWidth = viewport[0];
  l.maxViewportHeight = viewport[1];
  PBPR_GL_CHECK("querying the render target limits");
  return l;
}

cv::Mat readPixels(int width, int height, GLenum format, GLenum type, int cvType) {
  cv::Mat bottomUp(height, width, cvType);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, format, type, bottomUp.data);
  PBPR_GL_CHECK("reading pixels back");
  cv::Mat topDown;
  cv::flip(bottomUp, topDown, 0);
  return topDown;
}

cv::Mat Framebuffer::readColor8(std::size_t index) const {
  recordBinding(ObjectKind::Framebuffer, handle_.id());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, handle_.id());
  glReadBuffer(GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(index));
  return readPixels(width_, height_, GL_BGRA, GL_UNSIGNED_BYTE, CV_8UC4);
}

cv::Mat Framebuffer::readColor32F(std::size_t index) const {
  recordBinding(ObjectKind::Framebuffer, handle_.id());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, handle_.id());
  glReadBuffer(GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(index));
  return readPixels(width_, height_, GL_RGBA, GL_FLOAT, CV_32FC4);
}

}  // namespace pbpr::gl

namespace pbpr {

GlObjectCounts liveGlObjects() {
  using gl::ObjectKind;
  GlObjectCounts c;
  c.textures = gl::live(ObjectKind::Texture);
  c.buffers = gl::live(ObjectKind::Buffer);
  c.framebuffers = gl::live(ObjectKind::Framebuffer);
  c.renderbuffers = gl::live(ObjectKind::Renderbuffer);
  c.programs = gl::live(ObjectKind::Program);
  c.vertexArrays = gl::live(ObjectKind::VertexArray);
  c.queries = gl::live(ObjectKind::Query);
  return c;
}

}  // namespace pbpr
