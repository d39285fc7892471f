#pragma once
// The renderer: owns the GPU copy of a point cloud and the passes, renders
// frames into offscreen framebuffers and reads them back as cv::Mat.

#include <pbpr/camera.h>
#include <pbpr/context.h>
#include <pbpr/eibpr.h>
#include <pbpr/io.h>
#include <pbpr/painterly.h>
#include <pbpr/point_cloud.h>
#include <pbpr/splats.h>
#include <pbpr/stream.h>
#include <pbpr/style.h>

#include <cstddef>
#include <glm/glm.hpp>
#include <memory>
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

namespace pbpr {

struct PointsSettings {
  int width = 512;
  int height = 512;
  float pointSizePixels = 5.0f;
  glm::vec3 background{1.0f, 1.0f, 1.0f};        ///< RGB in [0, 1] as the image gets it (sRGB)
  bool transparentBackground = false;            ///< alpha 0 around the points; BGRA (CV_8UC4) out
  glm::vec3 materialColor{0.80f, 0.62f, 0.42f};  ///< when the points are not coloured
  /// As EibprSettings::color; Normal draws the material colour here (the
  /// preview fits no normals).
  ColorSettings color;

  /// Throws UsageError for sizes outside [1, kMaxImageSize] or a point size
  /// outside (0, 256], and for colour settings as ColorSettings::validate.
  void validate() const;
};

/// The largest width or height of an image: beyond the context's render
/// targets (often 16384) frames are drawn in tiles (Renderer::renderTiled);
/// a size whose image would not fit in memory is refused when rendered.
inline constexpr int kMaxImageSize = 65536;

/// How Renderer::renderTiled cuts an image.
struct TileOptions {
  /// Output pixels a side of a tile, its margin excluded: at least 16, and
  /// taken as the image's larger side when larger (one tile); 0: as large
  /// as the context's render targets and kTileTargetBytes allow.
  int tileSize = 0;
  /// AOVs stitched as well, into Frame::aovs (raw, as readAov gives them).
  std::vector<Aov> aovs;
};

/// The GPU memory (host memory on a software rasterizer) the per-frame
/// targets of one tile may take; an automatic tile is made smaller to fit.
inline constexpr std::size_t kTileTargetBytes = std::size_t{1} << 30;

/// A cloud made ready for a Renderer: its sampling interval measured and
/// its level of detail built (the points binned into chunks and reordered).
/// This is the CPU work of Renderer::setPointCloud; doing it here, on any
/// thread, leaves the GL thread only the upload (the viewer prepares a
/// large cloud on its loading thread and keeps drawing meanwhile).
class PreparedCloud {
 public:
  /// Validates (throws Error naming the cloud) and prepares. A Gaussian
  /// splat scene (opacities or splatScales) keeps the Gaussians that
  /// selectPaintedSplats chooses at `minOpacity` (pbpr/splats.h); the
  /// renderer chooses again when a frame's EibprSettings::minOpacity
  /// differs, from a copy of the whole scene it holds beside them.
  explicit PreparedCloud(PointCloud&& cloud);
  PreparedCloud(PointCloud&& cloud, float minOpacity);
  ~PreparedCloud();
  PreparedCloud(PreparedCloud&&) noexcept;
  PreparedCloud& operator=(PreparedCloud&&) noexcept;
  std::size_t size() const;
  const PointCloud& cloud() const;  ///< reordered

 private:
  friend class Renderer;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

namespace detail {

/// Throws Error: a moved-from Renderer was used.
[[noreturn]] void throwMovedFromRenderer();

/// The Renderer's implementation pointer: a unique_ptr whose dereference
/// throws Error, not undefined behaviour, once the Renderer was moved from.
template <typename Impl>
class RendererImplPtr {
 public:
  RendererImplPtr() = default;
  RendererImplPtr& operator=(std::unique_ptr<Impl>&& impl) noexcept {
    ptr_ = std::move(impl);
    return *this;
  }
  Impl& operator*() const { return *checked(); }
  Impl* operator->() const { return checked(); }
  Impl* get() const noexcept { return ptr_.get(); }
  void reset() noexcept { ptr_.reset(); }
  explicit operator bool() const noexcept { return ptr_ != nullptr; }

 private:
  Impl* checked() const {
    if (!ptr_) throwMovedFromRenderer();
    return ptr_.get();
  }
  std::unique_ptr<Impl> ptr_;
};

}  // namespace detail

class Renderer {
 public:
  /// The context must outlive the renderer; it is made current here.
  explicit Renderer(Context& context);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  /// A move hands the cloud, its GPU objects and the context they live in
  /// to the new Renderer (the context still has to outlive it). A
  /// moved-from Renderer holds nothing: every method but destruction and
  /// assignment throws Error; assigning a Renderer to it makes it usable.
  /// Assignment frees what this one held, in that one's context.
  Renderer(Renderer&& other) noexcept;
  Renderer& operator=(Renderer&& other) noexcept;

  /// Uploads the cloud (validated first); replaces the previous one. The
  /// renderer keeps its own copy, binned into the chunks of its level of
  /// detail (the points reordered); the rvalue overload takes the caller's
  /// cloud without a copy (what large clouds want).
  void setPointCloud(const PointCloud& cloud);
  void setPointCloud(PointCloud&& cloud);
  void setPointCloud(PreparedCloud&& prepared);
  /// Draws a cloud streamed from disk (pbpr/stream.h), replacing the
  /// previous cloud: its root node now, then before each frame the nodes
  /// that frame selects (waiting for them where the stream's options say
  /// so). The renderer shares the cloud with the caller, who may ask it
  /// for its status while frames are drawn.
  void setStreamedCloud(const std::shared_ptr<StreamedCloud>& cloud);
  /// The cloud's origin: world = origin + local position.
  const glm::dvec3& origin() const;
  /// The cloud's bounds in its local frame (relative to origin()).
  const Bounds& bounds() const;
  /// The sphere around the cloud, world coordinates (a unit sphere at 0
  /// before any cloud).
  WorldSphere boundingSphere() const;
  /// The sphere around the cloud's dense part, world coordinates
  /// (PointCloud::framingSphere: the bounding sphere unless a few stray
  /// points, under a thousandth of the cloud, are left out): what orbits
  /// (turntables, the viewer) frame, at one distance all round.
  WorldSphere framingSphere() const;

  /// A camera, world coordinates, that frames the current cloud's dense
  /// part at the given aspect ratio and vertical field of view, looking
  /// along viewDirection(up) with `up` up (Auto: upAxis()): the dense
  /// part's projected box spans 85% of the image along the axis it fills
  /// first, centred on both axes (docs/eibpr.md). Every camera the
  /// renderer takes is in world coordinates: it moves it into the cloud's
  /// frame itself.
  Camera defaultCamera(float aspect, UpAxis up = UpAxis::Auto, float fovYDegrees = 40.0f) const;
  /// The cloud's up axis: setUpAxis's, else detectUpAxis's (pbpr/splats.h):
  /// +y but for a Gaussian splat scene; a streamed cloud's is +y.
  UpAxis upAxis() const;
  /// Shows the cloud with `up` up (Auto: detectUpAxis's, the default),
  /// until the next cloud: upAxis(), defaultCamera() and the key light,
  /// which turns with it (turnedToUpAxis), follow it.
  void setUpAxis(UpAxis up);

  /// Draws the cloud as GL_POINTS, depth-tested, with a headlight-style
  /// depth cue; returns BGR8 (CV_8UC3; BGRA8 with a transparent
  /// background), top row first, settings.width x height. In one piece:
  /// throws UsageError beyond maxUntiledSize().
  cv::Mat renderPoints(const Camera& camera, const PointsSettings& settings);

  /// Pass one, E-IBPR: visibility, moments, PCA resolve, surface. Returns
  /// the shaded image and the frame's figures; the AOVs stay readable
  /// through readAov() until the next render.
  Frame render(const Camera& camera, const EibprSettings& settings);

  /// Pass one, then pass two: painterly strokes over a canvas, then the
  /// post-processing; Frame::color is the painting. The AOVs stay those of
  /// pass one. Per-pass times (profile) include "strokes" and "post".
  Frame renderPainterly(const Camera& camera, const EibprSettings& eibpr,
                        const PainterlySettings& painterly);

  /// The same two, with a style's settings (Style::eibpr, Style::painterly).
  Frame render(const Camera& camera, const Style& style);
  Frame renderPainterly(const Camera& camera, const Style& style);

  /// render() (painterly null) or renderPainterly() in tiles, stitched: the
  /// same image as in one piece, at sizes up to kMaxImageSize. One camera,
  /// each tile an off-centre part of its frustum drawn with a margin as
  /// wide as the largest stroke and the post's filters, then cropped; pass
  /// one's s, buffer grid, point selection and strokes are the whole
  /// image's (docs/eibpr.md, "Large images: tiles"). render() and
  /// renderPainterly() call it themselves for images beyond
  /// maxUntiledSize(); readAov() then throws: the AOVs of a tiled frame are
  /// those TileOptions::aovs asks for, in Frame::aovs. Throws Error when
  /// the image would not fit in memory.
  Frame renderTiled(const Camera& camera, const EibprSettings& eibpr,
                    const PainterlySettings* painterly, const TileOptions& tiles = {});
  /// The largest width and height drawn in one piece at `ssaa` (the
  /// context's GL_MAX_TEXTURE_SIZE, GL_MAX_RENDERBUFFER_SIZE and
  /// GL_MAX_VIEWPORT_DIMS over ssaa).
  int maxUntiledSize(int ssaa = 1) const;
  /// Whether a frame of `settings` is better drawn by renderTiled: beyond
  /// maxUntiledSize(), or its per-frame targets in one piece above
  /// kTileTargetBytes (pbpr-batch asks; render() tiles only beyond the
  /// render targets, so that readAov keeps reading the frames it can hold).
  bool shouldTile(const EibprSettings& settings) const;

  /// How renderMesh() shades: Smooth interpolates area-weighted vertex
  /// normals (the surface the triangles approximate), Flat gives each
  /// triangle its own normal (the facets themselves).
  enum class MeshShading { Smooth, Flat };
  /// Draws a triangle mesh (world coordinates; e.g. loadMesh() of a
  /// reconstruction) into the same targets and with the same camera
  /// conventions, lighting and material as render(): the reference that
  /// pass one is measured against. readAov() then reads it.
  Frame renderMesh(const TriangleMesh& mesh, const Camera& camera, const EibprSettings& settings,
                   MeshShading shading = MeshShading::Smooth);

  /// An AOV of the last render(), width x height, top row first, raw:
  /// Color CV_8UC3 (BGR); Normal and E1 CV_32FC3 eye-space (x, y, z), zero
  /// on the background; Depth CV_32FC1 linear eye depth (0 background);
  /// Count CV_32FC1 points in the cluster behind each pixel.
  cv::Mat readAov(Aov aov) const;

  /// The resolved cluster buffer of the last render(), buffer resolution,
  /// top row first, CV_32FC4 each: position (xyz eye, own count), normal
  /// (xyz, variation), e1 (xyz, anisotropy), colour (rgb, valid),
  /// eigenvalues (ascending, points).
  std::vector<cv::Mat> readClusterBuffer() const;

  /// Bytes of GPU memory the renderer holds: the points, the anchors, the
  /// buffer and the screen targets.
  std::size_t gpuBytes() const;

  /// True when the context offers OpenGL 4.3 (the compute point path).
  bool computeAvailable() const;

  /// The sampling interval in use (the cloud's, or estimated when it had none).
  double samplingInterval() const;

 private:
  struct Impl;
  detail::RendererImplPtr<Impl> impl_;
};

}  // namespace pbpr
