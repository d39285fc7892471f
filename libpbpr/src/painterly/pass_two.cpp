#include "painterly/pass_two.h"

#include <pbpr/post.h>

#include <algorithm>

#include "passes/frame_targets.h"

namespace pbpr {

StrokeFrame strokeFrame(const FrameSetup& setup, float lowDensity) {
  StrokeFrame sf;
  sf.view = setup.view;
  sf.projection = setup.screenProjection;
  sf.bufferProjection = setup.bufferProjection;
  sf.bufferOrigin = setup.buffer.origin;
  sf.frameBufferSize = setup.frameBuffer;
  sf.transparent = setup.settings.transparentBackground;
  sf.gamma = setup.plan.gamma;
  sf.bufferRatio = setup.plan.params.ratio;
  sf.samplingInterval = setup.samplingInterval;
  sf.referenceDepth = setup.plan.params.referenceDepth;
  sf.nearPlane = setup.camera.nearPlane;
  sf.imageSide = std::min(setup.settings.width, setup.settings.height);
  sf.lowDensity = lowDensity;
  sf.lighting = setup.shading.lighting;
  sf.light = setup.light;
  sf.materialColor = setup.shading.materialSrgb;
  sf.normalColor = setup.shading.normalColor;
  sf.pixelScale = setup.ssaa;
  return sf;
}

namespace {

// Anchored strokes stand on the anchors, pixel strokes on the buffer's
// grid (the points' ids); both read pass one's resolved buffer and screen.
void declareStrokes(FrameGraph& graph, const PassTwo& two, const FrameSetup& setup,
                    const FrameResources& res, Handle<gl::Framebuffer> canvas) {
  const bool anchored = two.settings.placement == StrokePlacement::Anchored && !two.anchors.empty();
  const Handle<StrokeAnchors> anchors =
      anchored ? graph.import("anchors", two.anchors) : Handle<StrokeAnchors>{};
  const StrokeFrame sf = strokeFrame(setup, two.anchors.lowDensity());
  graph.pass(
      "strokes",
      [&](Builder& b) {
        if (anchored)
          b.read(anchors);
        else
          b.read(res.points);
        b.read(res.resolved);
        b.read(res.screen);
        b.write(canvas);
      },
      [two, sf, res, anchors, canvas](const Resources& r) {
        const ResolvedBuffer& resolved = r.get(res.resolved);
        const ScreenTargets& screen = r.get(res.screen);
        if (!anchors.valid()) {
          const GpuPointCloud& points = r.get(res.points);
          two.strokes.execute(points, static_cast<std::size_t>(points.count()), resolved, screen,
                              r.get(canvas), sf, two.settings);
          return;
        }
        StrokeAnchors& a = r.get(anchors);
        two.strokes.execute(
            a.gpu(), a.count(), resolved, screen, r.get(canvas), sf, two.settings,
            [&a](const std::vector<GLuint>& ids, std::size_t count) -> const std::vector<float>& {
              a.ensureFrames(ids, count);
              return a.densities();
            });
      });
}

// The post-processing runs at the output size, after the reduction: its
// sizes are output pixels (the grain's weave, the edge lines and their
// blur), and it reads the AOVs at the output size, so the painting's post
// looks the same at any ssaa. Scaling its radii by ssaa and reducing
// afterwards would cost ssaa^2 more and change the grain. A tile leaves it
// to its tiled frame, which posts the stitched image.
void declarePost(FrameGraph& graph, const PassTwo& two, const FrameSetup& setup,
                 const FrameResources& res, Handle<gl::Framebuffer> painted) {
  const PostSettings& post = two.settings.post;
  const bool needsAovs =
      !setup.tile &&
      (post.edgeDarkening || (post.canvasGrain && post.grainSpace == GrainSpace::Surface));
  const bool transparent = setup.settings.transparentBackground, tile = setup.tile;
  const Handle<ScreenTargets> aovs = res.aovs();
  const PainterlySettings& settings = two.settings;
  const CanvasView canvas = two.canvas;  // by value: `two` is gone when the graph runs
  const float bufferPixel = setup.plan.params.ratio;
  graph.pass(
      "post",
      [&](Builder& b) {
        b.read(painted);
        if (needsAovs) b.read(aovs);
        b.write(res.image);
      },
      [&settings, canvas, bufferPixel, needsAovs, transparent, tile, aovs, painted,
       res](const Resources& r) {
        const cv::Mat image = readImage(r.get(painted), 0, transparent);
        if (tile) {
          r.get(res.image) = image;
          return;
        }
        const cv::Mat depth = needsAovs ? readScreenAov(r.get(aovs), Aov::Depth) : cv::Mat();
        const cv::Mat normal = needsAovs ? readScreenAov(r.get(aovs), Aov::Normal) : cv::Mat();
        r.get(res.image) =
            postProcess(image, depth, normal, settings.post, settings.seed, &canvas, bufferPixel);
      });
}

}  // namespace

void declarePassTwo(FrameGraph& graph, const PassTwo& two, const FrameSetup& setup,
                    const FrameResources& res) {
  const auto canvas = graph.create<gl::Framebuffer>(
      "canvas", TargetDesc{setup.screenSize, GL_SRGB8_ALPHA8, 1, false});
  declareStrokes(graph, two, setup, res, canvas);
  if (!setup.supersampled()) {
    declarePost(graph, two, setup, res, canvas);
    return;
  }
  const auto reduced = graph.create<gl::Framebuffer>(
      "output-canvas", TargetDesc{setup.window.screenSize, GL_SRGB8_ALPHA8, 1, false});
  const DownsamplePass& downsample = two.downsample;
  const int factor = setup.ssaa;
  graph.pass(
      "downsample-canvas", [&](Builder& b) { b.read(canvas).write(reduced); },
      [&downsample, factor, canvas, reduced](const Resources& r) {
        downsample.color(r.get(canvas), factor, r.get(reduced));
      });
  declarePost(graph, two, setup, res, reduced);
}

}  // namespace pbpr
