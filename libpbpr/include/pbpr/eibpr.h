#pragma once
// Pass one of the paper: enhanced image-based point rendering (E-IBPR).
//
//   1. visibility   points -> buffer of (W/s) x (H/s): nearest eye depth per pixel
//   2. moments      points within gamma of that depth -> count, sum q, sum q q^T,
//                   sum colour per pixel, q relative to the pixel's visible point
//   3. PCA resolve  k x k neighbourhood within gamma -> mean, normal (toward the
//                   eye), principal direction e1, eigenvalues, colour, count
//   4. surface      the buffer magnified to W x H as a mesh where neighbouring
//                   depths differ by less than gamma, plus splats behind it on
//                   edges (|n.v| < tau) and silhouettes; Blinn-Phong, a key
//                   light fixed in the world or a headlight
//
// Steps 1 and 2 run on one of two point paths: raster (OpenGL 3.3: GL_POINTS,
// depth test, additive float blending) or compute (OpenGL 4.3: atomics on
// 32-bit fixed point, order-independent).

#include <pbpr/coloring.h>
#include <pbpr/splats.h>

#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace pbpr {

/// Pca: the paper's, from the moments; Average: central differences of
/// neighbouring centroids (IBPR, the method E-IBPR extends); File: the cloud's own normals
/// (PointCloud::normals, from the file) averaged over the same
/// neighbourhood, for comparison with PCA (docs/eibpr.md).
enum class NormalMode { Pca, Average, File };
enum class SurfaceMode { Hybrid, Mesh, Splats };
enum class PointPath { Auto, Raster, Compute };
enum class Aov { Color, Normal, Depth, E1, Count };
/// Key: a light fixed in the world (EibprSettings::keyLight), so shading
/// holds still as the camera moves; Headlight: the light at the eye (the
/// paper's), which turns with the camera.
enum class LightMode { Key, Headlight };

std::string_view toString(NormalMode m);
std::string_view toString(SurfaceMode m);
std::string_view toString(PointPath m);
std::string_view toString(Aov a);
std::string_view toString(LightMode m);
/// Parsers; each throws UsageError naming the valid choices.
NormalMode parseNormalMode(std::string_view s);
SurfaceMode parseSurfaceMode(std::string_view s);
PointPath parsePointPath(std::string_view s);
Aov parseAov(std::string_view s);
LightMode parseLightMode(std::string_view s);

struct EibprSettings {
  int width = 512;
  int height = 512;
  /// Buffer ratio s (screen / buffer size). <= 0: automatic, so that a buffer
  /// pixel at the cloud's centre spans `autoSamples` sampling intervals.
  float bufferRatio = 0.0f;
  float autoSamples = 2.5f;
  /// Depth threshold gamma, world units. <= 0: gammaFactor x sampling interval.
  float gamma = 0.0f;
  float gammaFactor = 3.0f;
  /// k of a fixed k x k PCA neighbourhood (odd, 1..7); 0: chosen per
  /// pixel from the data, growing until the fit holds neighbourhoodPoints
  /// points (at most 7 x 7; docs/eibpr.md).
  int neighbourhood = 0;
  float neighbourhoodPoints = 40.0f;  ///< the adaptive neighbourhood's points per fit
  float edgeTau = 0.3f;               ///< |n.v| below this is an "edge": splats there
  float splatScale =
      1.25f;  ///< splat radius in buffer-pixel footprints (x 0.75: through the corners at 1)
  NormalMode normals = NormalMode::Pca;
  /// A Gaussian splat scene's Gaussians below this opacity are not painted
  /// (pbpr/splats.h: selectPaintedSplats, which also leaves out the
  /// floaters); [0, 1]. Clouds without opacities are drawn whole.
  float minOpacity = kDefaultMinOpacity;
  SurfaceMode surface = SurfaceMode::Hybrid;
  PointPath pointPath = PointPath::Auto;
  /// Level of detail: where the cloud is denser than the buffer needs, each
  /// buffer pixel gets about this many points (a uniform subsample of the
  /// cloud there); <= 0: every point of the chunks in view.
  float lodPointsPerPixel = 8.0f;
  /// At most this many points a frame. -1: automatic (lodPointsPerPixel x
  /// the buffer's pixels, and at least x a quarter of the image's); 0: no
  /// limit. With an automatic s, a cloud with more points than the buffer
  /// can use is drawn with a larger s, 2 where the level of detail keeps a
  /// quarter of the points in view or fewer.
  std::int64_t pointBudget = -1;

  /// Colours are sRGB-encoded, as the points' RGB8 are; shading and blending
  /// decode them and work in linear light, and images come out sRGB.
  glm::vec3 background{1.0f, 1.0f, 1.0f};
  /// A transparent background: alpha 0 where neither the surface nor a
  /// stroke is drawn, the strokes' own alpha at their edges; images come
  /// out BGRA (Frame::color CV_8UC4, straight alpha, as PNG stores it)
  /// and `background` (and the painting's canvas colour) are not drawn
  /// (docs/eibpr.md, "Transparent backgrounds").
  bool transparentBackground = false;
  glm::vec3 materialColor{0.80f, 0.62f, 0.42f};  ///< when the points are not coloured
  /// What colours the points (rgb, intensity, elevation, classification,
  /// scan, normal, material; auto by default), with the scalar ones' map
  /// and range (pbpr/coloring.h).
  ColorSettings color;
  float ambient = 0.18f;
  float diffuse = 0.82f;
  float specular = 0.18f;
  float shininess = 32.0f;
  LightMode light = LightMode::Key;
  /// Direction toward the key light in world coordinates (any length > 0):
  /// by default from the upper left, in front of the default view (which
  /// looks down -z with y up); for a cloud shown with another up axis
  /// (Renderer::upAxis) turned with it (turnedToUpAxis). Surfaces that face away from it get a fill
  /// from the opposite side (docs/eibpr.md).
  glm::vec3 keyLight{-0.4f, 0.5f, 0.77f};

  /// Supersampling: 1, 2 or 4. The screen (pass one's surface and pass
  /// two's canvas) is drawn at ssaa x width by ssaa x height and reduced to
  /// width x height with a box filter in linear light. Everything sized in
  /// pixels (s, stroke sizes, the post-processing) keeps its size in output
  /// pixels, so the image looks the same apart from smoother edges.
  int ssaa = 1;

  bool profile = false;  ///< glFinish around each pass: per-pass times in the frame

  /// Throws UsageError for values outside their ranges.
  void validate() const;
};

/// What a frame cost and which parameters it ran with.
struct FrameStats {
  std::vector<std::pair<std::string, double>> passMs;  ///< when profiling
  double totalMs = 0.0;
  PointPath pointPath = PointPath::Raster;
  int pointDraws = 0;  ///< times the points were submitted this frame
  float bufferRatio = 0.0f;
  float gamma = 0.0f;
  int bufferWidth = 0;
  int bufferHeight = 0;
  std::uint64_t pointsSelected = 0;  ///< points the level of detail gave pass one
  std::uint64_t pointsInView = 0;    ///< points of the chunks in view
  std::size_t chunksInView = 0;
  int pointSubmissions = 0;       ///< dispatches or draws of the point passes
  float samplingInterval = 0.0f;  ///< the spacing gamma and s refer to (of the selected points)
  std::size_t gpuBytes = 0;       ///< GPU memory the renderer holds (points, buffers, targets)
  int ssaa = 1;        ///< the supersampling it was drawn with (bufferRatio is in output pixels)
  int tiles = 1;       ///< tiles it was drawn in (Renderer::renderTiled)
  int tileSize = 0;    ///< their side in output pixels, margin excluded (0: one piece)
  int tileMargin = 0;  ///< the margin each tile was drawn with, output pixels
  /// Painterly frames: the coarse layer's stroke width in output pixels, the
  /// style's or, sized in pixels on an image too large for the points to
  /// cover such strokes (a print), the width they can cover; else 0.
  float strokeSizePx = 0.0f;
  /// The frame as its graph ran it, a pass a line: what each read and
  /// wrote, its time when profiling, the passes dropped (a tiled frame's:
  /// its first tile's). `pbpr-batch render --explain` prints it.
  std::string frameGraph;
};

/// One frame's outputs, all width x height, top row first.
struct Frame {
  cv::Mat color;  ///< CV_8UC3 (BGR); CV_8UC4 (BGRA, straight alpha) with a transparent background
  /// Renderer::renderTiled's stitched AOVs (TileOptions::aovs), raw as
  /// Renderer::readAov gives them.
  std::vector<std::pair<Aov, cv::Mat>> aovs;
  FrameStats stats;
};

/// Encodes AOVs as files hold them: normal and e1 as 16-bit RGB = (v + 1) / 2
/// (CV_16UC3 in OpenCV's BGR order), depth as CV_32FC1 linear eye depth,
/// count as CV_16UC1; background 0.
cv::Mat encodeAov(Aov aov, const cv::Mat& raw);

}  // namespace pbpr
