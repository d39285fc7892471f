#include "passes/point_preview_pass.h"
#include "gl/state.h"

#include "gl/check.h"

namespace pbpr {

PointPreviewPass::PointPreviewPass()
    : program_({{GL_VERTEX_SHADER, "points.vert"}, {GL_FRAGMENT_SHADER, "points.frag"}}) {}

void PointPreviewPass::execute(const GpuPointCloud& cloud, const PointPreviewParams& params) const {
  program_.use();
  program_.set("uView", params.view);
  program_.set("uProjection", params.projection);
  program_.set("uPointSize", params.pointSizePixels);
  program_.set("uMaterial", params.materialColor);
  program_.set("uHasColor", cloud.hasColor() ? 1 : 0);
  program_.set("uDepthRange", params.depthRange);
  gl::PipelineState state;
  state.depthTest = true;
  state.programPointSize = true;
  gl::apply(state);
  cloud.bind();
  gl::drawArrays(GL_POINTS, 0, cloud.count());
  gl::unbindVertexArray();
  gl::apply(gl::PipelineState{});
  PBPR_GL_CHECK("drawing the points pass");
}

}  // namespace pbpr
