#include "passes/gpu_point_cloud.h"

#include <pbpr/error.h>

#include <limits>
#include <vector>

#include "gl/check.h"

namespace pbpr {

GpuPointCloud::GpuPointCloud(const PointCloud& cloud)
    : colors_(gl::NoCreate), hasColor_(cloud.hasColor()) {
  if (cloud.size() > static_cast<std::size_t>(std::numeric_limits<GLsizei>::max())) {
    throw Error(cloud.name + ": too many points for one draw call");
  }
  count_ = static_cast<GLsizei>(cloud.size());
  glBindVertexArray(vao_.id());
  positions_.setData(GL_ARRAY_BUFFER, cloud.positions.data(), cloud.size() * sizeof(glm::vec3));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
  if (hasColor_) {
    colors_ = gl::Buffer();
    // Padded to whole 32-bit words: the compute path reads it as uints.
    const std::size_t bytes = (cloud.size() * 3 + 3) / 4 * 4;
    std::vector<glm::u8vec3> padded(cloud.colors);
    padded.resize(cloud.size() + 1, glm::u8vec3(0));  // >= bytes
    colors_.setData(GL_ARRAY_BUFFER, padded.data(), bytes);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(glm::u8vec3), nullptr);
  } else {
    glDisableVertexAttribArray(1);
  }
  glBindVertexArray(0);
  PBPR_GL_CHECK("uploading a point cloud");
}

}  // namespace pbpr
