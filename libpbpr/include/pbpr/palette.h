#pragma once
// A palette taken from an exemplar image (a painting, a photograph): its K
// main colours by k-means in CIELAB, for PaletteSettings (pbpr/painterly.h),
// which pulls the strokes' colours toward them. The same image and K give
// the same palette on every run and machine (a fixed seed).

#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace pbpr {

struct PaletteSettings;

/// The strength the programs' --palette-from (and the viewer's, and
/// Python's palette_from) give a style whose palette is off.
constexpr float kPaletteFromStrength = 0.75f;

/// The built-in exemplars (assets/palettes/, embedded into the library), in
/// the order docs/styles.md lists them.
std::vector<std::string> builtinPaletteNames();

struct Palette {
  std::vector<glm::vec3> colors;  ///< sRGB-encoded 0..1, the largest cluster first
  std::vector<glm::vec3> lab;     ///< the same colours in CIELAB (D65): L 0..100
  std::vector<float> shares;      ///< the share of the exemplar's pixels nearest each
};

/// The `k` main colours (1..32) of the exemplar `image`: a built-in name or
/// an image file (anything OpenCV reads: PNG, JPEG, TIFF, ...; an alpha
/// channel is ignored). Images larger than 192 x 192 are reduced (area
/// average) first. Throws UsageError when k is out of range, pbpr::Error
/// naming the file when it is missing, empty or unreadable, or has fewer
/// pixels than k.
Palette extractPalette(const std::string& image, int k);

/// The palette `settings` ask for, or an empty one when their strength is
/// 0; throws as extractPalette does, and UsageError when the strength is
/// above 0 with no image.
Palette resolvePalette(const PaletteSettings& settings);

/// CIELAB (D65 white) of a linear-light RGB colour, and back; the strokes'
/// shader uses the same formulas (shaders/palette.glsl).
glm::vec3 labFromLinear(const glm::vec3& linearRgb);
glm::vec3 linearFromLab(const glm::vec3& lab);

}  // namespace pbpr
