#include "passes/cluster_buffer.h"
#include "gl/state.h"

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
  gl::bind(meshGrid);  // the element buffer belongs to the vertex array bound
  meshIndices.setData(GL_ELEMENT_ARRAY_BUFFER, indices.data(), indices.size() * sizeof(GLuint));
  gl::unbindVertexArray();
  meshIndexCount = static_cast<GLsizei>(indices.size());
}

void ScreenTargets::beginSurface(const glm::vec3& background) {
  surface.bind();
  gl::clearColor(0, glm::vec4(background, 1.0f));
  for (int i = 1; i < 5; ++i) gl::clearColor(i, glm::vec4(0.0f));
  gl::clearDepth();
  gl::PipelineState state;
  state.depthTest = true;
  gl::apply(state);
}

ScreenTargets::ScreenTargets(int w, int h)
    : surface(w, h, {GL_RGBA8, GL_RGBA16F, GL_R32F, GL_RGBA16F, GL_R32F}, true) {}

}  // namespace pbpr
