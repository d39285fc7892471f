#include "painterly/strokes.h"

#include <pbpr/brush.h>
#include <pbpr/error.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "gl/check.h"
#include "gl/state.h"
#include "image/srgb.h"

namespace pbpr {

namespace shader {
using uint = std::uint32_t;
#include "shaders/hash.h"
}  // namespace shader

std::uint32_t strokeHash32(std::uint32_t x) {
  return shader::hash32(x);
}

std::uint32_t strokeHash(std::uint32_t id, std::uint32_t seed, std::uint32_t layer) {
  return shader::strokeHash(id, seed, layer);
}

namespace {
gl::ShaderSource strokeStage(GLenum stage, const char* file, bool pixels) {
  std::vector<std::string> includes = {"hash.h", "color.glsl", "lighting.glsl",
                                       "stroke_common.glsl"};
  if (stage == GL_GEOMETRY_SHADER) includes.emplace_back("palette.glsl");
  gl::ShaderSource s{stage, file, {}, 330, includes};
  if (pixels) s.defines.emplace_back("PIXELS", "1");
  return s;
}

// The brush's mipmap levels below its 128-texel cells (down to 8).
constexpr int kBrushMipLevels = 4;

// The mipmap level for strokes `widthPx` wide (canvas pixels) and `aspect`
// times as long: the one nearest to a texel a pixel along the less minified
// of the two axes. One level for a whole layer, whose strokes' pixel sizes
// vary only with the jitter and the depth: a trilinear lookup per fragment
// cost llvmpipe a fifth of the stroke pass. A stroke seen edge-on (much
// thinner than wide) keeps its layer's level, so it stays opaque instead of
// blurring into a faint smear.
int brushLevel(float widthPx, float aspect, glm::vec2 paintedTexels) {
  const float along = paintedTexels.x / std::max(widthPx * aspect, 1e-3f);
  const float across = paintedTexels.y / std::max(widthPx, 1e-3f);
  const float minification = std::max(std::min(along, across), 1.0f);
  return std::clamp(static_cast<int>(std::lround(std::log2(minification))), 0, kBrushMipLevels);
}

// Ids 0..count-1 ordered by their hash: the painting order (deterministic,
// and unrelated to where a stroke sits, so no direction of overlap shows).
std::vector<GLuint> hashOrder(std::size_t count, std::uint32_t seed, std::uint32_t layer) {
  std::vector<GLuint> ids(count);
  std::iota(ids.begin(), ids.end(), 0u);
  std::vector<std::uint32_t> keys(count);
  for (std::size_t i = 0; i < count; ++i)
    keys[i] = strokeHash(static_cast<std::uint32_t>(i), seed, layer);
  std::sort(ids.begin(), ids.end(),
            [&](GLuint a, GLuint b) { return keys[a] != keys[b] ? keys[a] < keys[b] : a < b; });
  return ids;
}
}  // namespace

// Anchored strokes need a point within each stroke spacing where the cloud
// is sparsest (the low quantile of the densities; the 1.2 is the fade's
// widening of the keep probability, strokes.vert, with a margin); pixel
// strokes need a buffer pixel, s wide, per spacing cell. At screen sizes
// this lies below the styles' sizes (builtin:scene at 512 x 512: 3.9 px
// anchored, 6.3 px pixels; it grows with the image's height, past the
// default 14 at about 1,840 pixels high for anchored strokes, 1,150 for
// pixel strokes), so the look changes only where strokes would leave gaps.
float pixelStrokeWidth(const PainterlySettings& settings, float lowDensity, float bufferRatio,
                       float pixelPerDepth, float referenceDepth) {
  double spacingPx = 0.0;
  if (settings.placement == StrokePlacement::Pixels) {
    spacingPx = static_cast<double>(bufferRatio);
  } else if (lowDensity > 0.0f) {
    const double pixelWorld =
        static_cast<double>(pixelPerDepth) * std::max(static_cast<double>(referenceDepth), 1e-12);
    spacingPx = 1.2 / std::sqrt(static_cast<double>(lowDensity)) / pixelWorld;
  }
  const double coverable = spacingPx / std::max(static_cast<double>(settings.spacing), 0.05);
  return std::max(settings.strokeSize, static_cast<float>(coverable));
}

CoarseWidth cappedCoarseWidth(float coverablePx, float strokeSizePx, int imageSide) {
  const float cap = std::max(strokeSizePx, kMaxCoarseShare * static_cast<float>(imageSide));
  if (imageSide <= 0 || coverablePx <= cap) return {coverablePx, 0.0f};
  return {cap, std::clamp(coverablePx / cap - 1.0f, 0.0f, 1.0f)};
}

double nearStrokeBoost(const StrokeFrame& frame) {
  if (!(frame.nearPlane > 0.0f)) return 1.0;
  const double growth = static_cast<double>(frame.referenceDepth) / frame.nearPlane;
  const double shrink = growth / static_cast<double>(kMaxNearStrokeGrowth);
  return shrink > 1.0 ? shrink * shrink : 1.0;
}

std::vector<GLuint> strokeCandidates(const std::vector<GLuint>& ids, std::size_t count,
                                     const std::vector<float>& densities, double spacing,
                                     float fade, std::uint32_t seed, std::uint32_t layer,
                                     double boost) {
  count = std::min(count, ids.size());
  std::vector<GLuint> kept;
  // strokes.vert's test in float: keep = 1 / (spacing^2 density) / (1 -
  // fade / 2), r = (hash >> 8) / 2^24. A spacing whose square a float
  // cannot hold keeps everything (the shader's keep is then infinite).
  const auto spacing2 = static_cast<float>(spacing) * static_cast<float>(spacing);
  if (densities.empty() || !(spacing2 > 0.0f) || !std::isfinite(spacing2)) {
    kept.assign(ids.begin(), ids.begin() + static_cast<std::ptrdiff_t>(count));
    return kept;
  }
  const double widen = 1.001 * std::max(boost, 1.0) / (1.0 - 0.5 * static_cast<double>(fade));
  for (std::size_t k = 0; k < count; ++k) {
    const GLuint id = ids[k];
    // Unknown, zero or NaN: the smallest density, which keeps the anchor.
    const double d = id < densities.size() ? static_cast<double>(densities[id]) : 0.0;
    const double density = d > 1e-30 ? d : 1e-30;
    const double keep = widen / (static_cast<double>(spacing2) * density);
    const double r = static_cast<double>(strokeHash(id, seed, layer) >> 8u) / 16777216.0;
    if (r < keep) kept.push_back(id);
  }
  return kept;
}

StrokePass::StrokePass()
    : anchored_({strokeStage(GL_VERTEX_SHADER, "strokes.vert", false),
                 strokeStage(GL_GEOMETRY_SHADER, "strokes.geom", false),
                 {GL_FRAGMENT_SHADER, "strokes.frag"}},
                {"NORMAL_COLOR"}),
      pixels_({strokeStage(GL_VERTEX_SHADER, "strokes.vert", true),
               strokeStage(GL_GEOMETRY_SHADER, "strokes.geom", true),
               {GL_FRAGMENT_SHADER, "strokes.frag"}}),
      underpaint_(
          {{GL_VERTEX_SHADER, "fullscreen.vert"}, {GL_FRAGMENT_SHADER, "underpaint.frag"}}) {
  anchored_.get(0);  // at once: a shader error shows on construction
}

const gl::Buffer& StrokePass::anchorOrder(std::size_t pointCount, std::uint32_t seed,
                                          std::uint32_t layer) {
  Order& o = anchorOrders_[layer];
  if (o.count != pointCount || o.seed != seed) {
    o.ids = hashOrder(pointCount, seed, layer);
    o.buffer.setData(GL_ELEMENT_ARRAY_BUFFER, o.ids.data(), o.ids.size() * sizeof(GLuint));
    o.count = pointCount;
    o.seed = seed;
  }
  return o.buffer;
}

const gl::Buffer& StrokePass::gridOrder(int candidates, std::uint32_t seed, std::uint32_t layer) {
  Order& o = gridOrders_[layer];
  if (o.count != static_cast<std::size_t>(candidates) || o.seed != seed) {
    const std::vector<GLuint> ids = hashOrder(static_cast<std::size_t>(candidates), seed, layer);
    o.buffer.setData(GL_ELEMENT_ARRAY_BUFFER, ids.data(), ids.size() * sizeof(GLuint));
    o.count = static_cast<std::size_t>(candidates);
    o.seed = seed;
  }
  return o.buffer;
}

const Palette& StrokePass::palette(const PaletteSettings& settings) {
  if (!settings.active()) return palette_;
  const std::string key = std::to_string(settings.colors) + "|" + settings.image;
  if (key != paletteKey_) {
    palette_ = resolvePalette(settings);
    paletteKey_ = key;
  }
  return palette_;
}

gl::Texture2D& StrokePass::brush(const std::string& name) {
  if (brush_.id() == 0 || brushName_ != name) {
    // One atlas holds the built-in brushes and, when asked for, the user's;
    // a stroke's quad maps the painted part of its brush's cell, so that a
    // stroke's width and length are those of its paint, whatever margin the
    // brush image leaves.
    std::vector<std::string> names = builtinBrushNames();
    auto at = std::find(names.begin(), names.end(), name);
    if (at == names.end()) {
      names.push_back(name);
      at = names.end() - 1;
    }
    const std::size_t index = static_cast<std::size_t>(at - names.begin());
    const BrushAtlas atlas = makeBrushAtlas(names, 128);
    // Mipmapped down to 8-pixel cells: strokes are drawn 5 to 20 times
    // smaller than a cell, where the base level alone shimmers from frame to
    // frame. Each layer samples the level of its strokes' size (execute).
    brush_ = gl::Texture2D::fromGray8(
        atlas.image.isContinuous() ? atlas.image : atlas.image.clone(), kBrushMipLevels);
    brushName_ = name;
    const int cell = atlas.cellSize;
    const cv::Mat alpha = atlas.image(cv::Rect(static_cast<int>(index) * cell, 0, cell, cell));
    const cv::Rect box = cv::boundingRect(alpha > 24);
    const cv::Rect painted = box.area() > 0 ? box : cv::Rect(0, 0, cell, cell);
    const float width = static_cast<float>(atlas.image.cols);
    const float height = static_cast<float>(atlas.image.rows);
    const float x0 = static_cast<float>(static_cast<int>(index) * cell + painted.x);
    brushRect_ = glm::vec4(x0 / width, static_cast<float>(painted.y) / height,
                           (x0 + static_cast<float>(painted.width)) / width,
                           static_cast<float>(painted.y + painted.height) / height);
    brushTexels_ = glm::vec2(painted.width, painted.height);
  }
  return brush_;
}

namespace {

// The canvas: its colour, or pass one's image underneath. Strokes blend
// in linear light: the canvas is sRGB, written with sRGB writes on (the
// clear included, so the canvas colour is decoded first). Transparent,
// it starts at 0: Blend::Over accumulates alpha (src + dst (1 - src)), so
// the canvas holds premultiplied colour and the strokes' coverage.
void beginCanvas(const ScreenTargets& screen, gl::Framebuffer& canvas, const StrokeFrame& frame,
                 const PainterlySettings& settings) {
  gl::PipelineState paint;
  paint.depthWrite = false;
  paint.blend = gl::Blend::Over;
  paint.srgbWrites = true;
  if (settings.overPassOne) {
    gl::blitColor(screen.surface, canvas);  // both sRGB: the encoded values copied
    canvas.bind();
    gl::apply(paint);
  } else {
    canvas.bind();
    gl::apply(paint);
    gl::clearColor(
        0, frame.transparent ? glm::vec4(0.0f) : glm::vec4(srgbToLinear(settings.canvas), 1.0f));
  }
}

void bindInputs(const gl::Program& p, const ResolvedBuffer& resolved, const ScreenTargets& screen,
                const gl::Texture2D& brush) {
  const struct {
    const char* name;
    const gl::Texture2D& texture;
  } textures[] = {{"uPosition", resolved[ResolvedTarget::Position]},
                  {"uNormal", resolved[ResolvedTarget::Normal]},
                  {"uE1", resolved[ResolvedTarget::E1]},
                  {"uEigen", resolved[ResolvedTarget::Eigen]},
                  {"uColorImage", screen[ScreenTarget::Color]},
                  {"uSurfaceDepth", screen[ScreenTarget::Depth]},
                  {"uBrush", brush}};
  for (int i = 0; i < 7; ++i) {
    gl::bindTexture(static_cast<unsigned>(i), textures[i].texture);
    p.set(textures[i].name, i);
  }
}

// The uniforms every layer shares; returns the whole image's buffer size.
glm::ivec2 setFrameUniforms(const gl::Program& p, const ResolvedBuffer& resolved,
                            glm::vec2 canvasSize, const StrokeFrame& frame,
                            const PainterlySettings& settings, bool cloudHasColor, bool pixels) {
  const glm::ivec2 bufferSize(resolved.targets.width(), resolved.targets.height());
  const glm::ivec2 frameBuffer = frame.frameBufferSize.x > 0 ? frame.frameBufferSize : bufferSize;
  p.set("uView", frame.view);
  p.set("uProjection", frame.projection);
  p.set("uBufferProjection", frame.bufferProjection);
  p.set("uBufferSize", bufferSize);
  p.set("uBufferOrigin", frame.bufferOrigin);
  p.set("uFrameBufferSize", frameBuffer);
  p.set("uScreenSize", canvasSize);
  const float tolerance = settings.depthTolerance * frame.gamma;
  p.set("uDepthTolerance", tolerance);
  p.set("uSeed", static_cast<unsigned>(settings.seed));
  p.set("uAspect", settings.aspect);
  p.set("uAnisotropic", settings.anisotropic ? 1 : 0);
  p.set("uSizeJitter", settings.sizeJitter);
  p.set("uAngleJitter", glm::radians(settings.angleJitter));
  p.set("uHsvJitter",
        glm::vec3(settings.hueJitter, settings.saturationJitter, settings.valueJitter));
  p.set("uOpacity", settings.opacity);
  p.set("uFadeBand", settings.fade);
  if (!pixels) {
    p.set("uHasColor", cloudHasColor ? 1 : 0);
    p.set("uReferenceDepth", frame.referenceDepth);
    p.set("uMaxGrowth", kMaxNearStrokeGrowth);
    p.set("uMaterial", frame.materialColor);
    p.set("uLighting", frame.lighting);
    p.set("uLight", frame.light);
  }
  return frameBuffer;
}

// The palette's uniforms (palette.glsl); a size of 0 leaves the strokes'
// colours as they are.
void setPaletteUniforms(const gl::Program& p, const Palette& palette,
                        const PaletteSettings& settings) {
  const int size = static_cast<int>(palette.colors.size());
  p.set("uPaletteSize", settings.active() ? size : 0);
  if (!settings.active() || size == 0) return;
  std::vector<glm::vec3> linear;
  for (const glm::vec3& c : palette.colors) linear.push_back(srgbToLinear(c));
  p.set("uPalette", linear.data(), size);
  p.set("uPaletteLab", palette.lab.data(), size);
  p.set("uPaletteStrength", settings.strength);
  p.set("uPaletteKeepValue", settings.keepValue ? 1 : 0);
}

// A layer's stroke width in world units (or per unit depth, for pixels)
// into uWidth; returns it in output pixels at the cloud's centre, which
// sets the spacing. `sizePx`: the coarse layer's width for sizes in pixels.
float setLayerWidth(const gl::Program& p, const StrokeFrame& frame,
                    const PainterlySettings& settings, int layer, float sizePx, float pixelPerDepth,
                    bool pixels) {
  const float scale = std::ldexp(1.0f, -layer);  // each finer layer halves the size
  switch (settings.sizeUnit) {
    case SizeUnit::Pixels:
      // Pixel strokes keep their screen size; anchored strokes keep the
      // world size that size has at the cloud's distance, so that they
      // stay fixed to the surface as the camera moves.
      if (pixels) {
        p.set("uWidth", sizePx * scale * pixelPerDepth);
        p.set("uWidthPerDepth", 1);
      } else {
        p.set("uWidth", sizePx * scale * pixelPerDepth * frame.referenceDepth);
        p.set("uWidthPerDepth", 0);
      }
      return sizePx * scale;
    case SizeUnit::Samples:
    case SizeUnit::World:
    case SizeUnit::FirstFrame: break;  // world units by here: the renderer resolves it
  }
  const float world =
      settings.strokeSize * scale *
      (settings.sizeUnit == SizeUnit::Samples ? static_cast<float>(frame.samplingInterval) : 1.0f);
  p.set("uWidth", world);
  p.set("uWidthPerDepth", 0);
  return world / (pixelPerDepth * std::max(frame.referenceDepth, 1e-12f));
}

}  // namespace

int StrokePass::execute(const GpuPointCloud& cloud, std::size_t pointCount,
                        const ResolvedBuffer& resolved, const ScreenTargets& screen,
                        gl::Framebuffer& canvas, const StrokeFrame& frame,
                        const PainterlySettings& settings, const AnchorFramesNeeded& framesNeeded) {
  gl::Texture2D& brushTexture = brush(settings.brush);
  const int height = canvas.height();
  // Width of an output pixel in eye space at unit depth: sizes in pixels
  // mean output pixels, whatever the supersampling (the canvas is
  // pixelScale x the output's height).
  const float outputHeight = static_cast<float>(height) / static_cast<float>(frame.pixelScale);
  const float pixelPerDepth = 2.0f / (frame.projection[1][1] * outputHeight);
  // Sizes in pixels grow where the image outgrows the points (a print of
  // a cloud sized for the screen), up to a share of the image, beyond which
  // pass one's image is painted under them: strokeSizePx() is the coarse
  // layer's width, the style's, the coverable one or the cap. The style's
  // underpaint paints it there too, at its own opacity.
  CoarseWidth coarse{settings.strokeSize, 0.0f};
  if (settings.sizeUnit == SizeUnit::Pixels)
    coarse = cappedCoarseWidth(pixelStrokeWidth(settings, frame.lowDensity, frame.bufferRatio,
                                                pixelPerDepth, frame.referenceDepth),
                               settings.strokeSize, frame.imageSide);
  const float sizePx = coarse.widthPx;
  beginCanvas(screen, canvas, frame, settings);
  const float underpaint = std::max(settings.underpaint, coarse.underpaint);
  if (underpaint > 0.0f && !settings.overPassOne) drawUnderpaint(screen, underpaint);
  const bool pixels = settings.placement == StrokePlacement::Pixels;
  const gl::Program& p = pixels ? pixels_ : anchored_.get(frame.normalColor ? 1u : 0u);
  p.use();
  bindInputs(p, resolved, screen, brushTexture);
  p.set("uBrushRect", brushRect_);
  setPaletteUniforms(p, palette(settings.palette), settings.palette);
  const glm::ivec2 frameBuffer = setFrameUniforms(p, resolved, glm::vec2(canvas.width(), height),
                                                  frame, settings, cloud.hasColor(), pixels);
  int submitted = 0;
  for (int layer = 0; layer < settings.layers; ++layer) {
    const float widthPx = setLayerWidth(p, frame, settings, layer, sizePx, pixelPerDepth, pixels);
    if (layer == 0) strokeSizePx_ = widthPx;
    const float spacingPx = std::max(settings.spacing * widthPx, 0.5f);
    brushTexture.sampleOnlyLevel(
        brushLevel(widthPx * static_cast<float>(frame.pixelScale), settings.aspect, brushTexels_));
    p.set("uLayer", static_cast<unsigned>(layer));
    p.set("uDetailThreshold", layer == 0 ? -1.0f : settings.detailThreshold);
    // The spacing is strokes.vert's: world units at the cloud's distance,
    // whatever a point's depth.
    const float spacing = spacingPx * pixelPerDepth * frame.referenceDepth;
    if (!pixels) p.set("uSpacing", spacing);
    submitted += pixels ? drawGridLayer(frameBuffer, spacingPx, frame, settings, layer)
                        : drawAnchorLayer(p, cloud, pointCount, static_cast<double>(spacing), frame,
                                          settings, layer, framesNeeded);
    PBPR_GL_CHECK("the stroke pass");
  }
  gl::unbindVertexArray();
  gl::apply(gl::PipelineState{});
  return submitted;
}

void StrokePass::drawUnderpaint(const ScreenTargets& screen, float opacity) {
  underpaint_.use();
  gl::bindTexture(0, screen[ScreenTarget::Color]);
  gl::bindTexture(1, screen[ScreenTarget::Depth]);
  underpaint_.set("uColorImage", 0);
  underpaint_.set("uSurfaceDepth", 1);
  underpaint_.set("uUnderpaint", opacity);
  gl::bind(empty_);
  gl::drawArrays(GL_TRIANGLES, 0, 3);
}

int StrokePass::drawGridLayer(glm::ivec2 frameBuffer, float spacingPx, const StrokeFrame& frame,
                              const PainterlySettings& settings, int layer) {
  const int step = std::max(1, static_cast<int>(std::lround(spacingPx / frame.bufferRatio)));
  const int cols = (frameBuffer.x + step - 1) / step;  // the whole image's grid
  const int rows = (frameBuffer.y + step - 1) / step;
  pixels_.set("uGridStep", step);
  gl::bind(empty_);
  gl::bindElementBuffer(gridOrder(cols * rows, settings.seed, static_cast<std::uint32_t>(layer)));
  gl::drawElements(GL_POINTS, cols * rows);
  return cols * rows;
}

int StrokePass::drawAnchorLayer(const gl::Program& p, const GpuPointCloud& cloud,
                                std::size_t pointCount, double spacing, const StrokeFrame& frame,
                                const PainterlySettings& settings, int layer,
                                const AnchorFramesNeeded& framesNeeded) {
  // Only a prefix of the hash order can pass the density test: the points
  // whose hash is below the largest keep probability any point asks for,
  // at a low quantile of the density (1.5: headroom; the range widened for
  // the strokes that fade, strokes.vert).
  // Strokes near the eye shrink and are kept more densely (strokes.vert).
  const double boost = nearStrokeBoost(frame);
  const double keepMax = std::min(
      1.0, 1.5 * boost / (1.0 - 0.5 * settings.fade) /
               (spacing * spacing * std::max(static_cast<double>(frame.lowDensity), 1e-30)));
  const auto count = static_cast<GLsizei>(
      std::min<double>(static_cast<double>(pointCount),
                       std::ceil(keepMax * static_cast<double>(pointCount)) + 64.0));
  const auto l = static_cast<std::uint32_t>(layer);
  const gl::Buffer& order = anchorOrder(pointCount, settings.seed, l);
  if (!framesNeeded) {
    cloud.bind();
    gl::bindElementBuffer(order);
    gl::drawElements(GL_POINTS, count);
    return count;
  }
  // Of the prefix, only the anchors that can pass the density test: where
  // the cloud is denser than its low quantile most of the prefix fails it
  // (the bunny: 4 in 5), and each candidate costs its vertex and geometry
  // stages.
  const std::vector<GLuint>& ids = anchorOrders_[l].ids;
  const std::vector<float>& densities = framesNeeded(ids, static_cast<std::size_t>(count));
  p.use();  // the hook may upload; the program and its state stay ours
  const std::vector<GLuint> kept =
      strokeCandidates(ids, static_cast<std::size_t>(count), densities, spacing, settings.fade,
                       settings.seed, l, boost);
  gl::Buffer& buffer = candidates_[l];
  buffer.setData(GL_ELEMENT_ARRAY_BUFFER, kept.data(), kept.size() * sizeof(GLuint));
  cloud.bind();
  gl::bindElementBuffer(buffer);
  gl::drawElements(GL_POINTS, static_cast<GLsizei>(kept.size()));
  return static_cast<int>(kept.size());
}

}  // namespace pbpr
