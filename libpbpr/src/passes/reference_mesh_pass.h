#pragma once
// The reference that pass one is measured against: a triangle mesh (e.g.
// the reconstruction of a scan) drawn into the screen targets, with pass
// one's lighting and material (Renderer::renderMesh): smooth (area-weighted
// vertex normals, interpolated) or flat (each triangle's own normal).

#include <glm/glm.hpp>
#include <vector>

#include "gl/program.h"
#include "passes/cluster_buffer.h"
#include "passes/surface_passes.h"

namespace pbpr {

/// The area-weighted normal of each vertex (the sum of its triangles'
/// unnormalised cross products, normalised; zero for a vertex of no
/// triangle or of degenerate ones only).
std::vector<glm::vec3> vertexNormals(const std::vector<glm::vec3>& vertices,
                                     const std::vector<glm::uvec3>& triangles);

class ReferenceMeshPass {
 public:
  ReferenceMeshPass();
  /// Clears `screen`, then draws the triangles (vertices in the cloud's
  /// local frame, as pass one draws) with the view, projection, background,
  /// material and lighting of `params`; `smooth`: with vertexNormals(),
  /// else with face normals.
  void execute(const std::vector<glm::vec3>& vertices, const std::vector<glm::uvec3>& triangles,
               bool smooth, const SurfaceParams& params, ScreenTargets& screen) const;

 private:
  gl::Program smooth_;
  gl::Program flat_;
};

}  // namespace pbpr
