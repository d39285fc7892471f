#pragma once
// The renderer's state (Renderer::Impl), shared by the files that make a
// frame: renderer.cpp (one frame, its graph of passes) and tiled_render.cpp
// (an image beyond the context's render targets, frame by frame in tiles).

#include <pbpr/post.h>
#include <pbpr/renderer.h>

#include <cmath>
#include <memory>
#include <optional>

#include "attribute_colors.h"
#include "lod/point_lod.h"
#include "painterly/anchors.h"
#include "painterly/pass_two.h"
#include "painterly/strokes.h"
#include "passes/downsample_pass.h"
#include "passes/frame_graph.h"
#include "passes/frame_setup.h"
#include "passes/frame_targets.h"
#include "passes/frame_window.h"
#include "passes/gpu_point_cloud.h"
#include "passes/point_accumulation.h"
#include "passes/point_preview_pass.h"
#include "passes/reference_mesh_pass.h"
#include "passes/surface_passes.h"
#include "stream/streamed_cloud.h"

namespace pbpr {

struct TileStitch;  // tiled_render.cpp

struct Renderer::Impl {
  explicit Impl(Context& c) : context(c), info(c.info()), limits(gl::queryTargetLimits()) {}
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
  std::vector<glm::vec3> framingOutline;          // its points the default camera fits
  double samplingInterval = 0.0;
  glm::dvec3 origin{0.0};
  UpAxis up = UpAxis::PosY;          // shown with: setUpAxis's, else detectedUp
  UpAxis detectedUp = UpAxis::PosY;  // detectUpAxis of host
  // A Gaussian splat scene whole, and the minimum opacity host's Gaussians
  // were chosen at (PreparedCloud): a frame at another chooses again.
  std::optional<PointCloud> splatScene;
  float splatMinOpacity = kDefaultMinOpacity;
  ShownAttributes attributes;  // colour by attribute, the file's normals (attribute_colors.h)
  SettingsShading shading;     // the settings' colours and light (frame_setup.h)

  // A streamed cloud (renderer_stream.cpp): host and lod then hold the
  // nodes a frame selected, one chunk each; streamRoot the root alone,
  // where every waiting frame's selection starts.
  struct StreamedNodes {
    PointCloud host;
    PointLod lod;
    std::vector<std::uint32_t> shown;
  };
  std::shared_ptr<StreamedCloud::Impl> stream;
  std::vector<std::uint32_t> streamShown;  // the nodes in host, key order
  StreamedNodes streamRoot;
  /// Takes a prepared cloud's parts (Renderer::setPointCloud).
  void install(PreparedCloud::Impl& prepared);
  /// Before a frame of a splat scene whose Gaussians were chosen at
  /// another minimum opacity: chooses them again, at `minOpacity`.
  void chooseSplats(float minOpacity);
  /// Before a frame of a streamed cloud: the nodes its camera and settings
  /// select, in host, lod and the GPU copy (made again only when they
  /// change). A waiting stream selects from the root up, each round
  /// planned on the nodes the last one selected, until the selection
  /// repeats (at most kStreamRounds), and waits for the nodes; else one
  /// round on what is drawn, with the nodes in memory.
  void followStream(const Camera& camera, const EibprSettings& settings);
  /// The level-of-detail view a frame of `settings` plans over the
  /// chunks `chunks` of `positions` (frameCamera, planningView,
  /// planPassOne).
  LodView streamView(const Camera& camera, const EibprSettings& settings, const PointLod& chunks,
                     const std::vector<glm::vec3>& positions) const;
  static constexpr int kStreamRounds = 12;

  // The passes, made on first use.
  std::unique_ptr<PointPreviewPass> preview;
  std::unique_ptr<RasterPointAccumulation> rasterPoints;
  std::unique_ptr<ComputePointAccumulation> computePoints;
  std::unique_ptr<PcaResolvePass> resolve;
  std::unique_ptr<TopologyPass> topology;
  std::unique_ptr<SurfacePass> surface;
  std::unique_ptr<ReferenceMeshPass> referenceMesh;
  std::unique_ptr<StrokePass> strokes;
  std::unique_ptr<DownsamplePass> downsample;

  // The frames' targets, kept by their graphs' pool from frame to frame
  // (the buffer, the screen and the canvas at ssaa x the output size and
  // their reductions), what the last frame left for readAov, and the
  // points preview's target.
  gl::TargetLimits limits;
  TargetPool pool;
  FrameOutputs outputs{pool};
  gl::Framebuffer previewTarget{gl::NoCreate};

  template <typename T>
  static T& made(std::unique_ptr<T>& pass) {
    if (!pass) pass = std::make_unique<T>();
    return *pass;
  }
  /// The compute path when asked and offered (Auto: when offered).
  PointAccumulation& accumulation(PointPath path, FrameStats& stats);
  /// The camera in the cloud's local frame, its clip planes set.
  Camera local(const Camera& camera) const {
    return camera.relativeTo(origin).withClipPlanesFor(sphere.centre, sphere.radius);
  }
  /// local(), and for a camera inside the cloud whose clip planes were
  /// left to the renderer, planes around the chunks it sees
  /// (clipPlanesForChunksInView).
  Camera frameCamera(const Camera& camera, const EibprSettings& settings) const;
  /// What a frame at `settings` draws with that depends on the cloud and
  /// the settings alone (the shown colours, the file's normals, the
  /// shading), made again only where they changed: once per call of the
  /// public interface, before its frame or tiles.
  void prepare(const EibprSettings& settings);
  /// The grain's placement (post.h) for a frame of `local` (the cloud's
  /// frame): pinned to the scene's centre, its nominal size at the default
  /// framing distance (Camera::framing at 40 degrees).
  CanvasView canvasView(const Camera& local) const {
    const double radius = sphere.radius > 0.0f ? sphere.radius : 1.0;
    return {local, glm::dvec3(sphere.centre), radius / std::sin(glm::radians(20.0))};
  }
  CloudFacts cloudFacts() const {
    return {sphere, samplingInterval, lod, host.positions, cloud && cloud->hasColor()};
  }
  /// Throws pbpr::Error naming the cloud when it has points but fewer than
  /// a surface needs (resolve.frag's kMinSupport, 3): the surface effects
  /// would draw nothing of it.
  void requireSurfacePoints() const;
  /// One frame (prepare() first); with a window, the part of a tiled image
  /// it names, with no post-processing (its tiled frame posts the stitched
  /// image).
  Frame frame(const Camera& camera, const EibprSettings& settings,
              const PainterlySettings* painterly, const FrameWindow* window = nullptr);
  /// The frame's passes into `graph`, in the order of design.md.
  void declarePasses(FrameGraph& graph, const FrameSetup& setup, const FrameResources& res,
                     PointAccumulation& accumulate, const PainterlySettings* painterly);
  /// The frame's figures once its graph ran.
  void finishFrame(Frame& frame, const FrameSetup& setup, const FrameGraph& graph,
                   const FrameResources& res, const PointAccumulation& accumulate, bool painterly);
  /// An image in tiles (tiled_render.cpp): each tile's margin, then each
  /// tile drawn and stitched.
  Frame tiledFrame(const Camera& camera, const EibprSettings& settings,
                   const PainterlySettings* painterly, const TileOptions& options);
  int tileMargin(const Camera& camera, const EibprSettings& settings,
                 const PainterlySettings* painterly) const;
  void stitchTile(const Camera& camera, const EibprSettings& settings,
                  const PainterlySettings* painterly, glm::ivec2 lo, glm::ivec2 hi, int margin,
                  bool first, TileStitch& out);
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
