#pragma once
// The reference that pass one is measured against: a triangle mesh (e.g.
// the reconstruction of a scan) drawn with face normals into the screen
// targets, with pass one's lighting and material (Renderer::renderMesh).

#include <glm/glm.hpp>
#include <vector>

#include "gl/program.h"
#include "passes/cluster_buffer.h"
#include "passes/surface_passes.h"

namespace pbpr {

class ReferenceMeshPass {
 public:
  ReferenceMeshPass();
  /// Clears `screen`, then draws the triangles (vertices in the cloud's
  /// local frame, as pass one draws) with the view, projection, background,
  /// material and lighting of `params`.
  void execute(const std::vector<glm::vec3>& vertices, const std::vector<glm::uvec3>& triangles,
               const SurfaceParams& params, ScreenTargets& screen) const;

 private:
  gl::Program program_;
};

}  // namespace pbpr
