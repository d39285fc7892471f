#pragma once
// What one frame is drawn with, derived once before any pass is declared:
// the camera's matrices (the whole image's; for a tile, the screen's and
// the buffer's parts of it), pass one's plan (s, the buffer, the level of
// detail's selection, gamma), the sizes of the buffer and the screen, and
// the frame's resources as its graph names them. Each pass builds its own
// parameters from it (its declare function, beside the pass). What follows
// from the settings alone (colours in linear light, the key light) is made
// when the settings change (SettingsShading), not in every frame.
// Pure CPU code but for the graph's handles.

#include <pbpr/camera.h>
#include <pbpr/eibpr.h>

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

#include "gl/objects.h"
#include "passes/cluster_buffer.h"
#include "passes/frame_graph.h"
#include "passes/frame_window.h"
#include "passes/gpu_point_cloud.h"
#include "passes/pass_one_params.h"

namespace pbpr {

/// The settings' colours and light as the shaders take them.
struct SettingsShading {
  glm::vec3 material{0.8f};      ///< linear
  glm::vec4 background{1.0f};    ///< linear, premultiplied (alpha 0: transparent)
  glm::vec3 materialSrgb{0.8f};  ///< as the settings give it (the strokes decode it)
  glm::vec4 lighting{0.18f, 0.82f, 0.18f, 32.0f};
  bool headlight = false;
  glm::vec3 keyLight{0.0f, 0.0f, 1.0f};  ///< unit, world
  bool normalColor = false;              ///< ColorMode::Normal (ShownAttributes)
  /// The light as lighting.glsl takes it: the unit direction toward the key
  /// light in the eye space of `view`, w = 1; a headlight: (0, 0, 1, 0).
  glm::vec4 eyeLight(const glm::mat4& view) const;
};
SettingsShading shadingOf(const EibprSettings& settings, bool normalColor);

/// What the plan reads of the cloud.
struct CloudFacts {
  const BoundingSphere& sphere;
  double samplingInterval;
  const PointLod& lod;
  const std::vector<glm::vec3>& positions;  ///< in the LOD's order
  bool hasColor;  ///< the GPU copy shows colours (else the material colour)
};

struct FrameSetup {
  FrameSetup(const EibprSettings& s, const SettingsShading& sh, const Camera& c)
      : settings(s), shading(sh), camera(c) {}
  const EibprSettings& settings;
  const SettingsShading& shading;
  Camera camera;  ///< in the cloud's local frame, clip planes set
  glm::mat4 view{1.0f};
  glm::mat4 projection{1.0f};        ///< the whole image's
  glm::mat4 screenProjection{1.0f};  ///< this frame's screen's part of it
  glm::mat4 bufferProjection{1.0f};  ///< this frame's buffer's part of it
  glm::vec4 light{0.0f};             ///< SettingsShading::eyeLight of view
  PassOnePlan plan;
  FrameWindow window;         ///< output pixels
  BufferWindow buffer;        ///< this frame's part of the whole image's buffer
  glm::ivec2 frameBuffer{0};  ///< the whole image's buffer
  glm::ivec2 screenSize{0};   ///< drawn: ssaa x the window's screen
  int ssaa = 1;
  bool tile = false;              ///< a part of a tiled image: no post-processing
  double samplingInterval = 0.0;  ///< the cloud's, or the seen spacing (plannedInterval)
  bool cloudHasColor = false;     ///< CloudFacts::hasColor
  /// settings.surface; splats of the points for a cloud too sparse for a
  /// mesh at this size (PassOneParams::tooSparse), which would draw nothing.
  SurfaceMode surface = SurfaceMode::Hybrid;
  float fallbackDepth = 1.0f;  ///< eye depth for the vertices of empty buffer pixels
  bool supersampled() const { return ssaa > 1; }
};

/// The frame of `camera` (local, clip planes set) at `settings`; with a
/// window, the part of the tiled image it names. Throws UsageError when the
/// screen is beyond the context's render targets (`limits`).
FrameSetup planFrame(const Camera& camera, const EibprSettings& settings,
                     const SettingsShading& shading, const CloudFacts& cloud,
                     const FrameWindow* window, const gl::TargetLimits& limits);

/// The resources of a frame's graph. Supersampled (ssaa > 1), the screen is
/// reduced to `outputColor` (its colour) and `outputAovs` (the others).
struct FrameResources {
  Handle<const GpuPointCloud> points;
  Handle<const PointSelection> selection;
  Handle<NearestDepth> depth;
  Handle<MomentSums> moments;
  Handle<ResolvedBuffer> resolved;
  Handle<LinkTarget> links;
  Handle<ScreenTargets> screen;
  Handle<gl::Framebuffer> outputColor;
  Handle<ScreenTargets> outputAovs;
  Handle<cv::Mat> image;  ///< the frame's image on the CPU
  /// The AOVs at the output size: the screen, or its reduction.
  Handle<ScreenTargets> aovs() const { return outputAovs.valid() ? outputAovs : screen; }
};

/// Imports the points, the selection and `image`, creates the targets at
/// the setup's sizes, and names the outputs (the image, and what readAov
/// reads after the frame).
FrameResources declareResources(FrameGraph& graph, const FrameSetup& setup,
                                const GpuPointCloud& points, cv::Mat& image);
/// The screen's part of that: the screen at ssaa x `output`, its
/// reductions when supersampled, `image`, and the outputs.
void declareScreenResources(FrameGraph& graph, glm::ivec2 output, int ssaa, cv::Mat& image,
                            FrameResources& res);

/// Throws UsageError when a screen of `window` output pixels at the
/// settings' ssaa is beyond the context's render targets.
void checkScreenSize(const EibprSettings& settings, glm::ivec2 window,
                     const gl::TargetLimits& limits);

}  // namespace pbpr
