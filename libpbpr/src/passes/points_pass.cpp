#include "passes/points_pass.h"

#include "gl/check.h"

namespace pbpr {

PointsPass::PointsPass()
    : program_({{GL_VERTEX_SHADER, "points.vert"}, {GL_FRAGMENT_SHADER, "points.frag"}}) {}

void PointsPass::execute(const GpuPointCloud& cloud, const PointsPassParams& params) const {
  program_.use();
  program_.set("uView", params.view);
  program_.set("uProjection", params.projection);
  program_.set("uPointSize", params.pointSizePixels);
  program_.set("uMaterial", params.materialColor);
  program_.set("uHasColor", cloud.hasColor() ? 1 : 0);
  program_.set("uDepthRange", params.depthRange);
  glEnable(GL_PROGRAM_POINT_SIZE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  cloud.bind();
  glDrawArrays(GL_POINTS, 0, cloud.count());
  glBindVertexArray(0);
  PBPR_GL_CHECK("drawing the points pass");
}

}  // namespace pbpr
