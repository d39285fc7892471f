#include "passes/cluster_buffer.h"

#include <algorithm>
#include <vector>

namespace pbpr {

ClusterBuffer::ClusterBuffer(int w, int h)
    : width(w),
      height(h),
      visibility(w, h, {GL_R32F}, true),
      moments(w, h, {GL_RGBA32F, GL_RGBA32F, GL_RGBA32F, GL_RGBA32F}, false),
      resolved(w, h, {GL_RGBA32F, GL_RGBA32F, GL_RGBA32F, GL_RGBA32F, GL_RGBA32F}, false),
      links(w, h, {GL_R32F}, false) {
  // Triangle 2c of cell c: (0,0) (1,0) (1,1); 2c + 1: (0,0) (1,1) (0,1), in
  // the order surface.frag decodes gl_PrimitiveID with.
  std::vector<GLuint> indices;
  indices.reserve(static_cast<std::size_t>(std::max(w - 1, 0)) *
                  static_cast<std::size_t>(std::max(h - 1, 0)) * 6);
  for (int y = 0; y + 1 < h; ++y) {
    for (int x = 0; x + 1 < w; ++x) {
      const GLuint a = static_cast<GLuint>(y * w + x);
      const GLuint b = a + 1;
      const GLuint c = a + static_cast<GLuint>(w) + 1;
      const GLuint d = a + static_cast<GLuint>(w);
      indices.insert(indices.end(), {a, b, c, a, c, d});
    }
  }
  glBindVertexArray(meshGrid.id());
  meshIndices.setData(GL_ELEMENT_ARRAY_BUFFER, indices.data(), indices.size() * sizeof(GLuint));
  glBindVertexArray(0);
  meshIndexCount = static_cast<GLsizei>(indices.size());
}

void ScreenTargets::beginSurface(const glm::vec3& background) {
  surface.bind();
  const float colour[4] = {background.r, background.g, background.b, 1.0f};
  const float zero[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  glClearBufferfv(GL_COLOR, 0, colour);
  for (int i = 1; i < 5; ++i) glClearBufferfv(GL_COLOR, i, zero);
  glClearDepth(1.0);
  glDepthMask(GL_TRUE);
  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
}

ScreenTargets::ScreenTargets(int w, int h)
    : surface(w, h, {GL_RGBA8, GL_RGBA16F, GL_R32F, GL_RGBA16F, GL_R32F}, true) {}

}  // namespace pbpr
