#pragma once
// PointPreviewPass: draws a GpuPointCloud as depth-tested GL_POINTS into the bound
// framebuffer. Input: the cloud, the camera matrices, a point size and the
// colour fallback. Output: colour + depth of the bound framebuffer.

#include <glm/glm.hpp>

#include "gl/program.h"
#include "passes/gpu_point_cloud.h"

namespace pbpr {

struct PointPreviewParams {
  glm::mat4 view{1.0f};
  glm::mat4 projection{1.0f};
  float pointSizePixels = 2.0f;
  glm::vec3 materialColor{0.8f};
  glm::vec2 depthRange{0.0f, 1.0f};  ///< eye depth of the bounds' nearest and farthest point
};

class PointPreviewPass {
 public:
  PointPreviewPass();
  void execute(const GpuPointCloud& cloud, const PointPreviewParams& params) const;

 private:
  gl::Program program_;
};

}  // namespace pbpr
