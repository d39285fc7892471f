#include "passes/surface_passes.h"

#include "gl/check.h"
#include "gl/state.h"

namespace pbpr {

PcaResolvePass::PcaResolvePass()
    : program_({{GL_VERTEX_SHADER, "fullscreen.vert"},
                {GL_FRAGMENT_SHADER, "resolve.frag", {}, 330, {"common.glsl"}}}) {}

void PcaResolvePass::execute(ClusterBuffer& buffer, const ResolveParams& params) const {
  buffer.resolved.bind();
  gl::apply(gl::PipelineState{});
  if (params.momentsInStorage && !storageProgram_) {
    storageProgram_ = std::make_unique<gl::Program>(std::vector<gl::ShaderSource>{
        {GL_VERTEX_SHADER, "fullscreen.vert", {}, 430},
        {GL_FRAGMENT_SHADER, "resolve.frag", {{"STORAGE_MOMENTS", "1"}}, 430, {"common.glsl"}}});
  }
  const gl::Program& program = params.momentsInStorage ? *storageProgram_ : program_;
  program.use();
  if (params.momentsInStorage) {
    program.set("uFootprintPerDepth",
                glm::vec2(2.0f / (params.projection[0][0] * static_cast<float>(buffer.width)),
                          2.0f / (params.projection[1][1] * static_cast<float>(buffer.height))));
    program.set("uHasColor", params.hasColor ? 1 : 0);
    program.set("uMaterial", params.materialColor);
  } else {
    const char* names[5] = {"uVisible", "uM0", "uM1", "uM2", "uM3"};
    const gl::Texture2D* textures[5] = {&buffer.visibility.color(0), &buffer.moments.color(0),
                                        &buffer.moments.color(1), &buffer.moments.color(2),
                                        &buffer.moments.color(3)};
    for (int i = 0; i < 5; ++i) {
      gl::bindTexture(static_cast<unsigned>(i), *textures[i]);
      program.set(names[i], i);
    }
  }
  program.set("uGamma", params.gamma);
  program.set("uBufferSize", glm::vec2(buffer.width, buffer.height));
  program.set("uProjScale", glm::vec2(params.projection[0][0], params.projection[1][1]));
  program.set("uRadius", (params.neighbourhood - 1) / 2);
  program.set("uNormalMode", params.normals == NormalMode::Average ? 1 : 0);
  gl::bind(empty_);
  gl::drawArrays(GL_TRIANGLES, 0, 3);
  gl::unbindVertexArray();
  PBPR_GL_CHECK("the PCA resolve pass");
}

SurfacePass::SurfacePass()
    : topology_({{GL_VERTEX_SHADER, "fullscreen.vert"},
                 {GL_FRAGMENT_SHADER, "topology.frag", {}, 330, {"common.glsl"}}}),
      mesh_({{GL_VERTEX_SHADER, "mesh.vert", {}, 330, {"common.glsl"}},
             {GL_FRAGMENT_SHADER, "surface.frag", {{"MESH", "1"}}}}),
      splats_({{GL_VERTEX_SHADER, "splat.vert"},
               {GL_GEOMETRY_SHADER, "splat.geom"},
               {GL_FRAGMENT_SHADER, "surface.frag", {{"SPLAT", "1"}}}}),
      pointSprites_({{GL_VERTEX_SHADER, "pointsplat.vert"},
                     {GL_FRAGMENT_SHADER, "surface.frag", {{"POINT_SPRITE", "1"}}}}) {}

void SurfacePass::bindResolved(const gl::Program& program, const ClusterBuffer& buffer) const {
  const char* names[4] = {"uPosition", "uNormal", "uE1", "uColor"};
  for (int i = 0; i < 4; ++i) {
    gl::bindTexture(static_cast<unsigned>(i), buffer.resolved.color(static_cast<std::size_t>(i)));
    program.set(names[i], i);
  }
  program.set("uBufferSize", glm::ivec2(buffer.width, buffer.height));
}

void SurfacePass::bindLinks(const gl::Program& program, const ClusterBuffer& buffer) const {
  gl::bindTexture(4, buffer.links.color(0));
  program.set("uLinks", 4);
}

void SurfacePass::execute(const ClusterBuffer& buffer, const GpuPointCloud& cloud,
                          ScreenTargets& targets, const SurfaceParams& params,
                          const std::function<void(const char*)>& mark) const {
  // Topology first: which neighbours join, which pixels need splats.
  buffer.links.bind();
  gl::apply(gl::PipelineState{});
  topology_.use();
  bindResolved(topology_, buffer);
  topology_.set("uGamma", params.gamma);
  topology_.set("uTau", params.edgeTau);
  gl::bind(empty_);
  gl::drawArrays(GL_TRIANGLES, 0, 3);
  PBPR_GL_CHECK("the topology pass");
  mark("topology");

  targets.beginSurface(params.background);
  const glm::vec2 footprint(2.0f / (params.projection[0][0] * static_cast<float>(buffer.width)),
                            2.0f / (params.projection[1][1] * static_cast<float>(buffer.height)));

  if (params.surface == SurfaceMode::Hybrid || params.surface == SurfaceMode::Mesh) {
    mesh_.use();
    bindResolved(mesh_, buffer);
    bindLinks(mesh_, buffer);
    mesh_.set("uProjection", params.projection);
    mesh_.set("uProjScale", glm::vec2(params.projection[0][0], params.projection[1][1]));
    mesh_.set("uFallbackDepth", params.fallbackDepth);
    mesh_.set("uLighting", params.lighting);
    gl::bind(buffer.meshGrid);
    gl::drawElements(GL_TRIANGLES, buffer.meshIndexCount);
    PBPR_GL_CHECK("the mesh of the surface pass");
    mark("mesh");
  }
  if (params.surface == SurfaceMode::Hybrid) {
    splats_.use();
    bindResolved(splats_, buffer);
    bindLinks(splats_, buffer);
    splats_.set("uProjection", params.projection);
    splats_.set("uGamma", params.gamma);
    splats_.set("uAllPixels", 0);
    splats_.set("uFootprintScale", footprint);
    splats_.set("uSplatScale", params.splatScale);
    splats_.set("uLighting", params.lighting);
    gl::bind(empty_);
    gl::drawArrays(GL_POINTS, 0, buffer.width * buffer.height);
    PBPR_GL_CHECK("the splats of the surface pass");
    mark("splats");
  }
  if (params.surface == SurfaceMode::Splats) {
    pointSprites_.use();
    gl::bindTexture(0, buffer.resolved.color(1));
    pointSprites_.set("uNormal", 0);
    gl::bindTexture(1, buffer.resolved.color(2));
    pointSprites_.set("uE1", 1);
    pointSprites_.set("uBufferSize", glm::ivec2(buffer.width, buffer.height));
    pointSprites_.set("uView", params.view);
    pointSprites_.set("uProjection", params.projection);
    pointSprites_.set("uHasColor", cloud.hasColor() ? 1 : 0);
    pointSprites_.set("uMaterial", params.materialColor);
    pointSprites_.set("uRadius", params.pointRadius);
    pointSprites_.set("uViewportHeight", static_cast<float>(targets.surface.height()));
    pointSprites_.set("uLighting", params.lighting);
    gl::PipelineState sprites;
    sprites.depthTest = true;
    sprites.programPointSize = true;
    gl::apply(sprites);
    cloud.bind();
    gl::drawArrays(GL_POINTS, 0, cloud.count());
    sprites.programPointSize = false;
    gl::apply(sprites);
    PBPR_GL_CHECK("the point sprites of the splats baseline");
    mark("point-splats");
  }
  gl::unbindVertexArray();
}

}  // namespace pbpr
