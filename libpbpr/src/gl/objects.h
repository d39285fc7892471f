#pragma once
// Move-only RAII wrappers for GL objects.
//
// Each wrapper owns one GL name: copy is deleted, move is noexcept and
// leaves the source empty, the destructor deletes. `Handle(NoCreate)` makes
// an empty wrapper without touching any context; `wrap(id)` adopts a name;
// `release()` gives the name up without deleting it. All of them must be
// destroyed while their context is current.

#include <initializer_list>
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "gl/gl.h"

namespace pbpr::gl {

/// The kinds of GL object the wrappers count (pbpr/gl_objects.h).
enum class ObjectKind { Texture, Buffer, Framebuffer, Renderbuffer, Program, VertexArray, Query };
inline constexpr int kObjectKinds = 7;

/// Adds `delta` to the live count of `kind` (thread-safe, no GL).
void countLive(ObjectKind kind, int delta) noexcept;

/// A GL object by kind and name.
struct ObjectName {
  ObjectKind kind = ObjectKind::Texture;
  GLuint id = 0;
  bool operator==(const ObjectName& o) const { return kind == o.kind && id == o.id; }
};

/// The objects the GL layer binds (textures, buffers, framebuffers, vertex
/// arrays; for drawing, reading, writing or copying) on this thread while
/// the record is open: how the frame graph sees what a pass touches. Open
/// records nest; the innermost one records. No GL.
class BindingRecord {
 public:
  BindingRecord() noexcept;
  ~BindingRecord();
  BindingRecord(const BindingRecord&) = delete;
  BindingRecord& operator=(const BindingRecord&) = delete;
  const std::vector<ObjectName>& names() const noexcept { return names_; }

 private:
  friend void recordBinding(ObjectKind kind, GLuint id);
  std::vector<ObjectName> names_;
  BindingRecord* outer_;
};

/// Adds a bound object to this thread's open record, if any (the GL
/// layer's binding functions call it; name 0, an unbinding, is left out).
void recordBinding(ObjectKind kind, GLuint id);

struct NoCreateT {
  explicit constexpr NoCreateT() = default;
};
inline constexpr NoCreateT NoCreate{};

template <typename Traits>
class Handle {
 public:
  /// Creates a new GL object.
  Handle() : id_(Traits::create()) {
    if (id_ != 0) countLive(Traits::kKind, 1);
  }
  explicit Handle(NoCreateT) noexcept {}
  /// Adopts `id`: the handle deletes it (and counts it while it lives).
  static Handle wrap(GLuint id) noexcept {
    Handle h{NoCreate};
    h.id_ = id;
    if (id != 0) countLive(Traits::kKind, 1);
    return h;
  }
  ~Handle() { reset(); }

  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, 0)) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, 0);
    }
    return *this;
  }

  GLuint id() const noexcept { return id_; }
  explicit operator bool() const noexcept { return id_ != 0; }
  /// Gives the name up without deleting it (and stops counting it).
  GLuint release() noexcept {
    if (id_ != 0) countLive(Traits::kKind, -1);
    return std::exchange(id_, 0);
  }

 private:
  void reset() noexcept {
    if (id_ != 0) {
      Traits::destroy(id_);
      countLive(Traits::kKind, -1);
    }
    id_ = 0;
  }
  GLuint id_ = 0;
};

/// One name from a glGen* entry point (they all take a count and an array).
template <typename Gen>
GLuint generateOne(Gen gen) {
  GLuint id = 0;
  gen(1, &id);
  return id;
}

struct BufferTraits {
  static constexpr ObjectKind kKind = ObjectKind::Buffer;
  static GLuint create() { return generateOne(glGenBuffers); }
  static void destroy(GLuint id) { glDeleteBuffers(1, &id); }
};
struct VertexArrayTraits {
  static constexpr ObjectKind kKind = ObjectKind::VertexArray;
  static GLuint create() { return generateOne(glGenVertexArrays); }
  static void destroy(GLuint id) { glDeleteVertexArrays(1, &id); }
};
struct TextureTraits {
  static constexpr ObjectKind kKind = ObjectKind::Texture;
  static GLuint create() { return generateOne(glGenTextures); }
  static void destroy(GLuint id) { glDeleteTextures(1, &id); }
};
struct FramebufferTraits {
  static constexpr ObjectKind kKind = ObjectKind::Framebuffer;
  static GLuint create() { return generateOne(glGenFramebuffers); }
  static void destroy(GLuint id) { glDeleteFramebuffers(1, &id); }
};
struct RenderbufferTraits {
  static constexpr ObjectKind kKind = ObjectKind::Renderbuffer;
  static GLuint create() { return generateOne(glGenRenderbuffers); }
  static void destroy(GLuint id) { glDeleteRenderbuffers(1, &id); }
};
struct ProgramTraits {
  static constexpr ObjectKind kKind = ObjectKind::Program;
  static GLuint create() { return glCreateProgram(); }
  static void destroy(GLuint id) { glDeleteProgram(id); }
};
struct QueryTraits {
  static constexpr ObjectKind kKind = ObjectKind::Query;
  static GLuint create() { return generateOne(glGenQueries); }
  static void destroy(GLuint id) { glDeleteQueries(1, &id); }
};

using VertexArray = Handle<VertexArrayTraits>;
using Renderbuffer = Handle<RenderbufferTraits>;
using Query = Handle<QueryTraits>;

/// A buffer object with its size.
class Buffer {
 public:
  Buffer() = default;
  explicit Buffer(NoCreateT) noexcept : handle_(NoCreate) {}
  GLuint id() const noexcept { return handle_.id(); }
  std::size_t size() const noexcept { return size_; }

  /// (Re)allocates and fills the buffer through `target`.
  void setData(GLenum target, const void* data, std::size_t bytes, GLenum usage = GL_STATIC_DRAW);
  /// Overwrites `bytes` at `offset` (within the allocated size) through `target`.
  void setSubData(GLenum target, std::size_t offset, const void* data, std::size_t bytes);

 private:
  Handle<BufferTraits> handle_;
  std::size_t size_ = 0;
};

/// A 2D texture with its format.
class Texture2D {
 public:
  explicit Texture2D(NoCreateT) noexcept : handle_(NoCreate) {}
  /// Allocates width x height storage of `internalFormat`, nearest filtering,
  /// clamped to edge.
  Texture2D(int width, int height, GLenum internalFormat);
  GLuint id() const noexcept { return handle_.id(); }
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  GLenum internalFormat() const noexcept { return format_; }

  /// A GL_R8 texture holding `gray` (CV_8UC1), linear filtering, clamped;
  /// with `mipLevels` > 0 that many mipmap levels below the base as well,
  /// filtered trilinearly (for images drawn much smaller than they are).
  static Texture2D fromGray8(const cv::Mat& gray, int mipLevels = 0);

  /// Samples mipmap level `level` alone, filtered bilinearly: for draws
  /// whose minification the caller knows, cheaper than a trilinear lookup
  /// per fragment (notably on a software rasterizer). Leaves the texture
  /// bindings as they were.
  void sampleOnlyLevel(int level);

 private:
  Handle<TextureTraits> handle_;
  int width_ = 0;
  int height_ = 0;
  GLenum format_ = 0;
};

/// A framebuffer with colour textures and a depth renderbuffer.
class Framebuffer {
 public:
  explicit Framebuffer(NoCreateT) noexcept : handle_(NoCreate), depth_(NoCreate) {}
  /// One colour attachment per format (GL_RGBA8, GL_RGBA32F, ...) and a 24-bit
  /// depth buffer; throws GlError when the framebuffer is incomplete.
  Framebuffer(int width, int height, std::initializer_list<GLenum> colorFormats,
              bool withDepth = true);

  GLuint id() const noexcept { return handle_.id(); }
  explicit operator bool() const noexcept { return handle_.id() != 0; }
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  const Texture2D& color(std::size_t i) const { return colors_.at(i); }
  std::size_t colorCount() const noexcept { return colors_.size(); }

  /// Binds for drawing, sets the viewport and enables all colour attachments.
  void bind() const;

  /// Reads colour attachment `index` as BGRA8 (CV_8UC4), top row first.
  cv::Mat readColor8(std::size_t index = 0) const;
  /// Reads colour attachment `index` as 4 floats in GL order RGBA (CV_32FC4),
  /// top row first.
  cv::Mat readColor32F(std::size_t index = 0) const;

 private:
  Handle<FramebufferTraits> handle_;
  Renderbuffer depth_;
  std::vector<Texture2D> colors_;
  int width_ = 0;
  int height_ = 0;
};

/// The largest width and height a render target may have in the current
/// context: GL_MAX_TEXTURE_SIZE (colour attachments), GL_MAX_RENDERBUFFER_SIZE
/// (the depth attachment) and GL_MAX_VIEWPORT_DIMS.
struct TargetLimits {
  int maxTextureSize = 0;
  int maxRenderbufferSize = 0;
  int maxViewportWidth = 0;
  int maxViewportHeight = 0;
};
TargetLimits queryTargetLimits();

/// Reads the bound read framebuffer's current read buffer into `type` pixels
/// and flips it so that the top row comes first: the one place where GL's
/// bottom-up rows are turned around.
cv::Mat readPixels(int width, int height, GLenum format, GLenum type, int cvType);

}  // namespace pbpr::gl
