#include "passes/frame_window.h"

#include <algorithm>
#include <cmath>

namespace pbpr {

BufferWindow bufferWindow(const FrameWindow& window, glm::ivec2 buffer) {
  BufferWindow b;
  for (int axis = 0; axis < 2; ++axis) {
    // Buffer pixel i spans [i, i + 1) x image / buffer output pixels.
    const double scale = static_cast<double>(buffer[axis]) / window.image[axis];
    const double lo = window.screenOrigin[axis] * scale;
    const double hi = (window.screenOrigin[axis] + window.screenSize[axis]) * scale;
    const int first = std::max(0, static_cast<int>(std::floor(lo)) - kBufferMargin);
    const int last = std::min(buffer[axis], static_cast<int>(std::ceil(hi)) + kBufferMargin);
    b.origin[axis] = first;
    b.size[axis] = std::max(last - first, 1);
  }
  return b;
}

glm::mat4 windowProjection(const glm::mat4& projection, glm::dvec2 lo, glm::dvec2 hi) {
  if (lo == glm::dvec2(0.0) && hi == glm::dvec2(1.0)) return projection;
  // In normalised device coordinates the part is [2 lo - 1, 2 hi - 1]:
  // scaled about its centre to [-1, 1] (in clip space: x' = (x - c w) / h).
  const glm::dvec2 half = hi - lo;
  const glm::dvec2 centre = lo + hi - glm::dvec2(1.0);
  glm::dmat4 window(1.0);
  window[0][0] = 1.0 / half.x;
  window[1][1] = 1.0 / half.y;
  window[3][0] = -centre.x / half.x;
  window[3][1] = -centre.y / half.y;
  return glm::mat4(window * glm::dmat4(projection));
}

}  // namespace pbpr
