#pragma once
// The renderer's state (Renderer::Impl), shared by the files that make a
// frame: renderer.cpp (one frame, the passes in order) and tiled_render.cpp
// (an image beyond the context's render targets, frame by frame in tiles).

#include <pbpr/renderer.h>

#include <memory>
#include <optional>

#include "attribute_colors.h"
#include "image/srgb.h"
#include "lod/point_lod.h"
#include "painterly/anchors.h"
#include "painterly/strokes.h"
#include "passes/cluster_buffer.h"
#include "passes/frame_targets.h"
#include "passes/frame_window.h"
#include "passes/gpu_point_cloud.h"
#include "passes/point_accumulation.h"
#include "passes/point_preview_pass.h"
#include "passes/reference_mesh_pass.h"
#include "passes/surface_passes.h"

namespace pbpr {

/// What pass one's colour target is cleared to: the background in linear
/// light, or nothing (alpha 0) when it is transparent.
inline glm::vec4 clearColorOf(const EibprSettings& settings) {
  return settings.transparentBackground ? glm::vec4(0.0f)
                                        : glm::vec4(srgbToLinear(settings.background), 1.0f);
}

struct Renderer::Impl {
  explicit Impl(Context& c) : context(c), info(c.info()), targets(gl::queryTargetLimits()) {}
  Context& context;
  GlInfo info;

  // The cloud, reordered by the LOD build, and what was measured of it.
  PointCloud host;
  PointLod lod;
  StrokeAnchors anchors;
  std::optional<GpuPointCloud> cloud;
  Bounds bounds;
  BoundingSphere sphere{glm::vec3(0.0f), 1.0f};   // for an empty renderer: the unit sphere
  BoundingSphere framing{glm::vec3(0.0f), 1.0f};  // the dense part's (framing.h)
  double samplingInterval = 0.0;
  glm::dvec3 origin{0.0};
  ShownAttributes attributes;  // colour by attribute, the file's normals (attribute_colors.h)

  // The passes, made on first use.
  std::unique_ptr<PointPreviewPass> preview;
  std::unique_ptr<RasterPointAccumulation> rasterPoints;
  std::unique_ptr<ComputePointAccumulation> computePoints;
  std::unique_ptr<PcaResolvePass> resolve;
  std::unique_ptr<TopologyPass> topology;
  std::unique_ptr<SurfacePass> surface;
  std::unique_ptr<ReferenceMeshPass> referenceMesh;
  std::unique_ptr<StrokePass> strokes;

  // The targets, made for the size asked: the buffer, the screen and the
  // canvas at ssaa x the output size and their reductions (frame_targets.h),
  // the points preview's.
  std::unique_ptr<ClusterBuffer> buffer;
  FrameTargets targets;
  gl::Framebuffer previewTarget{gl::NoCreate};

  template <typename T>
  static T& made(std::unique_ptr<T>& pass) {
    if (!pass) pass = std::make_unique<T>();
    return *pass;
  }
  ClusterBuffer& bufferOf(int w, int h) {
    if (!buffer || buffer->width != w || buffer->height != h)
      buffer = std::make_unique<ClusterBuffer>(w, h);
    return *buffer;
  }
  /// The compute path when asked and offered (Auto: when offered).
  PointAccumulation& accumulation(PointPath path, FrameStats& stats);
  /// The camera in the cloud's local frame, its clip planes set.
  Camera local(const Camera& camera) const {
    return camera.relativeTo(origin).withClipPlanesFor(sphere.centre, sphere.radius);
  }
  /// One frame; with a window, the part of a tiled image it names, with
  /// no post-processing (its tiled frame posts the stitched image).
  Frame frame(const Camera& camera, const EibprSettings& settings,
              const PainterlySettings* painterly, const FrameWindow* window = nullptr);
  /// An image in tiles (tiled_render.cpp).
  Frame tiledFrame(const Camera& camera, const EibprSettings& settings,
                   const PainterlySettings* painterly, const TileOptions& options);
  /// Renderer::maxUntiledSize, Renderer::shouldTile.
  int maxUntiledSize(int ssaa) const;
  bool shouldTile(const EibprSettings& settings) const;
  bool lastFrameTiled = false;  ///< readAov has nothing of the whole image
  /// Throws when points in view reached no buffer pixel.
  void guardAgainstBlank(const PointAccumulation& points, const PointSelection& selection,
                         const glm::mat4& viewProjection, PointPath path) const;
  cv::Mat readAov(Aov aov) const;
  std::size_t gpuBytes() const;
};

}  // namespace pbpr
