#pragma once
// Pass two of the paper: painterly strokes. Each stroke is an oriented,
// textured billboard in 3D: its centre on pass one's surface, its plane
// spanned by the principal direction e1 and n x e1, its colour taken from
// pass one there, its alpha from a brush. Strokes are hidden where pass
// one's surface is nearer, drawn in a deterministic order and alpha-blended
// over a canvas (or over pass one's image). A frame depends only on the
// input, the camera, the settings and the seed.

#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <string_view>

namespace pbpr {

struct Camera;

enum class StrokePlacement {
  Anchored,  ///< a seeded subset of the points, stable ids: strokes stay on the surface as the
             ///< camera moves
  Pixels,    ///< the paper: one stroke per buffer pixel (or spacing cell), in screen space
};
enum class SizeUnit {
  Pixels,   ///< on screen, at the stroke's distance: size in pixels
  Samples,  ///< multiples of the cloud's sampling interval
  World,    ///< world units
  /// The world size that `strokeSize` pixels have at the first frame's
  /// target distance, then fixed in the world (strokes grow as the camera
  /// approaches): the program that knows the sequence's first camera
  /// resolves it (PainterlySettings::resolvedForFirstFrame); a frame drawn
  /// with it unresolved takes its own camera, as a still does.
  FirstFrame,
};

/// Where the canvas grain lies (PostSettings::grainSpace).
enum class GrainSpace {
  /// Surface for a frame of a sequence (a camera path, a turntable, the
  /// viewer following a path), Screen for a still: the program that knows
  /// which it draws resolves it (PostSettings::resolvedForSequence); a frame
  /// drawn with Auto unresolved takes Screen.
  Auto,
  Screen,   ///< fixed to the image: the same weave on every frame
  Dynamic,  ///< a canvas that follows the camera's turns, sideways moves and zoom (post.h)
  Surface,  ///< on pass one's surface, its octaves chosen by depth; dynamic on the background
};

std::string_view toString(StrokePlacement p);
std::string_view toString(SizeUnit u);
StrokePlacement parseStrokePlacement(std::string_view s);  ///< throws UsageError
std::string_view toString(GrainSpace g);
GrainSpace parseGrainSpace(std::string_view s);  ///< throws UsageError
SizeUnit parseSizeUnit(std::string_view s);      ///< throws UsageError

/// Post-processing of the painted image (OpenCV), each step switchable.
struct PostSettings {
  bool canvasGrain = true;                   ///< procedural canvas/paper texture
  float grainStrength = 0.06f;               ///< 0..1
  float grainScale = 1.0f;                   ///< weave size in multiples of 4 pixels
  GrainSpace grainSpace = GrainSpace::Auto;  ///< where the grain lies as the camera moves
  bool edgeDarkening = true;                 ///< darken depth and normal discontinuities
  float edgeStrength = 0.45f;                ///< 0..1
  int quantizeLevels = 0;                    ///< colour levels per channel; 0: off
  float saturation = 1.08f;                  ///< 1: unchanged

  void validate() const;  ///< throws UsageError

  /// These settings for a frame of a sequence: grain space Auto becomes
  /// Surface (the grain that follows the moving camera best,
  /// docs/painterly.md); any other grain space is kept.
  PostSettings resolvedForSequence() const;
  /// These settings for a still: grain space Auto becomes Screen; any other
  /// grain space is kept.
  PostSettings resolvedForStill() const;
};

/// A palette taken from an exemplar image (a painting): its K main colours
/// (k-means in CIELAB, pbpr/palette.h), toward which each stroke's colour is
/// pulled, in linear light, by `strength`.
struct PaletteSettings {
  std::string image;      ///< a built-in exemplar (builtinPaletteNames()) or an image file
  int colors = 8;         ///< K, the palette's colours: 1..32
  float strength = 0.0f;  ///< 0: off, the strokes' own colours; 1: only palette colours
  /// Keep the stroke's lightness (the scan's value structure): the palette
  /// colour is scaled in linear light to the stroke's luminance before the
  /// pull; false: the palette colour as it is.
  bool keepValue = true;

  void validate() const;  ///< throws UsageError
  bool active() const { return strength > 0.0f; }
};

struct PainterlySettings {
  StrokePlacement placement = StrokePlacement::Anchored;
  int layers = 2;            ///< 1 to 3, coarse to fine; each finer layer halves the size
  float strokeSize = 14.0f;  ///< width of the coarse layer's strokes, in `sizeUnit`
  SizeUnit sizeUnit = SizeUnit::Pixels;
  float aspect = 2.2f;  ///< length / width, along e1
  bool anisotropic =
      false;              ///< stretch the length by the eigenvalue ratio (the paper's future work)
  float spacing = 0.55f;  ///< stroke spacing on screen, as a fraction of the stroke width
  float opacity = 0.9f;   ///< 0..1
  float sizeJitter = 0.25f;        ///< relative, 0..1
  float angleJitter = 12.0f;       ///< degrees
  float hueJitter = 0.015f;        ///< fraction of the hue circle
  float saturationJitter = 0.06f;  ///< relative
  float valueJitter = 0.06f;       ///< relative
  float detailThreshold = 0.12f;   ///< finer layers go where pass one's detail is above this (0..1)
  std::string brush = "flat";      ///< a built-in brush (round, flat, dry) or a PNG file
  bool overPassOne = false;        ///< paint over pass one's image instead of the canvas
  /// Opacity of pass one's image painted over the canvas under the strokes,
  /// on pass one's surface only: where the strokes leave a gap (their random
  /// spacing, pass one's outline beyond the outermost strokes) the surface
  /// shows instead of the canvas. 0: the canvas between the strokes. 0..1.
  float underpaint = 1.0f;
  glm::vec3 canvas{0.95f, 0.93f, 0.87f};  ///< sRGB-encoded 0..1 (strokes blend in linear light)
  float depthTolerance =
      3.0f;  ///< a stroke is hidden where pass one is nearer by more than this x gamma
  /// Strokes that come and go as the view changes fade over this share of
  /// each test's range (density margin, depth tolerance, facing, detail)
  /// instead of popping; 0: they pop, as in the paper. 0..1.
  float fade = 0.5f;
  std::uint32_t seed = 1;
  PaletteSettings palette;
  PostSettings post;

  void validate() const;  ///< throws UsageError

  /// These settings with a size unit FirstFrame turned into World: the
  /// width `strokeSize` pixels have at `first`'s target distance d in an
  /// image `outputHeight` pixels high (strokeSize * 2 d tan(fov / 2) /
  /// outputHeight). `first` is the sequence's frame 0 (of the whole run, not
  /// of a shard or range), or a still's own camera. Any other unit is kept.
  PainterlySettings resolvedForFirstFrame(const Camera& first, int outputHeight) const;
};

}  // namespace pbpr
