#pragma once
// Steps 3 and 4 of E-IBPR: the PCA resolve over the buffer, the topology
// (which buffer neighbours join into the mesh), then the surface magnified
// to the screen (mesh, splats, or the splats-only baseline), shaded. Each
// step takes what it reads as const and what it writes as non-const.

#include <pbpr/eibpr.h>

#include <glm/glm.hpp>
#include <memory>

#include "gl/program.h"
#include "passes/cluster_buffer.h"
#include "passes/frame_setup.h"
#include "passes/gpu_point_cloud.h"

namespace pbpr {

struct ResolveParams {
  glm::mat4 projection{1.0f};       ///< the buffer's
  glm::vec2 frameBufferSize{0.0f};  ///< the whole image's buffer (AccumulationParams); 0: own
  bool hasColor = false;
  glm::vec3 materialColor{0.8f};
  float gamma = 0.0f;
  int neighbourhood = 0;              ///< fixed k; 0: adaptive
  float neighbourhoodPoints = 40.0f;  ///< the adaptive neighbourhood's target
  NormalMode normals = NormalMode::Pca;
};

class PcaResolvePass {
 public:
  PcaResolvePass();
  /// Reads steps 1 and 2 (textures or storage, as they were filled),
  /// writes `resolved`.
  void execute(const NearestDepth& depth, const MomentSums& moments, const ResolveParams& params,
               ResolvedBuffer& resolved) const;

 private:
  // The programs for the moments' form (textures, or GL 4.3 storage), each
  // with the switches of the neighbourhood (fixed k, or adaptive) and the
  // normals (PCA, average, the file's).
  gl::ProgramVariants textures_;
  gl::ProgramVariants storage_;
  gl::VertexArray empty_;
};

class TopologyPass {
 public:
  TopologyPass();
  /// Reads `resolved`, writes `links`: bit 0 valid, the joins to the
  /// neighbours, bit 4 "needs a splat" (topology.frag); small islands
  /// (PBPR_TOPOLOGY_ISLAND) left out when `removeIslands`.
  void execute(const ResolvedBuffer& resolved, float gamma, float edgeTau, bool removeIslands,
               LinkTarget& links) const;

 private:
  gl::Program program_;
  gl::VertexArray empty_;
};

struct SurfaceParams {
  glm::mat4 view{1.0f};
  glm::mat4 projection{1.0f};  ///< the screen's
  /// The buffer's (the resolved buffer's rays and footprints): the screen's
  /// but for a tile, whose buffer spans whole pixels of the whole image's.
  glm::mat4 bufferProjection{1.0f};
  float gamma = 0.0f;
  float splatScale = 1.0f;
  float fallbackDepth = 1.0f;     ///< eye depth for the vertices of empty buffer pixels
  float pointRadius = 0.0f;       ///< world radius of the splats-only baseline's sprites
  float pixelScale = 1.0f;        ///< target pixels per output pixel along x and y (ssaa)
  glm::vec4 background{1.0f};     ///< linear, premultiplied (alpha 0: transparent)
  glm::vec3 materialColor{0.8f};  ///< linear
  glm::vec4 lighting{0.18f, 0.82f, 0.18f, 32.0f};
  glm::vec4 light{0.0f, 0.0f, 1.0f,
                  0.0f};     ///< SettingsShading::eyeLight(): toward it, 1 key / 0 headlight
  bool normalColor = false;  ///< colour = the world normal, 0.5 + 0.5 n (ColorMode::Normal)
};

/// The surface's parameters for a frame.
SurfaceParams surfaceParams(const FrameSetup& setup);

/// The surface on the screen. mesh() and pointSprites() clear `screen`
/// first; splats() draws over the mesh.
class SurfacePass {
 public:
  SurfacePass();
  /// Reads `resolved` and `links`: two triangles per joined 2 x 2 block.
  void mesh(const ResolvedBuffer& resolved, const LinkTarget& links, const SurfaceParams& params,
            ScreenTargets& screen);
  /// Reads `resolved` and `links`: oriented splats where the mesh has holes.
  void splats(const ResolvedBuffer& resolved, const LinkTarget& links, const SurfaceParams& params,
              ScreenTargets& screen) const;
  /// The splats-only baseline: reads every point of `cloud` and `resolved`.
  void pointSprites(const GpuPointCloud& cloud, const ResolvedBuffer& resolved,
                    const SurfaceParams& params, ScreenTargets& screen) const;

 private:
  // Each with the switch NORMAL_COLOR (--color normal).
  gl::ProgramVariants mesh_;
  gl::ProgramVariants splats_;
  gl::ProgramVariants pointSprites_;
  gl::VertexArray empty_;
  // The buffer's grid as triangles: no attributes, an element buffer of 2
  // triangles per 2 x 2 block, made for the buffer's size.
  gl::VertexArray grid_;
  gl::Buffer gridIndices_;
  GLsizei gridIndexCount_ = 0;
  glm::ivec2 gridSize_{0, 0};
};

/// Steps 3 and 4 into `graph`: the resolve, the topology and the surface
/// the settings ask for (mesh, mesh and splats, or the splats baseline).
struct SurfaceSteps {
  PcaResolvePass& resolve;
  TopologyPass& topology;
  SurfacePass& surface;
};
void declareSurfacePasses(FrameGraph& graph, const SurfaceSteps& steps, const FrameSetup& setup,
                          const FrameResources& res);

}  // namespace pbpr
