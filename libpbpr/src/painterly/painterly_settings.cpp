// Range checks of the painterly settings. Validation messages name
// each setting by its style key (the JSON key of docs/styles.md, which is
// also what `--set` takes), so one message serves the C++ API, the JSON
// presets and the command line.

#include <pbpr/camera.h>
#include <pbpr/error.h>
#include <pbpr/painterly.h>

#include <cmath>

#include <sstream>
#include <string>
#include <utility>

namespace pbpr {

namespace {

std::string str(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// `key` must be in [lo, hi] (and finite).
void requireRange(const char* key, float v, double lo, double hi) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    throw UsageError(std::string(key) + " must be in [" + str(lo) + ", " + str(hi) + "], got " +
                     str(v));
  }
}

}  // namespace

void PostSettings::validate() const {
  requireRange("painterly.post.grain_strength", grainStrength, 0.0, 1.0);
  if (!std::isfinite(grainScale) || grainScale <= 0.0f || grainScale > 16.0f) {
    throw UsageError("painterly.post.grain_scale must be in (0, 16] (multiples of 4 pixels), got " +
                     str(grainScale));
  }
  requireRange("painterly.post.edge_strength", edgeStrength, 0.0, 1.0);
  if (quantizeLevels != 0 && (quantizeLevels < 2 || quantizeLevels > 256)) {
    throw UsageError("painterly.post.quantize_levels must be 0 (off) or 2..256, got " +
                     std::to_string(quantizeLevels));
  }
  requireRange("painterly.post.saturation", saturation, 0.0, 4.0);
}

void PaletteSettings::validate() const {
  if (colors < 1 || colors > 32) {
    throw UsageError("painterly.palette.colors must be 1..32, got " + std::to_string(colors));
  }
  requireRange("painterly.palette.strength", strength, 0.0, 1.0);
}

PostSettings PostSettings::resolvedForSequence() const {
  PostSettings resolved = *this;
  if (resolved.grainSpace == GrainSpace::Auto) resolved.grainSpace = GrainSpace::Surface;
  return resolved;
}

PostSettings PostSettings::resolvedForStill() const {
  PostSettings resolved = *this;
  if (resolved.grainSpace == GrainSpace::Auto) resolved.grainSpace = GrainSpace::Screen;
  return resolved;
}

PainterlySettings PainterlySettings::resolvedForFirstFrame(const Camera& first,
                                                           int outputHeight) const {
  PainterlySettings resolved = *this;
  if (sizeUnit != SizeUnit::FirstFrame) return resolved;
  if (outputHeight <= 0) {
    throw UsageError("painterly.size_unit first_frame needs an image height above 0, got " +
                     std::to_string(outputHeight));
  }
  const double distance = glm::length(first.target - first.eye);
  const double halfFov = glm::radians(static_cast<double>(first.fovYDegrees)) * 0.5;
  resolved.strokeSize = static_cast<float>(strokeSize * 2.0 * distance * std::tan(halfFov) /
                                           static_cast<double>(outputHeight));
  resolved.sizeUnit = SizeUnit::World;
  return resolved;
}

void PainterlySettings::validate() const {
  if (toString(placement) == "unknown") {
    throw UsageError("painterly.placement must be one of anchored, pixels");
  }
  if (layers < 1 || layers > 3) {
    throw UsageError("painterly.layers must be 1..3, got " + std::to_string(layers));
  }
  if (!std::isfinite(strokeSize) || strokeSize <= 0.0f || strokeSize > 1e6f) {
    throw UsageError("painterly.stroke_size must be > 0 and <= 1e6 (in " +
                     std::string(toString(sizeUnit)) + "), got " + str(strokeSize));
  }
  if (toString(sizeUnit) == "unknown") {
    throw UsageError("painterly.size_unit must be one of pixels, samples, world, first_frame");
  }
  requireRange("painterly.aspect", aspect, 0.2, 20.0);
  requireRange("painterly.spacing", spacing, 0.05, 10.0);
  requireRange("painterly.opacity", opacity, 0.0, 1.0);
  requireRange("painterly.size_jitter", sizeJitter, 0.0, 1.0);
  requireRange("painterly.angle_jitter", angleJitter, 0.0, 180.0);
  requireRange("painterly.hue_jitter", hueJitter, 0.0, 1.0);
  requireRange("painterly.saturation_jitter", saturationJitter, 0.0, 1.0);
  requireRange("painterly.value_jitter", valueJitter, 0.0, 1.0);
  requireRange("painterly.detail_threshold", detailThreshold, 0.0, 1.0);
  requireRange("painterly.fade", fade, 0.0, 1.0);
  requireRange("painterly.underpaint", underpaint, 0.0, 1.0);
  if (brush.empty()) {
    throw UsageError(
        "painterly.brush must not be empty: a built-in brush (round, flat, dry) or a "
        "PNG file");
  }
  for (int c = 0; c < 3; ++c) {
    if (!std::isfinite(canvas[c]) || canvas[c] < 0.0f || canvas[c] > 1.0f) {
      throw UsageError("painterly.canvas components must be in [0, 1], got " + str(canvas[c]));
    }
  }
  if (!std::isfinite(depthTolerance) || depthTolerance <= 0.0f) {
    throw UsageError("painterly.depth_tolerance must be > 0 (multiples of gamma), got " +
                     str(depthTolerance));
  }
  palette.validate();
  post.validate();
}

}  // namespace pbpr
