#include "passes/frame_setup.h"

#include <pbpr/error.h>

#include <algorithm>
#include <string>

#include "image/srgb.h"

namespace pbpr {

SettingsShading shadingOf(const EibprSettings& settings, bool normalColor) {
  SettingsShading s;
  // Colours given sRGB-encoded enter shading and blending in linear light.
  s.material = srgbToLinear(settings.materialColor);
  s.materialSrgb = settings.materialColor;
  s.background = settings.transparentBackground
                     ? glm::vec4(0.0f)
                     : glm::vec4(srgbToLinear(settings.background), 1.0f);
  s.lighting = glm::vec4(settings.ambient, settings.diffuse, settings.specular, settings.shininess);
  s.headlight = settings.light == LightMode::Headlight;
  if (!s.headlight) s.keyLight = glm::normalize(settings.keyLight);
  s.normalColor = normalColor;
  return s;
}

glm::vec4 SettingsShading::eyeLight(const glm::mat4& view) const {
  if (headlight) return {0.0f, 0.0f, 1.0f, 0.0f};
  return glm::vec4(glm::normalize(glm::mat3(view) * keyLight), 1.0f);
}

void checkScreenSize(const EibprSettings& settings, glm::ivec2 window, const gl::TargetLimits& l) {
  const int n = settings.ssaa;
  const int w = window.x * n, h = window.y * n;
  const int maxSide =
      std::min({l.maxTextureSize, l.maxRenderbufferSize, l.maxViewportWidth, l.maxViewportHeight});
  if (w <= maxSide && h <= maxSide) return;
  throw UsageError("ssaa " + std::to_string(n) + " draws " + std::to_string(window.x) + " x " +
                   std::to_string(window.y) + " at " + std::to_string(w) + " x " +
                   std::to_string(h) +
                   ", beyond this context's render targets (GL_MAX_TEXTURE_SIZE " +
                   std::to_string(l.maxTextureSize) + ", GL_MAX_RENDERBUFFER_SIZE " +
                   std::to_string(l.maxRenderbufferSize) + ", GL_MAX_VIEWPORT_DIMS " +
                   std::to_string(l.maxViewportWidth) + " x " +
                   std::to_string(l.maxViewportHeight) + "): use a smaller ssaa or image size");
}

FrameSetup planFrame(const Camera& camera, const EibprSettings& settings,
                     const SettingsShading& shading, const CloudFacts& cloud,
                     const FrameWindow* window, const gl::TargetLimits& limits) {
  FrameSetup f(settings, shading, camera);
  const glm::ivec2 whole(settings.width, settings.height);
  f.window = window ? *window : FrameWindow{whole, glm::ivec2(0), whole};
  f.tile = window != nullptr;
  f.ssaa = settings.ssaa;
  checkScreenSize(settings, f.window.screenSize, limits);
  f.screenSize = f.window.screenSize * f.ssaa;
  f.view = camera.view();
  f.projection = camera.projection(static_cast<float>(whole.x) / static_cast<float>(whole.y));
  f.light = shading.eyeLight(f.view);
  // Planned at the output size, whatever the supersampling: s and the
  // buffer are chosen in world terms (a buffer pixel spans so many sampling
  // intervals), so the buffer and all of steps 1 to 3 are the same at any
  // ssaa; only the screen and the canvas are drawn ssaa times larger, and s
  // stays in output pixels.
  // A camera inside the cloud is planned from the points it sees: the
  // sphere's centre may be at the eye or behind it.
  const SeenPoints seen = planningView(camera, whole.x, whole.y, cloud.sphere,
                                       cloud.samplingInterval, cloud.lod, cloud.positions);
  f.plan = planPassOne(settings, camera, cloud.sphere, cloud.samplingInterval, cloud.lod, &seen);
  f.surface = f.plan.params.tooSparse ? SurfaceMode::Splats : settings.surface;
  f.samplingInterval = plannedInterval(cloud.samplingInterval, &seen);
  f.cloudHasColor = cloud.hasColor;
  // The part of the image this frame draws (tiled_render.cpp): its screen,
  // and its buffer in whole pixels of the image's, a margin wider.
  f.frameBuffer = glm::ivec2(f.plan.params.bufferWidth, f.plan.params.bufferHeight);
  f.buffer = f.window.whole() ? BufferWindow{glm::ivec2(0), f.frameBuffer}
                              : bufferWindow(f.window, f.frameBuffer);
  const glm::dvec2 toImage = 1.0 / glm::dvec2(whole), toBuffer = 1.0 / glm::dvec2(f.frameBuffer);
  f.screenProjection =
      windowProjection(f.projection, glm::dvec2(f.window.screenOrigin) * toImage,
                       glm::dvec2(f.window.screenOrigin + f.window.screenSize) * toImage);
  f.bufferProjection = windowProjection(f.projection, glm::dvec2(f.buffer.origin) * toBuffer,
                                        glm::dvec2(f.buffer.origin + f.buffer.size) * toBuffer);
  const float toCentre =
      seen.measured ? seen.depth : glm::length(glm::vec3(camera.eye) - cloud.sphere.centre);
  f.fallbackDepth = std::max(toCentre, camera.nearPlane * 2.0f);
  return f;
}

FrameResources declareResources(FrameGraph& graph, const FrameSetup& setup,
                                const GpuPointCloud& points, cv::Mat& image) {
  FrameResources r;
  r.points = graph.import("points", points);
  r.selection = graph.import("selection", setup.plan.selection);
  const TargetDesc buffer{setup.buffer.size};
  r.depth = graph.create<NearestDepth>("nearest-depth", buffer);
  r.moments = graph.create<MomentSums>("moment-sums", buffer);
  r.resolved = graph.create<ResolvedBuffer>("resolved", buffer);
  r.links = graph.create<LinkTarget>("links", buffer);
  declareScreenResources(graph, setup.window.screenSize, setup.ssaa, image, r);
  return r;
}

void declareScreenResources(FrameGraph& graph, glm::ivec2 output, int ssaa, cv::Mat& image,
                            FrameResources& res) {
  res.screen = graph.create<ScreenTargets>("screen", TargetDesc{output * ssaa});
  res.image = graph.import("image", image);
  graph.output(res.image);
  if (ssaa == 1) {
    graph.output(res.screen);
    return;
  }
  res.outputColor =
      graph.create<gl::Framebuffer>("output-screen", TargetDesc{output, GL_SRGB8_ALPHA8, 1, false});
  res.outputAovs = graph.create<ScreenTargets>("output-aovs", TargetDesc{output, 0, 1, false});
  graph.output(res.outputColor);
}

}  // namespace pbpr
