#include "passes/gpu_point_cloud.h"
#include "gl/state.h"

#include <pbpr/error.h>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "gl/check.h"
#include "gl/compute.h"
#include "passes/resources.h"

namespace pbpr {

GpuPointCloud::GpuPointCloud(const PointCloud& cloud) {
  if (cloud.size() > static_cast<std::size_t>(std::numeric_limits<GLsizei>::max())) {
    throw Error(cloud.name + ": too many points for one draw call");
  }
  count_ = static_cast<GLsizei>(cloud.size());
  gl::bind(vao_);
  positions_.setData(GL_ARRAY_BUFFER, cloud.positions.data(), cloud.size() * sizeof(glm::vec3));
  gl::vertexAttribute(location(PointAttribute::Position), 3, GL_FLOAT, false, sizeof(glm::vec3), 0);
  gl::unbindVertexArray();
  setColors(cloud.colors);
  PBPR_GL_CHECK("uploading a point cloud");
}

void GpuPointCloud::setColors(const std::vector<glm::u8vec3>& colors) {
  const auto n = static_cast<std::size_t>(count_);
  if (!colors.empty() && colors.size() != n) {
    throw Error("point colours: " + std::to_string(colors.size()) + " for " + std::to_string(n) +
                " points");
  }
  hasColor_ = !colors.empty();
  if (!hasColor_) {
    colors_ = gl::Buffer(gl::NoCreate);
    gl::bind(vao_);
    gl::disableVertexAttribute(location(PointAttribute::Color));
    gl::unbindVertexArray();
    return;
  }
  colors_ = gl::Buffer();
  // Padded to whole 32-bit words: the compute path reads it as uints.
  // Allocated, then filled from the caller's array: no host copy.
  const std::size_t bytes = (n * 3 + 3) / 4 * 4;
  colors_.setData(GL_ARRAY_BUFFER, nullptr, bytes);
  gl::writeBuffer(colors_, 0, colors.data(), n * 3);
  const std::uint32_t zero = 0;
  if (bytes > n * 3) gl::writeBuffer(colors_, n * 3, &zero, bytes - n * 3);
  gl::bind(vao_);
  gl::bindArrayBuffer(colors_);
  gl::vertexAttribute(location(PointAttribute::Color), 3, GL_UNSIGNED_BYTE, true,
                      sizeof(glm::u8vec3), 0);
  gl::unbindVertexArray();
  PBPR_GL_CHECK("uploading point colours");
}

void GpuPointCloud::listGlNames(std::vector<gl::ObjectName>& out) const {
  out.push_back({gl::ObjectKind::VertexArray, vao_.id()});
  for (const gl::Buffer* b : {&positions_, &colors_, &frames_, &normals_})
    if (b->id() != 0) out.push_back({gl::ObjectKind::Buffer, b->id()});
}

void GpuPointCloud::bind() const {
  gl::bind(vao_);
}

void GpuPointCloud::setNormals(const std::vector<glm::vec3>& normals) {
  if (normals.size() != static_cast<std::size_t>(count_)) {
    throw Error("point normals: " + std::to_string(normals.size()) + " for " +
                std::to_string(count_) + " points");
  }
  normals_ = gl::Buffer();
  gl::bind(vao_);
  normals_.setData(GL_ARRAY_BUFFER, normals.data(), normals.size() * sizeof(glm::vec3));
  gl::vertexAttribute(location(PointAttribute::Normal), 3, GL_FLOAT, false, sizeof(glm::vec3), 0);
  gl::unbindVertexArray();
  PBPR_GL_CHECK("uploading point normals");
  hasNormals_ = true;
}

void GpuPointCloud::setFrames(const std::vector<glm::vec3>& normals,
                              const std::vector<glm::vec3>& e1, const std::vector<float>& density) {
  const auto n = static_cast<std::size_t>(count_);
  if (normals.size() != n || e1.size() != n || density.size() != n) {
    throw Error("point frames: " + std::to_string(normals.size()) + " for " + std::to_string(n) +
                " points");
  }
  // Interleaved: normal (3), e1 (3), density (1).
  std::vector<float> data;
  data.reserve(n * 7);
  for (std::size_t i = 0; i < n; ++i) {
    data.insert(data.end(),
                {normals[i].x, normals[i].y, normals[i].z, e1[i].x, e1[i].y, e1[i].z, density[i]});
  }
  frames_ = gl::Buffer();
  gl::bind(vao_);
  frames_.setData(GL_ARRAY_BUFFER, data.data(), data.size() * sizeof(float));
  const std::size_t stride = 7 * sizeof(float);
  gl::vertexAttribute(location(PointAttribute::Normal), 3, GL_FLOAT, false, stride, 0);
  gl::vertexAttribute(location(PointAttribute::E1), 3, GL_FLOAT, false, stride, 3 * sizeof(float));
  gl::vertexAttribute(location(PointAttribute::Density), 1, GL_FLOAT, false, stride,
                      6 * sizeof(float));
  gl::unbindVertexArray();
  PBPR_GL_CHECK("uploading point frames");
  hasFrames_ = true;
}

void GpuPointCloud::updateFrames(const std::vector<std::uint32_t>& ids,
                                 const std::vector<glm::vec3>& normals,
                                 const std::vector<glm::vec3>& e1,
                                 const std::vector<float>& density) {
  if (!hasFrames_) return setFrames(normals, e1, density);
  std::vector<std::uint32_t> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  // One upload a run of consecutive ids, interleaved as setFrames has them.
  std::vector<float> run;
  for (std::size_t k = 0; k < sorted.size();) {
    const std::uint32_t first = sorted[k];
    run.clear();
    for (std::uint32_t next = first; k < sorted.size() && sorted[k] == next; ++k, ++next) {
      const std::uint32_t i = sorted[k];
      run.insert(run.end(),
                 {normals[i].x, normals[i].y, normals[i].z, e1[i].x, e1[i].y, e1[i].z, density[i]});
    }
    frames_.setSubData(GL_ARRAY_BUFFER, std::size_t(first) * 7 * sizeof(float), run.data(),
                       run.size() * sizeof(float));
  }
  PBPR_GL_CHECK("uploading point frames");
}

}  // namespace pbpr
