#pragma once
// The GPU copy of a PointCloud: positions (vec3) and, when present, colours
// (normalised RGB8) in vertex buffers behind one vertex array.

#include <pbpr/point_cloud.h>

#include "gl/objects.h"

namespace pbpr {

class GpuPointCloud {
 public:
  explicit GpuPointCloud(const PointCloud& cloud);

  void bind() const { glBindVertexArray(vao_.id()); }
  GLsizei count() const { return count_; }
  bool hasColor() const { return hasColor_; }

 private:
  gl::VertexArray vao_;
  gl::Buffer positions_;
  gl::Buffer colors_;
  GLsizei count_ = 0;
  bool hasColor_ = false;
};

}  // namespace pbpr
