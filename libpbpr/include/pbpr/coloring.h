#pragma once
// Colour by attribute: which colour a cloud's points are drawn with. The
// file's RGB, or a colour made from a per-point attribute (intensity,
// elevation, LiDAR class, scan) or from the surface normal; the scalar
// attributes through an OpenCV colour map over a robust range. Both passes
// paint with it (the renderer computes the points' RGB8 once per cloud and
// setting; `Normal` is chosen per pixel in pass one's shader).

#include <pbpr/point_cloud.h>

#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#include <string_view>
#include <vector>

namespace pbpr {

/// Auto: Rgb when the cloud has colour, else Intensity when it has
/// intensity, else Material. Elevation, Scan, Normal and Material work on
/// any cloud; Rgb, Intensity and Classification need the attribute.
enum class ColorMode { Auto, Rgb, Intensity, Elevation, Classification, Scan, Normal, Material };

/// OpenCV's colour maps (cv::ColormapTypes) and a plain grey ramp.
enum class Colormap {
  Turbo,
  Viridis,
  Inferno,
  Magma,
  Plasma,
  Cividis,
  Parula,
  Jet,
  Hot,
  Bone,
  Autumn,
  Winter,
  Rainbow,
  Ocean,
  Summer,
  Spring,
  Cool,
  Hsv,
  Pink,
  Twilight,
  TwilightShifted,
  DeepGreen,
  Grey
};

/// The world axis `ColorMode::Elevation` follows.
enum class ElevationAxis { X, Y, Z };

std::string_view toString(ColorMode m);
std::string_view toString(Colormap m);
std::string_view toString(ElevationAxis a);
/// Parsers; each throws UsageError naming the valid choices. Colormap takes
/// "gray" for "grey".
ColorMode parseColorMode(std::string_view s);
Colormap parseColormap(std::string_view s);
ElevationAxis parseElevationAxis(std::string_view s);

/// The style's `eibpr.color`, `eibpr.colormap`, `eibpr.color_range`,
/// `eibpr.color_values` and `eibpr.elevation_axis` (docs/styles.md).
struct ColorSettings {
  ColorMode mode = ColorMode::Auto;
  Colormap colormap = Colormap::Turbo;  ///< for Intensity and Elevation
  /// The scalar range the map spans, as percentiles of the cloud's values
  /// (robust: a few outliers do not wash the rest out).
  glm::vec2 percentiles{2.0f, 98.0f};
  /// An absolute range instead (intensity as the file stores it, elevation
  /// in world units along the axis) when min < max; [0, 0]: the percentiles.
  glm::vec2 values{0.0f, 0.0f};
  /// Z: the up of LAS, geo-referenced and most scanner data; Y for clouds
  /// drawn y up (the Stanford scans, builtin:scene).
  ElevationAxis elevationAxis = ElevationAxis::Z;

  /// Throws UsageError: percentiles outside 0 <= low < high <= 100, values
  /// not finite or with min > max.
  void validate() const;
};

/// What `mode` means for this cloud: Auto resolved. Throws pbpr::Error
/// (exit 1) naming the cloud and the attribute it lacks, and what it has,
/// e.g. "x.ply has no intensity (it has: rgb, scan; ...)".
ColorMode resolveColorMode(const PointCloud& cloud, ColorMode mode);

/// The colours the renderer gives the points under `settings` (RGB8,
/// sRGB-encoded, one per point), the cloud's own for Rgb; empty for Material
/// and Normal (the material colour, or the normal chosen per pixel). A NaN
/// intensity is no value: the point is left out of the percentiles and
/// gets the material colour (EibprSettings::materialColor's default here;
/// the renderer's own setting when it draws). Throws as resolveColorMode.
std::vector<glm::u8vec3> attributeColors(const PointCloud& cloud, const ColorSettings& settings);

/// The ASPRS standard classes' colours (LAS 1.4, table 17; docs/input.md):
/// 2 ground brown, 3-5 vegetation light to dark green, 6 building red, 9
/// water blue...; classes without one (19 and up, the reserved and user
/// ones) grey.
glm::u8vec3 classificationColor(std::uint8_t asprsClass);

/// A distinct colour per scan id: hues a golden ratio apart.
glm::u8vec3 scanColor(std::size_t scan);

}  // namespace pbpr
