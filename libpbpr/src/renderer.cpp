// The renderer: the cloud, the passes and their targets, and the frame as
// one list of passes (FrameGraph) in the order of design.md. What a frame's
// parameters are is decided elsewhere (passes/pass_one_params.h, a pure
// function); what each pass does lives in passes/ and painterly/. Here: the
// order, which resource each pass reads and writes, and the readbacks.

#include <pbpr/error.h>
#include <pbpr/post.h>
#include <pbpr/renderer.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>

#include "framing.h"
#include "gl/check.h"
#include "gl/state.h"
#include "passes/frame_graph.h"
#include "passes/pass_one_params.h"
#include "passes/profiler.h"
#include "prepared_cloud.h"
#include "renderer_impl.h"

namespace pbpr {

using Clock = PassProfiler::Clock;

PointAccumulation& Renderer::Impl::accumulation(PointPath path, FrameStats& stats) {
  if (path == PointPath::Compute && !info.hasCompute) {
    throw UsageError("the compute point path needs OpenGL 4.3; this context has " + info.version);
  }
  if (path != PointPath::Raster && info.hasCompute) {
    stats.pointPath = PointPath::Compute;
    return made(computePoints);
  }
  stats.pointPath = PointPath::Raster;
  return made(rasterPoints);
}

// ---- the frame ---------------------------------------------------------------

void Renderer::Impl::prepare(const EibprSettings& settings) {
  settings.validate();
  context.makeCurrent();
  if (splatScene && settings.minOpacity != splatMinOpacity) chooseSplats(settings.minOpacity);
  if (!cloud) cloud.emplace(PointCloud{});
  attributes.show(settings, host, *cloud, anchors);
  shading = shadingOf(settings, attributes.normalColor());
  if (!shading.headlight) shading.keyLight = turnedToUpAxis(up, shading.keyLight);
}

void Renderer::Impl::requireSurfacePoints() const {
  constexpr std::size_t kSurfacePoints = 3;  // resolve.frag's kMinSupport
  const std::size_t n = host.size();
  if (n == 0 || n >= kSurfacePoints) return;
  throw Error((host.name.empty() ? std::string("point cloud") : host.name) + ": " +
              std::to_string(n) + (n == 1 ? " point" : " points") +
              ": the surface effects (normal, painterly) fit a surface to at least " +
              std::to_string(kSurfacePoints) + " points; the points effect draws fewer");
}

Camera Renderer::Impl::frameCamera(const Camera& camera, const EibprSettings& settings) const {
  const Camera c = local(camera);
  // Planes given with the camera are kept.
  if (camera.nearPlane > 0.0f && camera.farPlane > camera.nearPlane) return c;
  const float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);
  return clipPlanesForChunksInView(c, sphere, lod, host.positions, aspect);
}

Frame Renderer::Impl::frame(const Camera& cameraIn, const EibprSettings& settings,
                            const PainterlySettings* painterly, const FrameWindow* window) {
  settings.validate();
  cameraIn.validate(sphere.radius);
  requireSurfacePoints();
  if (painterly) painterly->validate();
  // A size unit first_frame left unresolved: the frame's own camera, as for a still.
  PainterlySettings stillSizes;
  if (painterly && painterly->sizeUnit == SizeUnit::FirstFrame) {
    stillSizes = painterly->resolvedForFirstFrame(cameraIn, settings.height);
    painterly = &stillSizes;
  }
  const int maxSide = maxUntiledSize(settings.ssaa);
  if (!window && (settings.width > maxSide || settings.height > maxSide))
    return tiledFrame(cameraIn, settings, painterly, TileOptions{});
  context.makeCurrent();
  lastFrameTiled = false;
  const auto start = Clock::now();
  Frame frame;
  PointAccumulation& accumulate = accumulation(settings.pointPath, frame.stats);
  const FrameSetup setup =
      planFrame(frameCamera(cameraIn, settings), settings, shading, cloudFacts(), window, limits);
  outputs.forget();
  FrameGraph graph(pool);
  const FrameResources res = declareResources(graph, setup, *cloud, frame.color);
  declarePasses(graph, setup, res, accumulate, painterly);
  PassProfiler profiler(settings.profile, frame.stats.passMs);
  graph.execute(profiler);
  finishFrame(frame, setup, graph, res, accumulate, painterly != nullptr);
  frame.stats.totalMs = msBetween(start, Clock::now());
  return frame;
}

void Renderer::Impl::declarePasses(FrameGraph& graph, const FrameSetup& setup,
                                   const FrameResources& res, PointAccumulation& accumulate,
                                   const PainterlySettings* painterly) {
  // The pipeline of design.md, in order. The graph drops what no output
  // needs (the topology of the splats baseline, pass one's readback under
  // pass two) and leaves the AOVs' reduction to readAov unless a pass reads
  // them.
  declarePointPasses(graph, accumulate, setup, res);
  declareSurfacePasses(graph, {made(resolve), made(topology), made(surface)}, setup, res);
  declareScreenReductions(graph, made(downsample), setup.ssaa, res);
  declareReadback(graph, res, setup.settings.transparentBackground);
  if (painterly)
    declarePassTwo(graph,
                   {made(strokes), made(downsample), anchors, *painterly, canvasView(setup.camera)},
                   setup, res);
}

void Renderer::Impl::finishFrame(Frame& frame, const FrameSetup& setup, const FrameGraph& graph,
                                 const FrameResources& res, const PointAccumulation& accumulate,
                                 bool painterly) {
  // The default state for whatever draws next (sRGB writes off: a window's
  // framebuffer, the viewer's UI, must not be encoded).
  gl::apply(gl::PipelineState{});
  outputs.keep(setup.ssaa, setup.settings.transparentBackground, graph.deferred(res.outputAovs));
  FrameStats& stats = frame.stats;
  const PassOneParams& params = setup.plan.params;
  const PointSelection& selection = setup.plan.selection;
  stats.bufferRatio = params.ratio;
  stats.gamma = setup.plan.gamma;
  stats.samplingInterval = static_cast<float>(setup.plan.spacing);
  stats.pointsSelected = selection.total;
  stats.pointsInView = selection.inView;
  stats.chunksInView = selection.chunksInView;
  stats.bufferWidth = params.bufferWidth;
  stats.bufferHeight = params.bufferHeight;
  stats.ssaa = setup.ssaa;
  stats.pointDraws = accumulate.pointDraws() + (setup.surface == SurfaceMode::Splats ? 1 : 0);
  stats.pointSubmissions = accumulate.submissions();
  if (painterly) stats.strokeSizePx = strokes->strokeSizePx();
  stats.frameGraph = graph.describe();
  guardAgainstBlank(accumulate, selection, setup.bufferProjection * setup.view, stats.pointPath);
  stats.gpuBytes = gpuBytes();
}

void Renderer::Impl::guardAgainstBlank(const PointAccumulation& points,
                                       const PointSelection& selection,
                                       const glm::mat4& viewProjection, PointPath path) const {
  // Never a silent blank: points in view that reached no buffer pixel mean
  // the point passes failed (a GL limit, a driver error), not an empty view.
  if (selection.total == 0 || points.coveredAny()) return;
  std::size_t inView = 0;
  for (std::uint32_t i : sampleSelection(selection, 4096)) {
    const glm::vec4 c = viewProjection * glm::vec4(host.positions[i], 1.0f);
    if (c.w > 0.0f && std::abs(c.x) < 0.98f * c.w && std::abs(c.y) < 0.98f * c.w &&
        std::abs(c.z) < 0.98f * c.w)
      ++inView;
  }
  if (inView == 0) return;
  throw Error("pass one drew nothing although points are in view (" +
              std::to_string(selection.total) + " points submitted on the " +
              std::string(toString(path)) +
              " point path): the GL driver refused the point passes; try --point-path " +
              (path == PointPath::Compute ? "raster" : "compute") +
              " or PBPR_GL_CHECKS=1 for the GL error");
}

cv::Mat Renderer::Impl::readAov(Aov aov) const {
  context.makeCurrent();
  return outputs.readAov(aov);
}

std::size_t Renderer::Impl::gpuBytes() const {
  std::size_t b = 0;
  if (cloud) b += cloud->gpuBytes();
  b += anchors.gpuBytes();
  // The targets the pool holds, their formats' bytes a pixel: the buffer's
  // (and the compute path's storage), the screen's (colour, normal, depth,
  // e1, count and its depth attachment) and its reduction's, the canvas's.
  const auto pixels = [](int w, int h) { return static_cast<std::size_t>(w) * h; };
  if (const ResolvedBuffer* r = pool.find<ResolvedBuffer>("resolved")) {
    const std::size_t n = pixels(r->targets.width(), r->targets.height());
    b += n * (4 + 4 + 64 + 80 + 4) + (computePoints ? n * (12 + 52) : 0);
  }
  if (const ScreenTargets* s = pool.find<ScreenTargets>("screen"))
    b += pixels(s->width(), s->height()) * (4 + 8 + 4 + 8 + 4 + 4);
  if (const ScreenTargets* s = pool.find<ScreenTargets>("output-aovs"))
    b += pixels(s->width(), s->height()) * (4 + 8 + 4 + 8 + 4);
  for (const char* name : {"canvas", "output-screen", "output-canvas"})
    if (const gl::Framebuffer* fb = pool.find<gl::Framebuffer>(name))
      b += pixels(fb->width(), fb->height()) * 4;
  return b;
}

// ---- the public interface ----------------------------------------------------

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

void Renderer::setPointCloud(PointCloud&& cloud) {
  setPointCloud(PreparedCloud(std::move(cloud)));
}

void Renderer::setPointCloud(PreparedCloud&& prepared) {
  if (!prepared.impl_) throw Error("setPointCloud: a moved-from PreparedCloud");
  impl_->install(*prepared.impl_);
  prepared.impl_.reset();
}

void Renderer::Impl::chooseSplats(float minOpacity) {
  // The same scene: it keeps the up axis it is shown with.
  const UpAxis shown = up;
  PreparedCloud again(std::move(*splatScene), minOpacity);
  install(*again.impl_);
  up = shown;
}

void Renderer::Impl::install(PreparedCloud::Impl& p) {
  Impl& s = *this;
  s.context.makeCurrent();
  s.cloud.reset();
  s.stream.reset();
  s.streamShown.clear();
  s.streamRoot = {};
  s.host = std::move(p.cloud);
  s.lod = std::move(p.lod);
  s.anchors = std::move(p.anchors);
  s.bounds = p.bounds;
  s.sphere = p.sphere;
  s.framing = p.framing;
  s.framingOutline = std::move(p.framingOutline);
  s.origin = s.host.origin;
  s.samplingInterval = s.host.samplingInterval;
  s.up = s.detectedUp = p.up;
  s.splatScene = std::move(p.splatScene);
  s.splatMinOpacity = p.minOpacity;
  s.cloud.emplace(s.host);
  s.attributes.reset(s.host);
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
WorldSphere Renderer::boundingSphere() const {
  return {impl_->origin + glm::dvec3(impl_->sphere.centre), impl_->sphere.radius};
}

WorldSphere Renderer::framingSphere() const {
  return {impl_->origin + glm::dvec3(impl_->framing.centre), impl_->framing.radius};
}

Camera Renderer::defaultCamera(float aspect, UpAxis up, float fovYDegrees) const {
  if (up == UpAxis::Auto) up = impl_->up;
  return fitDensePart(impl_->framingOutline, impl_->framing, impl_->origin, aspect, fovYDegrees,
                      viewDirection(up), upVector(up));
}

UpAxis Renderer::upAxis() const {
  return impl_->up;
}

void Renderer::setUpAxis(UpAxis up) {
  impl_->up = up == UpAxis::Auto ? impl_->detectedUp : up;
}

double Renderer::samplingInterval() const {
  return impl_->samplingInterval;
}

bool Renderer::computeAvailable() const {
  return impl_->info.hasCompute;
}

Frame Renderer::render(const Camera& camera, const EibprSettings& settings) {
  impl_->followStream(camera, settings);
  impl_->prepare(settings);
  return impl_->frame(camera, settings, nullptr);
}

Frame Renderer::renderPainterly(const Camera& camera, const EibprSettings& eibpr,
                                const PainterlySettings& painterly) {
  impl_->followStream(camera, eibpr);
  impl_->prepare(eibpr);
  return impl_->frame(camera, eibpr, &painterly);
}

Frame Renderer::render(const Camera& camera, const Style& style) {
  impl_->followStream(camera, style.eibpr);
  impl_->prepare(style.eibpr);
  return impl_->frame(camera, style.eibpr, nullptr);
}

Frame Renderer::renderPainterly(const Camera& camera, const Style& style) {
  impl_->followStream(camera, style.eibpr);
  impl_->prepare(style.eibpr);
  return impl_->frame(camera, style.eibpr, &style.painterly);
}

std::size_t Renderer::gpuBytes() const {
  return impl_->gpuBytes();
}

Frame Renderer::renderMesh(const TriangleMesh& mesh, const Camera& cameraIn,
                           const EibprSettings& settings, MeshShading shading) {
  settings.validate();
  cameraIn.validate();
  Impl& s = *impl_;
  const glm::ivec2 size(settings.width, settings.height);
  checkScreenSize(settings, size, s.limits);  // supersampled as render() is
  s.context.makeCurrent();
  const auto start = Clock::now();
  const Camera camera = s.local(cameraIn);
  const float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);
  // Into the cloud's local frame, as render() draws.
  std::vector<glm::vec3> local;
  local.reserve(mesh.vertices.size());
  for (const glm::vec3& v : mesh.vertices) local.emplace_back(glm::dvec3(v) - s.origin);
  const SettingsShading colors = shadingOf(settings, false);
  SurfaceParams params;
  params.view = camera.view();
  params.projection = camera.projection(aspect);
  params.background = colors.background;
  params.materialColor = colors.material;
  params.lighting = colors.lighting;
  params.light = colors.eyeLight(params.view);
  Frame frame;
  s.outputs.forget();
  FrameGraph graph(s.pool);
  FrameResources res;
  declareScreenResources(graph, size, settings.ssaa, frame.color, res);
  ReferenceMeshPass& pass = Impl::made(s.referenceMesh);
  const bool smooth = shading == MeshShading::Smooth;
  graph.pass(
      "reference-mesh", [&](Builder& b) { b.write(res.screen); },
      [&](const Resources& r) {
        pass.execute(local, mesh.triangles, smooth, params, r.get(res.screen));
      });
  declareScreenReductions(graph, Impl::made(s.downsample), settings.ssaa, res);
  declareReadback(graph, res, settings.transparentBackground);
  PassProfiler profiler(false, frame.stats.passMs);
  graph.execute(profiler);
  s.outputs.keep(settings.ssaa, settings.transparentBackground, graph.deferred(res.outputAovs));
  frame.stats.ssaa = settings.ssaa;
  frame.stats.totalMs = msBetween(start, Clock::now());
  return frame;
}

cv::Mat Renderer::readAov(Aov aov) const {
  if (impl_->lastFrameTiled)
    throw Error(
        "readAov: the last frame was drawn in tiles (larger than the context's render "
        "targets): ask renderTiled for its AOVs (TileOptions::aovs)");
  return impl_->readAov(aov);
}

std::vector<cv::Mat> Renderer::readClusterBuffer() const {
  const Impl& s = *impl_;
  const ResolvedBuffer* resolved = s.outputs.resolved();
  if (!resolved) throw Error("readClusterBuffer: nothing rendered yet");
  s.context.makeCurrent();
  std::vector<cv::Mat> out;
  for (std::size_t i = 0; i < kResolvedTargets; ++i)
    out.push_back(resolved->targets.readColor32F(i));
  return out;
}

cv::Mat Renderer::renderPoints(const Camera& cameraIn, const PointsSettings& settings) {
  settings.validate();
  cameraIn.validate(impl_->sphere.radius);
  Impl& s = *impl_;
  if (s.stream) {
    // The nodes a shaded frame of this size would select.
    EibprSettings sized;
    sized.width = settings.width;
    sized.height = settings.height;
    s.followStream(cameraIn, sized);
  }
  const int maxSide = s.maxUntiledSize(1);
  if (settings.width > maxSide || settings.height > maxSide) {
    throw UsageError("the points preview draws in one piece, at most " + std::to_string(maxSide) +
                     " pixels a side here (the context's render targets), not " +
                     std::to_string(settings.width) + " x " + std::to_string(settings.height) +
                     ": use --effect normal or painterly, which draw larger images in tiles");
  }
  s.context.makeCurrent();
  s.lastFrameTiled = false;
  gl::Framebuffer& target = s.previewTarget;
  if (!target || target.width() != settings.width || target.height() != settings.height)
    target = gl::Framebuffer(settings.width, settings.height, {GL_RGBA8}, true);
  const Camera camera = s.local(cameraIn);
  const float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);

  if (s.cloud)
    s.attributes.showColors(settings.color, settings.materialColor, s.host, *s.cloud, s.anchors);
  target.bind();
  // Straight colour as drawn: the points are opaque and not blended.
  gl::clearColor(
      0, settings.transparentBackground ? glm::vec4(0.0f) : glm::vec4(settings.background, 1.0f));
  gl::clearDepth();
  if (s.cloud && s.cloud->count() > 0) {
    PointPreviewParams params;
    params.view = camera.view();
    params.projection = camera.projection(aspect);
    params.pointSizePixels = settings.pointSizePixels;
    params.materialColor = settings.materialColor;
    const float dist = glm::length(glm::vec3(camera.eye) - s.sphere.centre);
    params.depthRange = {std::max(dist - s.sphere.radius, 0.0f), dist + s.sphere.radius};
    Impl::made(s.preview).execute(*s.cloud, params);
  }
  if (settings.transparentBackground) return target.readColor8(0);
  cv::Mat bgr;
  cv::cvtColor(target.readColor8(0), bgr, cv::COLOR_BGRA2BGR);
  return bgr;
}

}  // namespace pbpr
