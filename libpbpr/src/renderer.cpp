#include <pbpr/point_frames.h>
#include <pbpr/error.h>
#include <pbpr/post.h>
#include <pbpr/renderer.h>

#include <chrono>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>

#include "gl/check.h"
#include "gl/compute.h"
#include "gl/objects.h"
#include "gl/state.h"
#include "lod/point_lod.h"
#include "painterly/strokes.h"
#include "passes/cluster_buffer.h"
#include "passes/gpu_point_cloud.h"
#include "passes/pass_one_params.h"
#include "passes/point_accumulation.h"
#include "passes/point_preview_pass.h"
#include "passes/surface_passes.h"

namespace pbpr {

void PointsSettings::validate() const {
  if (width < 1 || height < 1 || width > kMaxImageSize || height > kMaxImageSize) {
    throw UsageError("image size " + std::to_string(width) + " x " + std::to_string(height) +
                     " is outside 1 .. " + std::to_string(kMaxImageSize));
  }
  if (!(pointSizePixels > 0.0f && pointSizePixels <= 256.0f)) {
    throw UsageError("point size must be in (0, 256] pixels, got " +
                     std::to_string(pointSizePixels));
  }
}

struct Renderer::Impl {
  explicit Impl(Context& c) : context(c), info(c.info()) {}
  Context& context;
  GlInfo info;
  PointPreviewPass pointsPass;
  PointCloud host;  ///< the cloud, reordered by the LOD build (anchors are drawn from it)
  PointLod lod;
  std::optional<GpuPointCloud> cloud;
  Bounds bounds;
  BoundingSphere sphere{glm::vec3(0.0f), 1.0f};  // for an empty renderer: the unit sphere
  double samplingInterval = 0.0;
  glm::dvec3 origin{0.0};
  gl::Framebuffer target{gl::NoCreate};
  std::unique_ptr<gl::Program> meshProgram;

  // E-IBPR, created on first use.
  std::unique_ptr<RasterPointAccumulation> rasterPoints;
  std::unique_ptr<PointAccumulation> computePoints;
  std::unique_ptr<PcaResolvePass> resolve;
  std::unique_ptr<SurfacePass> surface;
  std::unique_ptr<ClusterBuffer> buffer;
  std::unique_ptr<ScreenTargets> screen;

  // What the last render() ran with, for pass two.
  glm::mat4 lastView{1.0f};
  glm::mat4 lastProjection{1.0f};
  float lastReferenceDepth = 1.0f;
  std::size_t pointCount = 0;

  // Pass two, created on first use.
  std::unique_ptr<StrokePass> strokes;
  gl::Framebuffer canvas{gl::NoCreate};
  /// The points strokes are anchored to: the cloud itself up to
  /// kAnchorPoolPoints, else a uniform subsample of it (the prefixes of the
  /// LOD's chunks), with their frames; prepared on the first painterly frame.
  std::optional<GpuPointCloud> anchorCloud;
  PointCloud anchorSource;  ///< up to kAnchorPoolPoints: the cloud in its input order
  PointCloud anchorPool;    ///< the anchors' positions (the estimator's kd-tree is over them)
  std::unique_ptr<PointFrameEstimator> frameEstimator;
  PointFrames anchorFrames;  ///< computed where anchorHasFrame is set
  std::vector<bool> anchorHasFrame;
  std::size_t anchorCount = 0;
  bool anchorsReady = false;
  float lowDensity = 1.0f;

  GpuPointCloud& anchors() { return *anchorCloud; }
};

namespace {
// Anchored strokes need a point pool whose per-point frames (16 nearest
// neighbours each) are computed once. A million points hold strokes for
// images far beyond 1024 x 1024 at every layer, in about two seconds.
constexpr std::size_t kAnchorPoolPoints = 1000000;
}  // namespace

namespace {
using Clock = std::chrono::steady_clock;
double msBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
}  // namespace

Renderer::Renderer(Context& context) {
  context.makeCurrent();
  impl_ = std::make_unique<Impl>(context);
}

Renderer::~Renderer() {
  if (impl_) impl_->context.makeCurrent();  // GL objects die with their context current
}

void Renderer::setPointCloud(const PointCloud& cloud) {
  PointCloud copy = cloud;  // PreparedCloud validates it
  setPointCloud(std::move(copy));
}

struct PreparedCloud::Impl {
  PointCloud cloud;
  PointLod lod;
  PointCloud anchorSource;  ///< up to kAnchorPoolPoints: positions and colours in input order
};

PreparedCloud::PreparedCloud(PointCloud&& cloud) : impl_(std::make_unique<Impl>()) {
  cloud.validate();
  if (cloud.samplingInterval <= 0.0 && cloud.size() >= 2) computeSamplingInterval(cloud);
  if (cloud.size() <= kAnchorPoolPoints) {
    // The anchors keep the input's order: a cloud's strokes do not depend
    // on how the level of detail binned its points.
    impl_->anchorSource.positions = cloud.positions;
    impl_->anchorSource.colors = cloud.colors;
  }
  impl_->cloud = std::move(cloud);
  impl_->lod = buildPointLod(impl_->cloud);
}
PreparedCloud::~PreparedCloud() = default;
PreparedCloud::PreparedCloud(PreparedCloud&&) noexcept = default;
PreparedCloud& PreparedCloud::operator=(PreparedCloud&&) noexcept = default;
std::size_t PreparedCloud::size() const {
  return impl_ ? impl_->cloud.size() : 0;
}
const PointCloud& PreparedCloud::cloud() const {
  return impl_->cloud;
}

void Renderer::setPointCloud(PointCloud&& cloud) {
  setPointCloud(PreparedCloud(std::move(cloud)));
}

void Renderer::setPointCloud(PreparedCloud&& prepared) {
  if (!prepared.impl_) throw Error("setPointCloud: a moved-from PreparedCloud");
  Impl& s = *impl_;
  PreparedCloud::Impl& p = *prepared.impl_;
  s.context.makeCurrent();
  s.cloud.reset();
  s.anchorCloud.reset();
  s.frameEstimator.reset();
  s.anchorPool = PointCloud{};
  s.anchorFrames = PointFrames{};
  s.anchorHasFrame.clear();
  s.anchorsReady = false;
  s.anchorCount = 0;
  s.host = std::move(p.cloud);
  s.lod = std::move(p.lod);
  s.anchorSource = std::move(p.anchorSource);
  prepared.impl_.reset();
  s.bounds = s.host.bounds();
  s.sphere = s.host.empty() ? BoundingSphere{glm::vec3(0.0f), 1.0f} : s.host.boundingSphere();
  s.origin = s.host.origin;
  s.pointCount = s.host.size();
  s.samplingInterval = s.host.samplingInterval;
  s.cloud.emplace(s.host);
  if (s.samplingInterval <= 0.0) {
    // One point, or all at one place: a scale from the extent, or unity.
    s.samplingInterval = s.sphere.radius > 0.0f ? s.sphere.radius * 1e-2 : 1e-2;
  }
}

const glm::dvec3& Renderer::origin() const {
  return impl_->origin;
}

const Bounds& Renderer::bounds() const {
  return impl_->bounds;
}
const BoundingSphere& Renderer::boundingSphere() const {
  return impl_->sphere;
}

Camera Renderer::defaultCamera(float aspect) const {
  return Camera::framing(impl_->sphere.centre, impl_->sphere.radius, aspect);
}

double Renderer::samplingInterval() const {
  return impl_->samplingInterval;
}

bool Renderer::computeAvailable() const {
  return impl_->info.hasCompute;
}

Frame Renderer::render(const Camera& camera, const EibprSettings& settings) {
  return renderPassOne(camera, settings, true);
}

Frame Renderer::renderPassOne(const Camera& cameraIn, const EibprSettings& settings,
                              bool readColor) {
  settings.validate();
  cameraIn.validate();
  Impl& s = *impl_;
  s.context.makeCurrent();
  const auto start = Clock::now();
  Frame frame;
  FrameStats& stats = frame.stats;
  auto last = start;
  auto mark = [&](const char* name) {
    if (!settings.profile) return;
    gl::finish();
    const auto now = Clock::now();
    stats.passMs.emplace_back(name, msBetween(last, now));
    last = now;
  };

  const glm::vec3 centre = s.sphere.centre;
  const float radius = s.sphere.radius;
  const Camera camera = cameraIn.withClipPlanesFor(centre, radius);
  const float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);
  const glm::mat4 view = camera.view();
  const glm::mat4 projection = camera.projection(aspect);

  // s, the buffer, and what the level of detail gives the point passes;
  // gamma and the splats follow the spacing of the points selected.
  const PassOnePlan plan = planPassOne(settings, camera, s.sphere, s.samplingInterval, s.lod);
  const PassOneParams& params = plan.params;
  const PointSelection& selection = plan.selection;
  const double h = selectedSpacing(params, selection, s.samplingInterval);
  const float ratio = params.ratio;
  const int bw = params.bufferWidth;
  const int bh = params.bufferHeight;
  const float gamma =
      settings.gamma > 0.0f ? settings.gamma : static_cast<float>(settings.gammaFactor * h);
  stats.bufferRatio = ratio;
  stats.gamma = gamma;
  stats.samplingInterval = static_cast<float>(h);
  stats.pointsSelected = selection.total;
  stats.pointsInView = selection.inView;
  stats.chunksInView = selection.chunksInView;
  s.lastView = view;
  s.lastProjection = projection;
  s.lastReferenceDepth = params.referenceDepth;
  stats.bufferWidth = bw;
  stats.bufferHeight = bh;

  if (!s.rasterPoints) s.rasterPoints = std::make_unique<RasterPointAccumulation>();
  if (!s.resolve) s.resolve = std::make_unique<PcaResolvePass>();
  if (!s.surface) s.surface = std::make_unique<SurfacePass>();
  if (!s.buffer || s.buffer->width != bw || s.buffer->height != bh)
    s.buffer = std::make_unique<ClusterBuffer>(bw, bh);
  if (!s.screen || s.screen->surface.width() != settings.width ||
      s.screen->surface.height() != settings.height) {
    s.screen = std::make_unique<ScreenTargets>(settings.width, settings.height);
  }
  if (!s.cloud) s.cloud.emplace(PointCloud{});

  PointAccumulation* points = s.rasterPoints.get();
  stats.pointPath = PointPath::Raster;
  if (settings.pointPath == PointPath::Compute && !s.info.hasCompute) {
    throw UsageError("the compute point path needs OpenGL 4.3; this context has " + s.info.version);
  }
  if (settings.pointPath != PointPath::Raster && s.info.hasCompute && !s.computePoints) {
    s.computePoints = std::make_unique<ComputePointAccumulation>();
  }
  if (settings.pointPath != PointPath::Raster && s.info.hasCompute) {
    points = s.computePoints.get();
    stats.pointPath = PointPath::Compute;
  }
  AccumulationParams pp;
  pp.view = view;
  pp.projection = projection;
  pp.gamma = gamma;
  pp.materialColor = settings.materialColor;
  points->run(*s.cloud, selection, pp, *s.buffer, mark);
  stats.pointDraws = points->pointDraws();
  stats.pointSubmissions = points->submissions();

  ResolveParams rp;
  rp.projection = projection;
  rp.gamma = gamma;
  rp.neighbourhood = settings.neighbourhood;
  rp.normals = settings.normals;
  rp.momentsInStorage = points->momentsInStorage();
  rp.hasColor = s.cloud->hasColor();
  rp.materialColor = settings.materialColor;
  s.resolve->execute(*s.buffer, rp);
  mark("resolve");

  SurfaceParams sp;
  sp.view = view;
  sp.projection = projection;
  sp.gamma = gamma;
  sp.edgeTau = settings.edgeTau;
  sp.splatScale = settings.splatScale;
  // The splats baseline draws every point: their own spacing.
  sp.pointRadius = static_cast<float>(settings.splatScale * s.samplingInterval);
  sp.fallbackDepth = std::max(glm::length(camera.eye - centre), camera.nearPlane * 2.0f);
  sp.surface = settings.surface;
  sp.background = settings.background;
  sp.materialColor = settings.materialColor;
  sp.lighting =
      glm::vec4(settings.ambient, settings.diffuse, settings.specular, settings.shininess);
  s.surface->execute(*s.buffer, *s.cloud, *s.screen, sp, mark);
  if (settings.surface == SurfaceMode::Splats) ++stats.pointDraws;

  // Never a silent blank: points in view that reached no buffer pixel mean
  // the point passes failed (a GL limit, a driver error), not an empty view.
  if (selection.total > 0 && !points->coveredAny()) {
    const glm::mat4 vp = projection * view;
    std::size_t inView = 0;
    for (std::uint32_t i : sampleSelection(selection, 4096)) {
      const glm::vec4 c = vp * glm::vec4(s.host.positions[i], 1.0f);
      if (c.w > 0.0f && std::abs(c.x) < 0.98f * c.w && std::abs(c.y) < 0.98f * c.w &&
          std::abs(c.z) < 0.98f * c.w)
        ++inView;
    }
    if (inView > 0) {
      throw Error("pass one drew nothing although points are in view (" +
                  std::to_string(selection.total) + " points submitted on the " +
                  std::string(toString(stats.pointPath)) +
                  " point path): the GL driver refused the point passes; try --point-path " +
                  (stats.pointPath == PointPath::Compute ? "raster" : "compute") +
                  " or PBPR_GL_CHECKS=1 for the GL error");
    }
  }

  if (readColor) {
    cv::cvtColor(s.screen->surface.readColor8(0), frame.color, cv::COLOR_BGRA2BGR);
    mark("readback");
  }
  stats.gpuBytes = gpuBytes();
  stats.totalMs = msBetween(start, Clock::now());
  return frame;
}

std::size_t Renderer::gpuBytes() const {
  const Impl& s = *impl_;
  std::size_t b = 0;
  if (s.cloud) b += s.cloud->gpuBytes();
  if (s.anchorCloud) b += s.anchorCloud->gpuBytes();
  // The buffer's and the screen's targets: their formats' bytes a pixel.
  if (s.buffer)
    b += static_cast<std::size_t>(s.buffer->width) * s.buffer->height * (4 + 4 + 64 + 80 + 4);
  if (s.buffer && s.computePoints)
    b += static_cast<std::size_t>(s.buffer->width) * s.buffer->height * (12 + 52);
  if (s.screen)
    b += static_cast<std::size_t>(s.screen->surface.width()) * s.screen->surface.height() *
         (4 + 8 + 4 + 8 + 4 + 4);
  if (s.canvas) b += static_cast<std::size_t>(s.canvas.width()) * s.canvas.height() * 4;
  return b;
}

Frame Renderer::renderPainterly(const Camera& camera, const EibprSettings& eibpr,
                                const PainterlySettings& painterly) {
  painterly.validate();
  const auto start = Clock::now();
  Frame frame = renderPassOne(camera, eibpr, false);
  Impl& s = *impl_;
  auto last = Clock::now();
  auto mark = [&](const char* name) {
    if (!eibpr.profile) return;
    gl::finish();
    const auto now = Clock::now();
    frame.stats.passMs.emplace_back(name, msBetween(last, now));
    last = now;
  };
  if (!s.strokes) s.strokes = std::make_unique<StrokePass>();
  if (!s.canvas || s.canvas.width() != eibpr.width || s.canvas.height() != eibpr.height) {
    s.canvas = gl::Framebuffer(eibpr.width, eibpr.height, {GL_RGBA8}, false);
  }
  if (painterly.placement == StrokePlacement::Anchored && s.cloud && !s.anchorsReady &&
      s.pointCount > 0) {
    prepareAnchors();
    mark("point-frames");
  }
  StrokeFrame sf;
  sf.view = s.lastView;
  sf.projection = s.lastProjection;
  sf.gamma = frame.stats.gamma;
  sf.bufferRatio = frame.stats.bufferRatio;
  sf.samplingInterval = s.samplingInterval;
  sf.referenceDepth = s.lastReferenceDepth;
  sf.nearestDepth = std::max(s.lastReferenceDepth - s.sphere.radius, s.lastReferenceDepth * 1e-3f);
  sf.lowDensity = s.lowDensity;
  if (s.cloud) {
    const bool anchored = painterly.placement == StrokePlacement::Anchored;
    s.strokes->execute(anchored ? s.anchors() : *s.cloud, anchored ? s.anchorCount : s.pointCount,
                       *s.buffer, *s.screen, s.canvas, sf, painterly,
                       [this](const std::vector<GLuint>& ids, std::size_t count) {
                         ensureAnchorFrames(ids, count);
                       });
  }
  mark("strokes");
  cv::Mat painted;
  cv::cvtColor(s.canvas.readColor8(0), painted, cv::COLOR_BGRA2BGR);
  const bool needsAovs = painterly.post.edgeDarkening;
  const cv::Mat depth = needsAovs ? readAov(Aov::Depth) : cv::Mat();
  const cv::Mat normal = needsAovs ? readAov(Aov::Normal) : cv::Mat();
  frame.color = postProcess(painted, depth, normal, painterly.post, painterly.seed);
  mark("post");
  frame.stats.totalMs = msBetween(start, Clock::now());
  return frame;
}

void Renderer::prepareAnchors() {
  Impl& s = *impl_;
  s.context.makeCurrent();
  // Once per cloud: the anchor pool, a kd-tree over it, and the frames of
  // an evenly spread sample for the density quantile that sizes each
  // layer's candidate prefix. The other anchors get their frames when a
  // frame first submits them (ensureAnchorFrames).
  PointCloud& pool = s.anchorPool;
  if (s.host.size() > kAnchorPoolPoints) {
    // The same fraction of every chunk's prefix: a uniform subsample.
    const double f = static_cast<double>(kAnchorPoolPoints) / static_cast<double>(s.host.size());
    pool.positions.reserve(kAnchorPoolPoints + s.lod.chunks.size());
    if (s.host.hasColor()) pool.colors.reserve(pool.positions.capacity());
    for (const LodChunk& c : s.lod.chunks) {
      const auto take = static_cast<std::uint32_t>(std::ceil(c.count * f));
      for (std::uint32_t k = 0; k < std::min(take, c.count); ++k) {
        pool.positions.push_back(s.host.positions[c.first + k]);
        if (s.host.hasColor()) pool.colors.push_back(s.host.colors[c.first + k]);
      }
    }
  } else {
    pool = std::move(s.anchorSource);
    s.anchorSource = PointCloud{};
  }
  s.frameEstimator = std::make_unique<PointFrameEstimator>(pool, 16);
  s.anchorHasFrame.assign(pool.size(), false);
  constexpr std::size_t kDensitySample = 20000;
  std::vector<std::uint32_t> sample;
  const std::size_t m = std::min(kDensitySample, pool.size());
  for (std::size_t k = 0; k < m; ++k)
    sample.push_back(static_cast<std::uint32_t>(k * pool.size() / m));
  s.frameEstimator->compute(sample.data(), sample.size(), s.anchorFrames);
  std::vector<float> d;
  d.reserve(sample.size());
  for (std::uint32_t i : sample) {
    s.anchorHasFrame[i] = true;
    d.push_back(s.anchorFrames.density[i]);
  }
  s.anchorCloud.emplace(pool);
  s.anchorCloud->setFrames(s.anchorFrames.normals, s.anchorFrames.e1, s.anchorFrames.density);
  s.anchorCount = pool.size();
  const std::size_t q = d.size() / 10;  // a low quantile: the anchor budget's worst case
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(q), d.end());
  s.lowDensity = std::max(d[q], 1e-30f);
  s.anchorsReady = true;
}

void Renderer::ensureAnchorFrames(const std::vector<std::uint32_t>& ids, std::size_t count) {
  Impl& s = *impl_;
  std::vector<std::uint32_t> missing;
  for (std::size_t k = 0; k < std::min(count, ids.size()); ++k)
    if (!s.anchorHasFrame[ids[k]]) missing.push_back(ids[k]);
  if (missing.empty()) return;
  s.frameEstimator->compute(missing.data(), missing.size(), s.anchorFrames);
  for (std::uint32_t i : missing) s.anchorHasFrame[i] = true;
  s.anchorCloud->setFrames(s.anchorFrames.normals, s.anchorFrames.e1, s.anchorFrames.density);
}

Frame Renderer::renderMesh(const TriangleMesh& mesh, const Camera& cameraIn,
                           const EibprSettings& settings) {
  settings.validate();
  cameraIn.validate();
  Impl& s = *impl_;
  s.context.makeCurrent();
  const auto start = Clock::now();
  const Camera camera = cameraIn.withClipPlanesFor(s.sphere.centre, s.sphere.radius);
  const float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);
  if (!s.screen || s.screen->surface.width() != settings.width ||
      s.screen->surface.height() != settings.height) {
    s.screen = std::make_unique<ScreenTargets>(settings.width, settings.height);
  }
  if (!s.meshProgram) {
    s.meshProgram = std::make_unique<gl::Program>(std::vector<gl::ShaderSource>{
        {GL_VERTEX_SHADER, "refmesh.vert"},
        {GL_FRAGMENT_SHADER, "surface.frag", {{"FLAT_NORMAL", "1"}}}});
  }
  // Into the cloud's local frame, as render() draws.
  std::vector<glm::vec3> local;
  local.reserve(mesh.vertices.size());
  for (const glm::vec3& v : mesh.vertices) local.emplace_back(glm::dvec3(v) - s.origin);
  gl::VertexArray vao;
  gl::Buffer vertices;
  gl::Buffer indices;
  gl::bind(vao);
  vertices.setData(GL_ARRAY_BUFFER, local.data(), local.size() * sizeof(glm::vec3));
  gl::vertexAttribute(0, 3, GL_FLOAT, false, sizeof(glm::vec3), 0);
  indices.setData(GL_ELEMENT_ARRAY_BUFFER, mesh.triangles.data(),
                  mesh.triangles.size() * sizeof(glm::uvec3));

  s.screen->beginSurface(settings.background);
  const gl::Program& p = *s.meshProgram;
  p.use();
  p.set("uView", camera.view());
  p.set("uProjection", camera.projection(aspect));
  p.set("uMaterial", settings.materialColor);
  p.set("uLighting",
        glm::vec4(settings.ambient, settings.diffuse, settings.specular, settings.shininess));
  gl::drawElements(GL_TRIANGLES, static_cast<GLsizei>(mesh.triangles.size() * 3));
  gl::unbindVertexArray();
  PBPR_GL_CHECK("drawing a reference mesh");
  Frame frame;
  cv::cvtColor(s.screen->surface.readColor8(0), frame.color, cv::COLOR_BGRA2BGR);
  frame.stats.totalMs = msBetween(start, Clock::now());
  return frame;
}

cv::Mat Renderer::readAov(Aov aov) const {
  const Impl& s = *impl_;
  if (!s.screen) throw Error("readAov: nothing rendered yet");
  s.context.makeCurrent();
  const gl::Framebuffer& fb = s.screen->surface;
  switch (aov) {
    case Aov::Color: {
      cv::Mat bgr;
      cv::cvtColor(fb.readColor8(0), bgr, cv::COLOR_BGRA2BGR);
      return bgr;
    }
    case Aov::Normal:
    case Aov::E1: {
      const cv::Mat rgba = fb.readColor32F(aov == Aov::Normal ? 1 : 3);
      cv::Mat xyz;
      cv::cvtColor(rgba, xyz, cv::COLOR_RGBA2RGB);  // drops w; keeps x, y, z order
      return xyz;
    }
    case Aov::Depth:
    case Aov::Count: {
      const cv::Mat rgba = fb.readColor32F(aov == Aov::Depth ? 2 : 4);
      cv::Mat one;
      cv::extractChannel(rgba, one, 0);
      return one;
    }
  }
  throw Error("readAov: unknown AOV");
}

std::vector<cv::Mat> Renderer::readClusterBuffer() const {
  const Impl& s = *impl_;
  if (!s.buffer) throw Error("readClusterBuffer: nothing rendered yet");
  s.context.makeCurrent();
  std::vector<cv::Mat> out;
  for (std::size_t i = 0; i < 5; ++i) out.push_back(s.buffer->resolved.readColor32F(i));
  return out;
}

cv::Mat Renderer::renderPoints(const Camera& cameraIn, const PointsSettings& settings) {
  settings.validate();
  cameraIn.validate();
  Impl& s = *impl_;
  s.context.makeCurrent();
  if (!s.target || s.target.width() != settings.width || s.target.height() != settings.height) {
    s.target = gl::Framebuffer(settings.width, settings.height, {GL_RGBA8});
  }
  const glm::vec3 centre = s.sphere.centre;
  const float radius = s.sphere.radius;
  const Camera camera = cameraIn.withClipPlanesFor(centre, radius);
  const float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);

  s.target.bind();
  gl::clearColor(0, glm::vec4(settings.background, 1.0f));
  gl::clearDepth();
  if (s.cloud && s.cloud->count() > 0) {
    PointPreviewParams params;
    params.view = camera.view();
    params.projection = camera.projection(aspect);
    params.pointSizePixels = settings.pointSizePixels;
    params.materialColor = settings.materialColor;
    const float dist = glm::length(camera.eye - centre);
    params.depthRange = {std::max(dist - radius, 0.0f), dist + radius};
    s.pointsPass.execute(*s.cloud, params);
  }
  cv::Mat bgr;
  cv::cvtColor(s.target.readColor8(0), bgr, cv::COLOR_BGRA2BGR);
  return bgr;
}

}  // namespace pbpr
