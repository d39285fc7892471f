#pragma once
// Steps 3 and 4 of E-IBPR: the PCA resolve over the buffer, then the
// surface magnified to the screen (mesh, splats, or both), shaded.

#include <pbpr/eibpr.h>

#include <glm/glm.hpp>

#include "gl/program.h"
#include "passes/cluster_buffer.h"
#include "passes/gpu_point_cloud.h"

namespace pbpr {

struct ResolveParams {
  glm::mat4 projection{1.0f};
  float gamma = 0.0f;
  int neighbourhood = 3;
  NormalMode normals = NormalMode::Pca;
};

class PcaResolvePass {
 public:
  PcaResolvePass();
  /// Reads buffer.visibility and buffer.moments, writes buffer.resolved.
  void execute(ClusterBuffer& buffer, const ResolveParams& params) const;

 private:
  gl::Program program_;
  gl::VertexArray empty_;
};

struct SurfaceParams {
  glm::mat4 view{1.0f};
  glm::mat4 projection{1.0f};
  float gamma = 0.0f;
  float edgeTau = 0.3f;
  float splatScale = 1.0f;
  float pointRadius = 0.0f;  ///< world radius of the splats-only baseline's sprites
  SurfaceMode surface = SurfaceMode::Hybrid;
  glm::vec3 background{1.0f};
  glm::vec3 materialColor{0.8f};
  glm::vec4 lighting{0.18f, 0.82f, 0.18f, 32.0f};
};

class SurfacePass {
 public:
  SurfacePass();
  /// Draws into `targets` (cleared first) from buffer.resolved; the splats
  /// baseline also draws `cloud`'s points.
  void execute(const ClusterBuffer& buffer, const GpuPointCloud& cloud, ScreenTargets& targets,
               const SurfaceParams& params) const;

 private:
  void bindResolved(const gl::Program& program, const ClusterBuffer& buffer) const;
  gl::Program mesh_;
  gl::Program splats_;
  gl::Program pointSprites_;
  gl::VertexArray empty_;
};

}  // namespace pbpr
