#pragma once
// The stroke pass (pass two): strokes from pass one's buffers, painted over
// a canvas. Inputs: the point cloud (anchors), pass one's resolved buffer
// and screen targets, the camera, the settings. Output: the canvas target.

#include <pbpr/painterly.h>
#include <pbpr/palette.h>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "gl/objects.h"
#include "gl/program.h"
#include "passes/cluster_buffer.h"
#include "passes/gpu_point_cloud.h"

namespace pbpr {

/// hash32() and strokeHash() of shaders/hash.h, the text the stroke shaders include.
std::uint32_t strokeHash32(std::uint32_t x);
std::uint32_t strokeHash(std::uint32_t id, std::uint32_t seed, std::uint32_t layer);

struct StrokeFrame {
  glm::mat4 view{1.0f};
  glm::mat4 projection{1.0f};  ///< the screen's
  /// The resolved buffer's, and where that buffer lies in the whole image's
  /// (a tile's: tiled_render.cpp; else the screen's, at 0, the buffer's size).
  glm::mat4 bufferProjection{1.0f};
  glm::ivec2 bufferOrigin{0};
  glm::ivec2 frameBufferSize{0};  ///< 0: the resolved buffer's own
  float gamma = 0.0f;
  float bufferRatio = 1.0f;  ///< s: screen pixels per buffer pixel
  double samplingInterval = 0.0;
  float referenceDepth =
      1.0f;  ///< eye depth of the cloud's centre (sizes in samples/world -> pixels)
  /// The camera's near plane: no anchor is nearer (the most a stroke can
  /// grow, nearStrokeBoost()).
  float nearPlane = 0.0f;
  /// The whole image's smaller side in output pixels (a tile's frame too):
  /// the coarse layer's width is capped at kMaxCoarseShare of it.
  int imageSide = 0;
  float lowDensity = 1.0f;  ///< a low quantile of the points' densities (points per unit area)
  /// Canvas pixels per output pixel along x and y (EibprSettings::ssaa):
  /// sizes in pixels are output pixels, the canvas is this much larger.
  int pixelScale = 1;
  // Pass one's lighting (SurfaceParams), for the anchored strokes' colour.
  glm::vec4 lighting{0.18f, 0.82f, 0.18f, 32.0f};
  glm::vec4 light{0.0f, 0.0f, 1.0f, 1.0f};
  glm::vec3 materialColor{0.8f};  ///< sRGB-encoded, as the settings give it (strokes.vert decodes)
  bool normalColor = false;  ///< anchored strokes coloured by their world normal (--color normal)
  /// No canvas colour: the canvas starts transparent (0, 0, 0, 0) and holds
  /// premultiplied colour, the strokes' coverage in alpha.
  bool transparent = false;
};

/// The coarse layer's width in output pixels, for strokes sized in pixels:
/// the style's strokeSize, or wider where the points cannot cover strokes
/// that fine at this image size (a cloud sized for the screen printed at
/// 9933 x 7016 has fewer points on screen than 14-pixel strokes need, and
/// the canvas would show between them). `lowDensity`: StrokeAnchors'
/// (anchored strokes); `bufferRatio`: s (pixel strokes); `pixelPerDepth`:
/// an output pixel's eye-space width at unit depth.
float pixelStrokeWidth(const PainterlySettings& settings, float lowDensity, float bufferRatio,
                       float pixelPerDepth, float referenceDepth);

/// Anchored strokes keep their world size, so a stroke at depth d is
/// referenceDepth / d times its layer's width at the reference depth. Near
/// the eye that growth is capped at kMaxNearStrokeGrowth: a stroke nearer
/// than referenceDepth / kMaxNearStrokeGrowth is drawn smaller by the
/// factor that keeps it there, and its density test keeps more strokes in
/// proportion (its spacing shrinks with its width), down to what the
/// anchors can cover (every anchor kept). strokes.vert applies it per
/// stroke; the CPU's pre-selection widens the keep probability by
/// nearStrokeBoost(), the square of the most any stroke in front of the
/// near plane shrinks.
inline constexpr float kMaxNearStrokeGrowth = 2.0f;

/// Where the anchors lie so far apart on screen that only strokes wider
/// than kMaxCoarseShare of the image's smaller side would cover them (a
/// camera a metre from the wall of a room scanned from its middle), the
/// coarse layer keeps that width (or the style's, if larger) and pass one's
/// image is painted under the strokes, at an opacity that grows from 0
/// where the cap just binds to 1 where the anchors would need twice its
/// width, so that it comes in by degrees along a path.
inline constexpr float kMaxCoarseShare = 1.0f / 8.0f;
struct CoarseWidth {
  float widthPx = 0.0f;     ///< the coarse layer's width, output pixels
  float underpaint = 0.0f;  ///< opacity of pass one's image under the strokes
};
CoarseWidth cappedCoarseWidth(float coverablePx, float strokeSizePx, int imageSide);
double nearStrokeBoost(const StrokeFrame& frame);

/// Called before an anchored layer is drawn with the anchors it may submit
/// (ids[0..count)): their frames must be on the GPU by the time it returns,
/// and it returns the anchors' densities by id (valid for those ids at
/// least), with which the pass submits only the anchors that can pass
/// strokes.vert's density test.
using AnchorFramesNeeded =
    std::function<const std::vector<float>&(const std::vector<GLuint>& ids, std::size_t count)>;

/// The anchors among ids[0..count) (a prefix of the hash order) that can
/// pass strokes.vert's density test (hash below the keep probability of
/// their density at `spacing`, widened for the fade), in the same order;
/// with a margin of 0.1% on the keep probability, so that the shader,
/// which still tests each one, sees every anchor it would keep. Empty
/// `densities` keeps all. `boost` (>= 1) widens every keep probability by
/// that factor (nearStrokeBoost(): strokes near the eye are kept more
/// densely).
std::vector<GLuint> strokeCandidates(const std::vector<GLuint>& ids, std::size_t count,
                                     const std::vector<float>& densities, double spacing,
                                     float fade, std::uint32_t seed, std::uint32_t layer,
                                     double boost = 1.0);

class StrokePass {
 public:
  StrokePass();
  /// Paints into `canvas` (cleared to the canvas colour or pass one's image
  /// first), blending in linear light (an sRGB canvas, sRGB writes on);
  /// returns the number of stroke candidates submitted.
  int execute(const GpuPointCloud& cloud, std::size_t pointCount, const ResolvedBuffer& resolved,
              const ScreenTargets& screen, gl::Framebuffer& canvas, const StrokeFrame& frame,
              const PainterlySettings& settings, const AnchorFramesNeeded& framesNeeded = {});
  /// The last execute()'s coarse-layer stroke width in output pixels: the
  /// style's, or wider where the points cannot cover strokes that fine.
  float strokeSizePx() const { return strokeSizePx_; }

 private:
  // One layer's strokes: on the whole image's buffer grid (pixel strokes),
  // or on the anchors that can pass the density test; the number submitted.
  // Pass one's image over the canvas at `opacity`, on its surface (the
  // style's underpaint, or cappedCoarseWidth's where that is more).
  void drawUnderpaint(const ScreenTargets& screen, float opacity);
  int drawGridLayer(glm::ivec2 frameBuffer, float spacingPx, const StrokeFrame& frame,
                    const PainterlySettings& settings, int layer);
  int drawAnchorLayer(const gl::Program& p, const GpuPointCloud& cloud, std::size_t pointCount,
                      double spacing, const StrokeFrame& frame, const PainterlySettings& settings,
                      int layer, const AnchorFramesNeeded& framesNeeded);
  const gl::Buffer& anchorOrder(std::size_t pointCount, std::uint32_t seed, std::uint32_t layer);
  const gl::Buffer& gridOrder(int candidates, std::uint32_t seed, std::uint32_t layer);
  gl::Texture2D& brush(const std::string& name);
  // The palette `settings` ask for (empty when off), read once per image
  // and K.
  const Palette& palette(const PaletteSettings& settings);

  gl::ProgramVariants anchored_;  // switch NORMAL_COLOR
  gl::Program pixels_;
  gl::Program underpaint_;
  gl::VertexArray empty_;
  struct Order {
    std::size_t count = 0;
    std::uint32_t seed = 0;
    gl::Buffer buffer;
    std::vector<GLuint> ids;  ///< the CPU copy (anchored layers: which frames a prefix needs)
  };
  std::map<std::uint32_t, Order> anchorOrders_;     // by layer
  std::map<std::uint32_t, Order> gridOrders_;       // by layer
  std::map<std::uint32_t, gl::Buffer> candidates_;  // by layer: this frame's strokeCandidates
  std::string brushName_;
  gl::Texture2D brush_{gl::NoCreate};
  glm::vec4 brushRect_{0.0f, 0.0f, 1.0f, 1.0f};  ///< the painted part of the brush (uv min, max)
  glm::vec2 brushTexels_{1.0f};                  ///< its size in texels of the atlas's base level
  float strokeSizePx_ = 0.0f;
  std::string paletteKey_;  ///< the image and K of palette_; empty: none read
  Palette palette_;
};

}  // namespace pbpr
