#pragma once
// A frame's part of a larger image (tiled rendering, tiled_render.cpp): one
// camera for the whole image, each tile drawn through an off-centre part of
// its frustum. The screen's part is whole output pixels of the image; the
// buffer's is whole pixels of the whole image's buffer (so that a tile's
// clusters are the whole image's, whatever s), a few pixels wider than the
// screen's on each side, for the neighbourhoods of the resolve, the
// topology and the strokes' detail test. Rows count from the bottom, as GL
// draws. Pure CPU code: tested without a context.

#include <glm/glm.hpp>

namespace pbpr {

struct FrameWindow {
  glm::ivec2 image{0};         ///< the whole image, output pixels
  glm::ivec2 screenOrigin{0};  ///< this frame's screen in it (lower left), output pixels
  glm::ivec2 screenSize{0};
  bool whole() const { return screenOrigin == glm::ivec2(0) && screenSize == image; }
};

/// A rectangle of the whole image's buffer.
struct BufferWindow {
  glm::ivec2 origin{0};
  glm::ivec2 size{0};
};

/// Buffer pixels a window's buffer reaches beyond its screen on each side:
/// the resolve's reads (4: its test for a pixel seen through a gap; the
/// adaptive PCA neighbourhood reaches 3), the topology's and the mesh's
/// neighbours (1), the strokes' detail test (2), and 2 to spare.
inline constexpr int kBufferMargin = 9;

/// The buffer pixels (of the whole image's buffer, `buffer` pixels) the
/// window's screen covers, kBufferMargin more on each side, within the buffer.
BufferWindow bufferWindow(const FrameWindow& window, glm::ivec2 buffer);

/// `projection` (the whole image's) narrowed to the part [lo, hi) of the
/// image, as fractions of its width and height from the lower left: the
/// same rays, the part's pixels. [0, 1) gives `projection` itself.
glm::mat4 windowProjection(const glm::mat4& projection, glm::dvec2 lo, glm::dvec2 hi);

}  // namespace pbpr
