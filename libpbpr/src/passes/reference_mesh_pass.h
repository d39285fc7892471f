#pragma once
// The reference that pass one is measured against: a triangle mesh (e.g.
// the reconstruction of a scan) drawn with face normals into the screen
// targets, with pass one's lighting and material (Renderer::renderMesh).

#include <glm/glm.hpp>
#include <vector>

#include "gl/program.h"
#include "passes/cluster_buffer.h"

namespace pbpr {

struct ReferenceMeshParams {
  glm::mat4 view{1.0f};
  glm::mat4 projection{1.0f};
  glm::vec3 background{1.0f};
  glm::vec3 materialColor{0.8f};
  glm::vec4 lighting{0.18f, 0.82f, 0.18f, 32.0f};
};

class ReferenceMeshPass {
 public:
  ReferenceMeshPass();
  /// Clears `screen`, then draws the triangles (vertices in the cloud's
  /// local frame, as pass one draws).
  void execute(const std::vector<glm::vec3>& vertices, const std::vector<glm::uvec3>& triangles,
               const ReferenceMeshParams& params, ScreenTargets& screen) const;

 private:
  gl::Program program_;
};

}  // namespace pbpr
