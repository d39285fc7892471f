#include "passes/point_passes.h"

#include "gl/check.h"

namespace pbpr {

RasterPointPasses::RasterPointPasses()
    : visibility_({{GL_VERTEX_SHADER, "visibility.vert"}, {GL_FRAGMENT_SHADER, "visibility.frag"}}),
      moments_({{GL_VERTEX_SHADER, "moments.vert"},
                {GL_FRAGMENT_SHADER, "moments.frag", {}, 330, {"common.glsl"}}}) {}

void RasterPointPasses::run(const GpuPointCloud& cloud, const PointPassParams& params,
                            ClusterBuffer& buffer, const PassMark& mark) {
  glDisable(GL_BLEND);
  glDisable(GL_PROGRAM_POINT_SIZE);
  glPointSize(1.0f);

  // 1. Visibility: nearest linear depth per buffer pixel.
  buffer.visibility.bind();
  const float zero[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  glClearBufferfv(GL_COLOR, 0, zero);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  visibility_.use();
  visibility_.set("uView", params.view);
  visibility_.set("uProjection", params.projection);
  cloud.bind();
  glDrawArrays(GL_POINTS, 0, cloud.count());
  PBPR_GL_CHECK("the visibility pass");
  mark("visibility");

  // 2. Moments: additive float blending of every point within gamma.
  buffer.moments.bind();
  for (int i = 0; i < 4; ++i) glClearBufferfv(GL_COLOR, i, zero);
  glDisable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  glBlendEquation(GL_FUNC_ADD);
  glBlendFunc(GL_ONE, GL_ONE);
  moments_.use();
  moments_.set("uView", params.view);
  moments_.set("uProjection", params.projection);
  moments_.set("uHasColor", cloud.hasColor() ? 1 : 0);
  moments_.set("uMaterial", params.materialColor);
  moments_.set("uGamma", params.gamma);
  moments_.set("uBufferSize", glm::vec2(buffer.width, buffer.height));
  moments_.set("uProjScale", glm::vec2(params.projection[0][0], params.projection[1][1]));
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, buffer.visibility.color(0).id());
  moments_.set("uVisible", 0);
  cloud.bind();
  glDrawArrays(GL_POINTS, 0, cloud.count());
  glDisable(GL_BLEND);
  glBindVertexArray(0);
  PBPR_GL_CHECK("the moments pass");
  mark("moments");
}

}  // namespace pbpr
