#pragma once
// Colour by attribute inside the library (pbpr/coloring.h is the public
// side): the scalar range a colour map spans, taken once from the whole
// cloud and applied to any subset of it (the strokes' anchors), the key
// that says when the colours must be made again, and what the renderer's
// GPU copies show of the cloud's attributes (ShownAttributes).

#include <pbpr/coloring.h>
#include <pbpr/eibpr.h>

namespace pbpr {

/// Intensity and Elevation go through a colour map; the others do not.
inline bool isScalarMode(ColorMode m) {
  return m == ColorMode::Intensity || m == ColorMode::Elevation;
}

/// The values a colour map spans: lo maps to its first entry, hi to its
/// last. Elevation in the cloud's local frame (positions, not world).
struct ScalarRange {
  double lo = 0.0;
  double hi = 1.0;
};

/// The range of a resolved scalar mode for `cloud`: its percentiles
/// (ColorSettings::percentiles; from an even subsample of about a million
/// values when the cloud is larger), or the absolute ColorSettings::values.
ScalarRange scalarRange(const PointCloud& cloud, ColorMode resolved, const ColorSettings& settings);

/// The colours of `cloud` for a resolved mode, scalar ones over `range`
/// (the whole cloud's, when `cloud` is a subset of it in the same local
/// frame); a point whose intensity is NaN has none and gets `missing` (the
/// material colour). Empty for Material and Normal.
std::vector<glm::u8vec3> attributeColors(const PointCloud& cloud, ColorMode resolved,
                                         const ColorSettings& settings, const ScalarRange& range,
                                         glm::u8vec3 missing);

/// A settings' colour (sRGB-encoded, 0..1) as the points' RGB8.
glm::u8vec3 rgb8(const glm::vec3& color);

/// What the colours depend on: equal keys, equal colours.
struct ColorKey {
  ColorMode mode = ColorMode::Rgb;  ///< resolved
  Colormap colormap = Colormap::Turbo;
  glm::vec2 percentiles{0.0f};
  glm::vec2 values{0.0f};
  ElevationAxis axis = ElevationAxis::Z;
  glm::u8vec3 missing{0};  ///< Intensity: the colour of a NaN intensity
  bool operator==(const ColorKey& o) const {
    return mode == o.mode && colormap == o.colormap && percentiles == o.percentiles &&
           values == o.values && axis == o.axis && missing == o.missing;
  }
  bool operator!=(const ColorKey& o) const { return !(*this == o); }
};

/// The key of a resolved mode under `settings` (the map's settings, and
/// the material colour a NaN intensity takes, only where the mode uses
/// them).
ColorKey colorKey(ColorMode resolved, const ColorSettings& settings, const glm::vec3& material);

class GpuPointCloud;
class StrokeAnchors;

/// What a renderer's GPU copies (the points, the strokes' anchors) show of
/// its cloud's attributes: the colours, made on the CPU once per cloud and
/// colour setting, so that both passes, the level of detail and both point
/// paths see ordinary point colours; and the file's normals, uploaded when
/// a frame first asks for them (NormalMode::File).
class ShownAttributes {
 public:
  /// After a new cloud: its own colours (or none), no normals uploaded.
  void reset(const PointCloud& host);
  /// What `settings` ask for (colour, normals) on `cloud` and `anchors`,
  /// the copies of `host`. Throws Error naming a cloud that lacks the
  /// colour's attribute or, for NormalMode::File, normals.
  void show(const EibprSettings& settings, const PointCloud& host, GpuPointCloud& cloud,
            StrokeAnchors& anchors);
  /// The colours alone (the points preview); `material` for the points
  /// whose attribute is missing (a NaN intensity).
  void showColors(const ColorSettings& settings, const glm::vec3& material, const PointCloud& host,
                  GpuPointCloud& cloud, StrokeAnchors& anchors);
  /// Whether the colour is the surface normal, chosen per pixel by pass one
  /// and the strokes (ColorMode::Normal): the points then carry none.
  bool normalColor() const { return key_.mode == ColorMode::Normal; }

 private:
  ColorKey key_;
};

}  // namespace pbpr
