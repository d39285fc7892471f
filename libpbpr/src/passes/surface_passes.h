#pragma once
// Steps 3 and 4 of E-IBPR: the PCA resolve over the buffer, then the
// surface magnified to the screen (mesh, splats, or both), shaded.

#include <pbpr/eibpr.h>

#include <functional>
#include <glm/glm.hpp>
#include <memory>

#include "gl/program.h"
#include "passes/cluster_buffer.h"
#include "passes/gpu_point_cloud.h"

namespace pbpr {

struct ResolveParams {
  glm::mat4 projection{1.0f};
  bool momentsInStorage = false;  ///< the compute path's buffers (bound), not textures
  bool hasColor = false;
  glm::vec3 materialColor{0.8f};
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
  mutable std::unique_ptr<gl::Program> storageProgram_;  // GL 4.3, made on first use
  gl::VertexArray empty_;
};

struct SurfaceParams {
  glm::mat4 view{1.0f};
  glm::mat4 projection{1.0f};
  float gamma = 0.0f;
  float edgeTau = 0.3f;
  float splatScale = 1.0f;
  float fallbackDepth = 1.0f;  ///< eye depth for the vertices of empty buffer pixels
  float pointRadius = 0.0f;    ///< world radius of the splats-only baseline's sprites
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
               const SurfaceParams& params, const std::function<void(const char*)>& mark) const;

 private:
  void bindResolved(const gl::Program& program, const ClusterBuffer& buffer) const;
  void bindLinks(const gl::Program& program, const ClusterBuffer& buffer) const;
  gl::Program topology_;
  gl::Program mesh_;
  gl::Program splats_;
  gl::Program pointSprites_;
  gl::VertexArray empty_;
};

}  // namespace pbpr
