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

#include "gl/check.h"
#include "gl/state.h"
#include "image/srgb.h"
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

Frame Renderer::Impl::frame(const Camera& cameraIn, const EibprSettings& settings,
                            const PainterlySettings* painterly, const FrameWindow* window) {
  settings.validate();
  cameraIn.validate();
  if (painterly) painterly->validate();
  const int maxSide = maxUntiledSize(settings.ssaa);
  if (!window && (settings.width > maxSide || settings.height > maxSide))
    return tiledFrame(cameraIn, settings, painterly, TileOptions{});
  context.makeCurrent();
  lastFrameTiled = false;
  const auto start = Clock::now();
  Frame frame;
  FrameStats& stats = frame.stats;

  const Camera camera = local(cameraIn);
  const float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);
  const glm::mat4 view = camera.view();
  const glm::mat4 projection = camera.projection(aspect);  // the whole image's

  // What the frame is drawn with: s, the buffer, the LOD's selection, gamma.
  // Planned at the output size, whatever the supersampling: s and the
  // buffer are chosen in world terms (a buffer pixel spans so many sampling
  // intervals), so the buffer and all of steps 1 to 3 are the same at any
  // ssaa; only the screen and the canvas are drawn ssaa times larger, and s
  // stays in output pixels.
  const PassOnePlan plan = planPassOne(settings, camera, sphere, samplingInterval, lod);
  const PassOneParams& params = plan.params;
  const PointSelection& selection = plan.selection;
  const float gamma = plan.gamma;
  stats.bufferRatio = params.ratio;
  stats.gamma = gamma;
  stats.samplingInterval = static_cast<float>(plan.spacing);
  stats.pointsSelected = selection.total;
  stats.pointsInView = selection.inView;
  stats.chunksInView = selection.chunksInView;
  stats.bufferWidth = params.bufferWidth;
  stats.bufferHeight = params.bufferHeight;
  const int ssaa = settings.ssaa;
  const bool supersampled = ssaa > 1;
  stats.ssaa = ssaa;

  // The part of the image this frame draws (tiled_render.cpp): its screen,
  // and its buffer in whole pixels of the image's, a margin wider.
  const glm::ivec2 whole(settings.width, settings.height);
  const FrameWindow win = window ? *window : FrameWindow{whole, glm::ivec2(0), whole};
  const glm::ivec2 frameBuffer(params.bufferWidth, params.bufferHeight);
  const BufferWindow bw =
      win.whole() ? BufferWindow{glm::ivec2(0), frameBuffer} : bufferWindow(win, frameBuffer);
  const glm::dvec2 toImage = 1.0 / glm::dvec2(whole), toBuffer = 1.0 / glm::dvec2(frameBuffer);
  const glm::mat4 screenProjection =
      windowProjection(projection, glm::dvec2(win.screenOrigin) * toImage,
                       glm::dvec2(win.screenOrigin + win.screenSize) * toImage);
  const glm::mat4 bufferProjection = windowProjection(projection, glm::dvec2(bw.origin) * toBuffer,
                                                      glm::dvec2(bw.origin + bw.size) * toBuffer);
  EibprSettings screenSettings = settings;
  screenSettings.width = win.screenSize.x;
  screenSettings.height = win.screenSize.y;

  if (!cloud) cloud.emplace(PointCloud{});
  attributes.show(settings, host, *cloud, anchors);
  const GpuPointCloud& points = *cloud;
  ClusterBuffer& buf = bufferOf(bw.size.x, bw.size.y);
  ScreenTargets& scr = targets.screenFor(screenSettings);
  PointAccumulation& accumulate = accumulation(settings.pointPath, stats);
  PcaResolvePass& resolvePass = made(resolve);
  TopologyPass& topologyPass = made(topology);
  SurfacePass& surfacePass = made(surface);

  AccumulationParams ap;
  ap.view = view;
  ap.projection = bufferProjection;
  ap.frameBufferSize = frameBuffer;
  ap.gamma = gamma;
  // Colours given sRGB-encoded enter shading and blending in linear light.
  const glm::vec3 material = srgbToLinear(settings.materialColor);
  ap.materialColor = material;
  ap.fileNormals = settings.normals == NormalMode::File;
  const PointInput pointInput{points, selection, ap};

  ResolveParams rp;
  rp.projection = bufferProjection;
  rp.frameBufferSize = frameBuffer;
  rp.gamma = gamma;
  rp.neighbourhood = settings.neighbourhood;
  rp.neighbourhoodPoints = settings.neighbourhoodPoints;
  rp.normals = settings.normals;
  rp.hasColor = points.hasColor();
  rp.materialColor = material;

  SurfaceParams sp;
  sp.view = view;
  sp.projection = screenProjection;
  sp.bufferProjection = bufferProjection;
  sp.gamma = gamma;
  sp.splatScale = settings.splatScale;
  // The splats baseline draws every point: their own spacing.
  sp.pointRadius = static_cast<float>(settings.splatScale * samplingInterval);
  sp.fallbackDepth =
      std::max(glm::length(glm::vec3(camera.eye) - sphere.centre), camera.nearPlane * 2.0f);
  sp.pixelScale = static_cast<float>(ssaa);
  sp.background = clearColorOf(settings);
  sp.materialColor = material;
  sp.lighting =
      glm::vec4(settings.ambient, settings.diffuse, settings.specular, settings.shininess);
  sp.light = eyeSpaceLight(settings, view);
  sp.normalColor = attributes.normalColor();

  // The pipeline of design.md, in order: each pass, what it reads, what it
  // writes. The graph drops what no output needs (the topology of the
  // splats baseline, pass one's readback under pass two). Supersampled,
  // the screen is reduced to the output size (`shown`: the colour now, the
  // AOVs when readAov first asks), which the readback and readAov read.
  using R = Resource;
  const R shown = supersampled ? R::OutputScreen : R::Screen;
  FrameGraph graph;
  graph.import(R::Points).import(R::Selection).output(shown).output(R::Image);
  graph.add("visibility", {R::Points, R::Selection}, {R::NearestDepth},
            [&] { accumulate.visibility(pointInput, buf.depth); });
  graph.add("moments", {R::Points, R::Selection, R::NearestDepth}, {R::MomentSums},
            [&] { accumulate.moments(pointInput, buf.depth, buf.moments); });
  graph.add("resolve", {R::NearestDepth, R::MomentSums}, {R::Resolved},
            [&] { resolvePass.execute(buf.depth, buf.moments, rp, buf.resolved); });
  graph.add("topology", {R::Resolved}, {R::Links},
            [&] { topologyPass.execute(buf.resolved, gamma, settings.edgeTau, buf.links); });
  if (settings.surface == SurfaceMode::Hybrid || settings.surface == SurfaceMode::Mesh) {
    graph.add("mesh", {R::Resolved, R::Links}, {R::Screen},
              [&] { surfacePass.mesh(buf.resolved, buf.links, sp, scr); });
  }
  if (settings.surface == SurfaceMode::Hybrid) {
    graph.add("splats", {R::Resolved, R::Links, R::Screen}, {R::Screen},
              [&] { surfacePass.splats(buf.resolved, buf.links, sp, scr); });
  }
  if (settings.surface == SurfaceMode::Splats) {
    graph.add("point-splats", {R::Points, R::Resolved}, {R::Screen},
              [&] { surfacePass.pointSprites(points, buf.resolved, sp, scr); });
    ++stats.pointDraws;
  }
  if (supersampled) {
    graph.add("downsample", {R::Screen}, {R::OutputScreen}, [&] { targets.reduceScreenColor(); });
  }
  graph.add("readback", {shown}, {R::Image}, [&] { frame.color = readAov(Aov::Color); });

  // Pass two: strokes over a canvas from pass one's buffers, then the post.
  StrokeFrame sf;
  if (painterly) {
    const bool anchored = painterly->placement == StrokePlacement::Anchored && !anchors.empty();
    StrokePass& strokePass = made(strokes);
    gl::Framebuffer& canvasTarget = targets.canvas();
    sf.view = view;
    sf.projection = screenProjection;
    sf.bufferProjection = bufferProjection;
    sf.bufferOrigin = bw.origin;
    sf.frameBufferSize = frameBuffer;
    sf.transparent = settings.transparentBackground;
    sf.gamma = gamma;
    sf.bufferRatio = params.ratio;
    sf.samplingInterval = samplingInterval;
    sf.referenceDepth = params.referenceDepth;
    sf.lowDensity = anchors.lowDensity();
    sf.lighting = sp.lighting;
    sf.light = sp.light;
    sf.materialColor = settings.materialColor;
    sf.normalColor = sp.normalColor;
    sf.pixelScale = ssaa;
    if (anchored) graph.import(R::Anchors);
    graph.add("strokes", {anchored ? R::Anchors : R::Points, R::Resolved, R::Screen}, {R::Canvas},
              [&, anchored] {
                strokePass.execute(
                    anchored ? anchors.gpu() : points,
                    anchored ? anchors.count() : static_cast<std::size_t>(points.count()),
                    buf.resolved, scr, canvasTarget, sf, *painterly,
                    [this](const std::vector<GLuint>& ids,
                           std::size_t count) -> const std::vector<float>& {
                      anchors.ensureFrames(ids, count);
                      return anchors.densities();
                    });
                stats.strokeSizePx = strokePass.strokeSizePx();
              });
    const R canvasShown = supersampled ? R::OutputCanvas : R::Canvas;
    if (supersampled) {
      graph.add("downsample-canvas", {R::Canvas}, {R::OutputCanvas},
                [&] { targets.reduceCanvas(); });
    }
    // The post-processing runs at the output size, after the reduction:
    // its sizes are output pixels (the grain's weave, the edge lines and
    // their blur), and it reads the AOVs readAov gives, so the painting's
    // post looks the same at any ssaa. Scaling its radii by ssaa and
    // reducing afterwards would cost ssaa^2 more and change the grain.
    // A tile leaves it to its tiled frame, which posts the stitched image.
    graph.add("post", {canvasShown, shown}, {R::Image}, [&] {
      const cv::Mat image = targets.readPainted();
      if (window) {
        frame.color = image;
        return;
      }
      const bool needsAovs = painterly->post.edgeDarkening;
      const cv::Mat depth = needsAovs ? readAov(Aov::Depth) : cv::Mat();
      const cv::Mat normal = needsAovs ? readAov(Aov::Normal) : cv::Mat();
      frame.color = postProcess(image, depth, normal, painterly->post, painterly->seed);
    });
  }

  PassProfiler profiler(settings.profile, stats.passMs);
  graph.execute(profiler);
  // The default state for whatever draws next (sRGB writes off: a window's
  // framebuffer, the viewer's UI, must not be encoded).
  gl::apply(gl::PipelineState{});
  stats.pointDraws += accumulate.pointDraws();
  stats.pointSubmissions = accumulate.submissions();
  guardAgainstBlank(accumulate, selection, bufferProjection * view, stats.pointPath);
  stats.gpuBytes = gpuBytes();
  stats.totalMs = msBetween(start, Clock::now());
  return frame;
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
  if (targets.empty()) throw Error("readAov: nothing rendered yet");
  context.makeCurrent();
  return targets.readAov(aov);
}

std::size_t Renderer::Impl::gpuBytes() const {
  const Impl& s = *this;
  std::size_t b = 0;
  if (s.cloud) b += s.cloud->gpuBytes();
  b += s.anchors.gpuBytes();
  // The buffer's targets, their formats' bytes a pixel; the screen's and the canvas's.
  if (s.buffer)
    b += static_cast<std::size_t>(s.buffer->width) * s.buffer->height * (4 + 4 + 64 + 80 + 4);
  if (s.buffer && s.computePoints)
    b += static_cast<std::size_t>(s.buffer->width) * s.buffer->height * (12 + 52);
  b += s.targets.gpuBytes();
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
  Impl& s = *impl_;
  PreparedCloud::Impl& p = *prepared.impl_;
  s.context.makeCurrent();
  s.cloud.reset();
  s.host = std::move(p.cloud);
  s.lod = std::move(p.lod);
  s.anchors = std::move(p.anchors);
  s.bounds = p.bounds;
  s.sphere = p.sphere;
  s.framing = p.framing;
  s.origin = s.host.origin;
  s.samplingInterval = s.host.samplingInterval;
  prepared.impl_.reset();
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

Camera Renderer::defaultCamera(float aspect) const {
  const WorldSphere s = framingSphere();
  return Camera::framing(s.centre, s.radius, aspect);
}

double Renderer::samplingInterval() const {
  return impl_->samplingInterval;
}

bool Renderer::computeAvailable() const {
  return impl_->info.hasCompute;
}

Frame Renderer::render(const Camera& camera, const EibprSettings& settings) {
  return impl_->frame(camera, settings, nullptr);
}

Frame Renderer::renderPainterly(const Camera& camera, const EibprSettings& eibpr,
                                const PainterlySettings& painterly) {
  return impl_->frame(camera, eibpr, &painterly);
}

Frame Renderer::render(const Camera& camera, const Style& style) {
  return impl_->frame(camera, style.eibpr, nullptr);
}

Frame Renderer::renderPainterly(const Camera& camera, const Style& style) {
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
  s.context.makeCurrent();
  const auto start = Clock::now();
  const Camera camera = s.local(cameraIn);
  const float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);
  ScreenTargets& screen = s.targets.screenFor(settings);  // supersampled as render() is
  // Into the cloud's local frame, as render() draws.
  std::vector<glm::vec3> local;
  local.reserve(mesh.vertices.size());
  for (const glm::vec3& v : mesh.vertices) local.emplace_back(glm::dvec3(v) - s.origin);
  SurfaceParams params;
  params.view = camera.view();
  params.projection = camera.projection(aspect);
  params.background = clearColorOf(settings);
  params.materialColor = srgbToLinear(settings.materialColor);
  params.lighting =
      glm::vec4(settings.ambient, settings.diffuse, settings.specular, settings.shininess);
  params.light = eyeSpaceLight(settings, params.view);
  Impl::made(s.referenceMesh)
      .execute(local, mesh.triangles, shading == MeshShading::Smooth, params, screen);
  s.targets.reduceScreenColor();
  Frame frame;
  frame.color = s.readAov(Aov::Color);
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
  if (!s.buffer) throw Error("readClusterBuffer: nothing rendered yet");
  s.context.makeCurrent();
  std::vector<cv::Mat> out;
  for (std::size_t i = 0; i < kResolvedTargets; ++i)
    out.push_back(s.buffer->resolved.targets.readColor32F(i));
  return out;
}

cv::Mat Renderer::renderPoints(const Camera& cameraIn, const PointsSettings& settings) {
  settings.validate();
  cameraIn.validate();
  Impl& s = *impl_;
  const int maxSide = s.maxUntiledSize(1);
  if (settings.width > maxSide || settings.height > maxSide) {
    throw UsageError("the points preview draws in one piece, at most " + std::to_string(maxSide) +
                     " pixels a side here (the context's render targets), not " +
                     std::to_string(settings.width) + " x " + std::to_string(settings.height) +
                     ": use --effect normal or painterly, which draw larger images in tiles");
  }
  s.context.makeCurrent();
  s.lastFrameTiled = false;
  gl::Framebuffer& target = sizedTarget(s.previewTarget, settings.width, settings.height, true);
  const Camera camera = s.local(cameraIn);
  const float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);

  if (s.cloud) s.attributes.showColors(settings.color, s.host, *s.cloud, s.anchors);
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
