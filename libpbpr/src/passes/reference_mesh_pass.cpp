#include "passes/reference_mesh_pass.h"

#include "gl/check.h"
#include "gl/state.h"

namespace pbpr {

std::vector<glm::vec3> vertexNormals(const std::vector<glm::vec3>& vertices,
                                     const std::vector<glm::uvec3>& triangles) {
  std::vector<glm::vec3> normals(vertices.size(), glm::vec3(0.0f));
  for (const glm::uvec3& t : triangles) {
    // Twice the triangle's area times its normal: larger faces weigh more.
    const glm::vec3 n = glm::cross(vertices[t.y] - vertices[t.x], vertices[t.z] - vertices[t.x]);
    normals[t.x] += n;
    normals[t.y] += n;
    normals[t.z] += n;
  }
  for (glm::vec3& n : normals) {
    const float length = glm::length(n);
    n = length > 0.0f ? n / length : glm::vec3(0.0f);
  }
  return normals;
}

ReferenceMeshPass::ReferenceMeshPass()
    : smooth_({{GL_VERTEX_SHADER, "refmesh.vert"},
               {GL_FRAGMENT_SHADER, "surface.frag", {}, 330, {"color.glsl", "lighting.glsl"}}}),
      flat_({{GL_VERTEX_SHADER, "refmesh.vert"},
             {GL_FRAGMENT_SHADER,
              "surface.frag",
              {{"FLAT_NORMAL", "1"}},
              330,
              {"color.glsl", "lighting.glsl"}}}) {}

void ReferenceMeshPass::execute(const std::vector<glm::vec3>& vertices,
                                const std::vector<glm::uvec3>& triangles, bool smooth,
                                const SurfaceParams& params, ScreenTargets& screen) const {
  gl::VertexArray vao;
  gl::Buffer positions;
  gl::Buffer indices;
  gl::bind(vao);
  positions.setData(GL_ARRAY_BUFFER, vertices.data(), vertices.size() * sizeof(glm::vec3));
  gl::vertexAttribute(location(PointAttribute::Position), 3, GL_FLOAT, false, sizeof(glm::vec3), 0);
  // Flat: no normals (the fragment stage takes the face normal from the
  // derivatives of the eye position).
  gl::Buffer normals;
  if (smooth) {
    const std::vector<glm::vec3> n = vertexNormals(vertices, triangles);
    normals.setData(GL_ARRAY_BUFFER, n.data(), n.size() * sizeof(glm::vec3));
    gl::vertexAttribute(location(PointAttribute::Normal), 3, GL_FLOAT, false, sizeof(glm::vec3), 0);
  }
  indices.setData(GL_ELEMENT_ARRAY_BUFFER, triangles.data(), triangles.size() * sizeof(glm::uvec3));

  screen.beginSurface(params.background);
  const gl::Program& program = smooth ? smooth_ : flat_;
  program.use();
  program.set("uView", params.view);
  program.set("uProjection", params.projection);
  program.set("uMaterial", params.materialColor);
  program.set("uLighting", params.lighting);
  program.set("uLight", params.light);
  gl::drawElements(GL_TRIANGLES, static_cast<GLsizei>(triangles.size() * 3));
  gl::unbindVertexArray();
  gl::apply(gl::PipelineState{});
  PBPR_GL_CHECK("drawing a reference mesh");
}

}  // namespace pbpr
