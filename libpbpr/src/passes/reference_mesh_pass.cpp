#include "passes/reference_mesh_pass.h"

#include "gl/check.h"
#include "gl/state.h"

namespace pbpr {

ReferenceMeshPass::ReferenceMeshPass()
    : program_({{GL_VERTEX_SHADER, "refmesh.vert"},
                {GL_FRAGMENT_SHADER, "surface.frag", {{"FLAT_NORMAL", "1"}}, 330,
                 {"color.glsl", "lighting.glsl"}}}) {}

void ReferenceMeshPass::execute(const std::vector<glm::vec3>& vertices,
                                const std::vector<glm::uvec3>& triangles,
                                const SurfaceParams& params, ScreenTargets& screen) const {
  gl::VertexArray vao;
  gl::Buffer positions;
  gl::Buffer indices;
  gl::bind(vao);
  positions.setData(GL_ARRAY_BUFFER, vertices.data(), vertices.size() * sizeof(glm::vec3));
  gl::vertexAttribute(location(PointAttribute::Position), 3, GL_FLOAT, false, sizeof(glm::vec3),
                      0);
  indices.setData(GL_ELEMENT_ARRAY_BUFFER, triangles.data(), triangles.size() * sizeof(glm::uvec3));

  screen.beginSurface(params.background);
  program_.use();
  program_.set("uView", params.view);
  program_.set("uProjection", params.projection);
  program_.set("uMaterial", params.materialColor);
  program_.set("uLighting", params.lighting);
  program_.set("uLight", params.light);
  gl::drawElements(GL_TRIANGLES, static_cast<GLsizei>(triangles.size() * 3));
  gl::unbindVertexArray();
  gl::apply(gl::PipelineState{});
  PBPR_GL_CHECK("drawing a reference mesh");
}

}  // namespace pbpr
