// Images beyond the context's render targets, in tiles (Renderer::
// renderTiled): one camera for the whole image, each tile a part of its
// frustum (passes/frame_window.h) drawn with a margin and cropped.
//
// What keeps the seams invisible: every tile is planned as the whole image
// (s, the buffer's grid, the point selection, gamma, the strokes' sizes and
// spacing come from the whole image's size and projection); a tile's buffer
// is whole pixels of the whole image's buffer, kBufferMargin wider than its
// screen, so its clusters and its mesh are the whole image's; its screen
// reaches `margin` output pixels beyond the tile, as far as a stroke centred
// outside can paint into it and the edge mask's filters read; pixel strokes
// keep the whole image's grid and ids, anchored strokes their points' ids,
// so the jitter and the painting order are the same. The post-processing
// runs once on the stitched image (the grain is the whole image's), with
// the edge mask made tile by tile from each tile's AOVs.

#include <pbpr/error.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "painterly/post_steps.h"
#include "passes/pass_one_params.h"
#include "passes/profiler.h"
#include "renderer_impl.h"
#include "sys/memory.h"

namespace pbpr {

namespace {

using Clock = PassProfiler::Clock;

// The edge mask reads postEdgeReach(s) output pixels around a pixel (at
// least 6: its filters, 3 x 3 windows and 7 x 7 blur, post.cpp); 2 to spare.
constexpr int kPostSpare = 2;
// Pass one alone: the screen is the buffer's mesh and splats, which the
// buffer's margin covers; a pixel for rounding.
constexpr int kPassOneMargin = 2;
// A stroke larger than this (a camera inside the cloud) may be cut at a seam.
constexpr int kMaxMargin = 512;
// Bytes a tile's targets take per screen pixel (the screen's five targets
// and depth, the canvas) and per output pixel (the reductions at ssaa > 1,
// the AOV readbacks as RGBA32F).
constexpr double kScreenBytes = 36.0;
constexpr double kOutputBytes = 72.0;

// Bytes the per-frame targets of a frame `width` x `height` take.
double targetBytes(int width, int height, int ssaa) {
  return (kScreenBytes * ssaa * ssaa + kOutputBytes) * static_cast<double>(width) * height;
}

std::string gigabytes(double bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f GB", bytes / 1e9);
  return text;
}

// Output pixels the largest stroke reaches from its centre: the coarse
// layer's width (`pixelWidth` for sizes in pixels) with its jitter, its
// length (x 3 stretched), nearer than the cloud's centre by up to the
// sphere's radius (strokes sized in world terms, or anchored at the size
// they have at the centre, grow as they come nearer), with a quarter more
// for the perspective at the frame's edge.
int strokeReach(const PainterlySettings& p, float pixelWidth, float pixelPerDepth,
                float referenceDepth, float nearestDepth, double samplingInterval) {
  float widthPx = pixelWidth;
  if (p.sizeUnit != SizeUnit::Pixels) {
    const double world = p.strokeSize * (p.sizeUnit == SizeUnit::Samples ? samplingInterval : 1.0);
    widthPx = static_cast<float>(world / (pixelPerDepth * referenceDepth));
  }
  const bool fixedInPixels =
      p.placement == StrokePlacement::Pixels && p.sizeUnit == SizeUnit::Pixels;
  const float nearer = fixedInPixels ? 1.0f : referenceDepth / nearestDepth;
  const float width = widthPx * (1.0f + p.sizeJitter) * nearer;
  const float length = width * p.aspect * (p.anisotropic ? 3.0f : 1.0f);
  return static_cast<int>(std::ceil(1.25f * 0.5f * std::hypot(width, length)));
}

// Copies `part`'s rows and columns [from, from + size) (top row first) to
// `to` at `at`.
void paste(const cv::Mat& part, cv::Point from, cv::Size size, cv::Mat& to, cv::Point at) {
  part(cv::Rect(from, size)).copyTo(to(cv::Rect(at, size)));
}

// Bytes a pixel of an AOV as readAov gives it.
double aovBytes(Aov aov) {
  return aov == Aov::Normal || aov == Aov::E1 ? 12.0 : 4.0;
}

}  // namespace

bool Renderer::Impl::shouldTile(const EibprSettings& settings) const {
  const int limit = maxUntiledSize(settings.ssaa);
  return settings.width > limit || settings.height > limit ||
         targetBytes(settings.width, settings.height, settings.ssaa) >
             static_cast<double>(kTileTargetBytes);
}

int Renderer::Impl::maxUntiledSize(int ssaa) const {
  const gl::TargetLimits& l = limits;
  const int side =
      std::min({l.maxTextureSize, l.maxRenderbufferSize, l.maxViewportWidth, l.maxViewportHeight});
  return side / std::max(ssaa, 1);
}

// The margin: as far as a stroke reaches and the edge mask reads.
int Renderer::Impl::tileMargin(const Camera& cameraIn, const EibprSettings& settings,
                               const PainterlySettings* painterly) const {
  if (!painterly) return kPassOneMargin;
  const Renderer::Impl& s = *this;
  const Camera camera = s.frameCamera(cameraIn, settings);
  const SeenPoints seen = planningView(camera, settings.width, settings.height, s.sphere,
                                       s.samplingInterval, s.lod, s.host.positions);
  const PassOnePlan plan =
      planPassOne(settings, camera, s.sphere, s.samplingInterval, s.lod, &seen);
  const float referenceDepth = plan.params.referenceDepth;
  const float nearest = std::max(referenceDepth - s.sphere.radius, camera.nearPlane);
  const float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);
  const float pixelPerDepth =
      2.0f / (camera.projection(aspect)[1][1] * static_cast<float>(settings.height));
  // The strokes' width as the frame's stroke pass will have it: s and
  // the anchors' density are the whole image's.
  const float ratio = plan.params.ratio;
  const float pixelWidth =
      pixelStrokeWidth(*painterly, s.anchors.lowDensity(), ratio, pixelPerDepth, referenceDepth);
  const int postReach = painterly->post.edgeDarkening ? postEdgeReach(ratio) : postEdgeReach(1.0f);
  const int margin = strokeReach(*painterly, pixelWidth, pixelPerDepth, referenceDepth, nearest,
                                 plannedInterval(s.samplingInterval, &seen)) +
                     postReach + kPostSpare;
  return std::min(margin, kMaxMargin);
}

namespace {

// The smallest tile side asked for or left by the margin.
constexpr int kMinTileSide = 16;

// The tile's side: within the render targets and kTileTargetBytes, its
// margin included, and no larger than the image (a larger one is the same
// single tile); throws UsageError when no tile fits.
int tileSide(const gl::TargetLimits& l, int limit, const EibprSettings& settings, int margin,
             const TileOptions& options) {
  const int ssaa = settings.ssaa;
  const double perOutputPixel = kScreenBytes * ssaa * ssaa + kOutputBytes;
  const int memorySide =
      static_cast<int>(std::sqrt(static_cast<double>(kTileTargetBytes) / perOutputPixel));
  const int largest = std::min(limit, memorySide) - 2 * margin;
  if (options.tileSize < 0) throw UsageError("the tile size must be positive (0: automatic)");
  if (options.tileSize > 0 && options.tileSize < kMinTileSide) {
    throw UsageError("a tile size of " + std::to_string(options.tileSize) +
                     " is too small: tiles are at least " + std::to_string(kMinTileSide) +
                     " pixels a side (0: automatic)");
  }
  const int imageSide = std::max(settings.width, settings.height);
  const int side = std::min(options.tileSize > 0 ? options.tileSize : largest, imageSide);
  // The largest screen a tile draws: the tile and its margin, within the image.
  const int screenSide = std::min(side + 2 * margin, imageSide);
  if (screenSide > limit) {
    const std::string drawn = std::to_string(screenSide * ssaa);
    throw UsageError(
        "tiles of " + std::to_string(side) + " pixels with their margin of " +
        std::to_string(margin) + " draw up to " + drawn + " x " + drawn + " at ssaa " +
        std::to_string(ssaa) + ", beyond this context's render targets (GL_MAX_TEXTURE_SIZE " +
        std::to_string(l.maxTextureSize) + ", GL_MAX_RENDERBUFFER_SIZE " +
        std::to_string(l.maxRenderbufferSize) + ", GL_MAX_VIEWPORT_DIMS " +
        std::to_string(l.maxViewportWidth) + " x " + std::to_string(l.maxViewportHeight) +
        "): use a tile size of at most " + std::to_string(std::max(limit - 2 * margin, 1)));
  }
  if (side < kMinTileSide && side < imageSide) {
    throw UsageError("the strokes need a tile margin of " + std::to_string(margin) +
                     " pixels, which leaves tiles of " + std::to_string(side) +
                     " pixels at most: use smaller strokes or a smaller ssaa");
  }
  return side;
}

// The memory the whole image takes while it is stitched and posted: the
// image and the post's copy, the edge mask and the grain (with its two
// noise fields while it is made), the AOVs asked for; and a tile's
// readbacks. Asked before any work, so that a print size too large for
// the machine ends with exit 1 and the sizes, not an out-of-memory kill.
void checkStitchMemory(const EibprSettings& settings, bool painterly, const TileOptions& options,
                       int side, int margin) {
  const int width = settings.width, height = settings.height;
  const int channels = settings.transparentBackground ? 4 : 3;
  const double pixels = static_cast<double>(width) * height;
  double perPixel = 2.0 * channels + (painterly ? 1.0 + 12.0 : 0.0);
  for (Aov aov : options.aovs) perPixel += aovBytes(aov);
  const double tilePixels = static_cast<double>(side + 2 * margin) * (side + 2 * margin);
  const double needed = pixels * perPixel + tilePixels * (kOutputBytes + 16.0);
  const std::uint64_t available = sys::availableMemoryBytes();
  if (available > 0 && needed > static_cast<double>(available)) {
    throw Error("an image of " + std::to_string(width) + " x " + std::to_string(height) +
                " needs about " + gigabytes(needed) + " of memory while it is stitched and " +
                "post-processed, but only " + gigabytes(static_cast<double>(available)) +
                " are available: render a smaller image, or free memory");
  }
}

// The whole image as its tiles fill it: the colour, the edge mask (from
// each tile's AOVs), the AOVs asked for, the first tile's figures with the
// passes' times summed over the tiles.
}  // namespace

struct TileStitch {
  cv::Mat color;
  cv::Mat edgeMask;
  cv::Mat grain;  ///< the surface grain space's, from each tile's AOVs
  Frame result;
};

// The tile [lo, hi) of the image (GL's rows, from the bottom), drawn with
// its screen a margin wider, `first` for the figures.
void Renderer::Impl::stitchTile(const Camera& camera, const EibprSettings& settings,
                                const PainterlySettings* painterly, glm::ivec2 lo, glm::ivec2 hi,
                                int margin, bool first, TileStitch& out) {
  Renderer::Impl& s = *this;
  const glm::ivec2 image(settings.width, settings.height);
  const glm::ivec2 screenLo = glm::max(lo - margin, glm::ivec2(0));
  const glm::ivec2 screenHi = glm::min(hi + margin, image);
  const FrameWindow window{image, screenLo, screenHi - screenLo};
  Frame tile = s.frame(camera, settings, painterly, &window);
  // Images are top row first: the tile's rows in its screen's image and in the whole's.
  const cv::Point from(lo.x - screenLo.x, screenHi.y - hi.y);
  const cv::Point at(lo.x, image.y - hi.y);
  const cv::Size size(hi.x - lo.x, hi.y - lo.y);
  paste(tile.color, from, size, out.color, at);
  if (!out.edgeMask.empty()) {
    const cv::Mat mask = postEdgeMask(s.readAov(Aov::Depth), s.readAov(Aov::Normal),
                                      painterly->post, tile.color.size(), tile.stats.bufferRatio);
    paste(mask, from, size, out.edgeMask, at);
  }
  if (!out.grain.empty()) {
    // The tile's screen, top row first, in the whole image.
    const cv::Rect screen(screenLo.x, image.y - screenHi.y, tile.color.cols, tile.color.rows);
    const CanvasView view = s.canvasView(s.frameCamera(camera, settings));
    const cv::Mat grain =
        postGrain(painterly->post, painterly->seed, screen, cv::Size(image.x, image.y), &view,
                  s.readAov(Aov::Depth), s.readAov(Aov::Normal));
    paste(grain, from, size, out.grain, at);
  }
  for (auto& [aov, stitched] : out.result.aovs) {
    const cv::Mat part = s.readAov(aov);
    if (stitched.empty()) stitched.create(image.y, image.x, part.type());
    paste(part, from, size, stitched, at);
  }
  if (first) {
    out.result.stats = tile.stats;
    return;
  }
  std::vector<std::pair<std::string, double>>& sum = out.result.stats.passMs;
  for (std::size_t i = 0; i < sum.size() && i < tile.stats.passMs.size(); ++i)
    sum[i].second += tile.stats.passMs[i].second;
}

Frame Renderer::Impl::tiledFrame(const Camera& cameraIn, const EibprSettings& settings,
                                 const PainterlySettings* painterly, const TileOptions& options) {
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
  const auto start = Clock::now();
  const int width = settings.width, height = settings.height;
  const int margin = tileMargin(cameraIn, settings, painterly);
  const int side = tileSide(limits, maxUntiledSize(settings.ssaa), settings, margin, options);
  const int cols = (width + side - 1) / side;
  const int rows = (height + side - 1) / side;
  checkStitchMemory(settings, painterly != nullptr, options, side, margin);

  TileStitch out;
  out.color.create(height, width, CV_8UC(settings.transparentBackground ? 4 : 3));
  const bool edges =
      painterly && painterly->post.edgeDarkening && painterly->post.edgeStrength > 0.0f;
  if (edges) out.edgeMask.create(height, width, CV_8UC1);
  const bool surfaceGrain =
      painterly && painterly->post.canvasGrain && painterly->post.grainSpace == GrainSpace::Surface;
  if (surfaceGrain) out.grain.create(height, width, CV_32FC1);
  for (Aov aov : options.aovs) out.result.aovs.emplace_back(aov, cv::Mat());
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const glm::ivec2 lo(c * width / cols, r * height / rows);
      const glm::ivec2 hi((c + 1) * width / cols, (r + 1) * height / rows);
      stitchTile(cameraIn, settings, painterly, lo, hi, margin, r == 0 && c == 0, out);
    }
  }

  Frame& result = out.result;
  const auto postStart = Clock::now();
  if (painterly && !surfaceGrain) {
    const CanvasView view = canvasView(frameCamera(cameraIn, settings));
    const cv::Size whole(width, height);
    out.grain = postGrain(painterly->post, painterly->seed, cv::Rect(cv::Point(0, 0), whole), whole,
                          &view, cv::Mat(), cv::Mat());
  }
  result.color = painterly
                     ? postProcessWithEdges(out.color, out.edgeMask, out.grain, painterly->post)
                     : out.color;
  FrameStats& stats = result.stats;
  if (painterly && settings.profile)
    stats.passMs.emplace_back("post (stitched)", msBetween(postStart, Clock::now()));
  stats.tiles = rows * cols;
  stats.tileSize = side;
  stats.tileMargin = margin;
  stats.totalMs = msBetween(start, Clock::now());
  // The targets hold the last tile: readAov has nothing of the whole image.
  lastFrameTiled = rows * cols > 1;
  return std::move(result);
}

Frame Renderer::renderTiled(const Camera& camera, const EibprSettings& eibpr,
                            const PainterlySettings* painterly, const TileOptions& tiles) {
  impl_->followStream(camera, eibpr);
  impl_->prepare(eibpr);
  return impl_->tiledFrame(camera, eibpr, painterly, tiles);
}

int Renderer::maxUntiledSize(int ssaa) const {
  return impl_->maxUntiledSize(ssaa);
}

bool Renderer::shouldTile(const EibprSettings& settings) const {
  return impl_->shouldTile(settings);
}

}  // namespace pbpr
