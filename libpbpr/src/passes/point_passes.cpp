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

namespace {
gl::ShaderSource computeStage(const char* file) {
  return {GL_COMPUTE_SHADER, file, {}, 430, {"common.glsl", "point_compute.glsl"}};
}
constexpr int kMomentsPerPixel = 13;
constexpr GLuint kGroup = 256;
}  // namespace

ComputePointPasses::ComputePointPasses()
    : visibility_({computeStage("visibility.comp")}), moments_({computeStage("moments.comp")}) {}

void ComputePointPasses::resize(int pixels) {
  if (pixels == pixels_) return;
  depths_.setData(GL_SHADER_STORAGE_BUFFER, nullptr, static_cast<std::size_t>(pixels) * 4,
                  GL_DYNAMIC_COPY);
  counts_.setData(GL_SHADER_STORAGE_BUFFER, nullptr, static_cast<std::size_t>(pixels) * 4,
                  GL_DYNAMIC_COPY);
  maxCount_.setData(GL_SHADER_STORAGE_BUFFER, nullptr, 4, GL_DYNAMIC_COPY);
  momentSums_.setData(GL_SHADER_STORAGE_BUFFER, nullptr,
                      static_cast<std::size_t>(pixels) * 4 * kMomentsPerPixel, GL_DYNAMIC_COPY);
  pixels_ = pixels;
}

void ComputePointPasses::run(const GpuPointCloud& cloud, const PointPassParams& params,
                             ClusterBuffer& buffer, const PassMark& mark) {
  const int pixels = buffer.width * buffer.height;
  resize(pixels);
  const GLuint empty = 0xffffffffu;
  const GLuint zero = 0;
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, depths_.id());
  glClearBufferData(GL_SHADER_STORAGE_BUFFER, GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &empty);
  for (GLuint b : {counts_.id(), maxCount_.id(), momentSums_.id()}) {
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, b);
    glClearBufferData(GL_SHADER_STORAGE_BUFFER, GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
  }
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, cloud.positionBuffer());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1,
                   cloud.hasColor() ? cloud.colorBuffer() : cloud.positionBuffer());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, depths_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, counts_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 4, maxCount_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 5, momentSums_.id());

  const glm::ivec2 size(buffer.width, buffer.height);
  const glm::vec2 footprint(2.0f / (params.projection[0][0] * static_cast<float>(buffer.width)),
                            2.0f / (params.projection[1][1] * static_cast<float>(buffer.height)));
  const GLuint count = static_cast<GLuint>(cloud.count());
  const GLuint groups = (count + kGroup - 1) / kGroup;

  // 1. Visibility.
  visibility_.use();
  visibility_.set("uView", params.view);
  visibility_.set("uProjection", params.projection);
  visibility_.set("uBufferSize", size);
  glUniform1ui(visibility_.uniform("uPointCount"), count);
  if (groups > 0) glDispatchCompute(groups, 1, 1);
  glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
  PBPR_GL_CHECK("the compute visibility pass");
  mark("visibility");

  // 2. Moments, left in storage for the resolve.
  moments_.use();
  moments_.set("uView", params.view);
  moments_.set("uProjection", params.projection);
  moments_.set("uBufferSize", size);
  glUniform1ui(moments_.uniform("uPointCount"), count);
  moments_.set("uGamma", params.gamma);
  moments_.set("uFootprintPerDepth", footprint);
  moments_.set("uProjScale", glm::vec2(params.projection[0][0], params.projection[1][1]));
  moments_.set("uHasColor", cloud.hasColor() ? 1 : 0);
  moments_.set("uMaterial", params.materialColor);
  if (groups > 0) glDispatchCompute(groups, 1, 1);
  glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
  glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
  PBPR_GL_CHECK("the compute moments pass");
  mark("moments");
}

}  // namespace pbpr
