// Range checks of pass one's settings (EibprSettings::validate) and of the
// plain point preview's (PointsSettings::validate).

#include <pbpr/eibpr.h>
#include <pbpr/error.h>
#include <pbpr/renderer.h>

#include <cmath>
#include <string>

namespace pbpr {

void EibprSettings::validate() const {
  auto finite = [](float v) { return std::isfinite(v); };
  if (width < 1 || height < 1 || width > kMaxImageSize || height > kMaxImageSize) {
    throw UsageError("image size " + std::to_string(width) + " x " + std::to_string(height) +
                     " is outside 1 .. " + std::to_string(kMaxImageSize));
  }
  if (!finite(bufferRatio) || bufferRatio > 1024.0f) {
    throw UsageError("buffer ratio s must be at most 1024 (<= 0: automatic), got " +
                     std::to_string(bufferRatio));
  }
  if (!finite(autoSamples) || autoSamples <= 0.0f || autoSamples > 1000.0f) {
    throw UsageError("auto-s samples per buffer pixel must be in (0, 1000]");
  }
  if (!finite(gamma)) throw UsageError("gamma must be a finite number (<= 0: automatic)");
  if (!finite(gammaFactor) || gammaFactor <= 0.0f || gammaFactor > 1e4f) {
    throw UsageError("gamma factor must be in (0, 10000] sampling intervals, got " +
                     std::to_string(gammaFactor));
  }
  if (neighbourhood < 0 || neighbourhood > 7 || (neighbourhood > 0 && neighbourhood % 2 == 0)) {
    throw UsageError("the PCA neighbourhood k must be 0 (adaptive), 1, 3, 5 or 7, got " +
                     std::to_string(neighbourhood));
  }
  if (!finite(neighbourhoodPoints) || neighbourhoodPoints < 3.0f ||
      neighbourhoodPoints > 10000.0f) {
    throw UsageError("the adaptive neighbourhood's points must be in [3, 10000], got " +
                     std::to_string(neighbourhoodPoints));
  }
  if (!finite(lodPointsPerPixel) || lodPointsPerPixel > 1e6f) {
    throw UsageError("LOD points per pixel must be at most 1000000 (<= 0: every point), got " +
                     std::to_string(lodPointsPerPixel));
  }
  if (pointBudget < -1) {
    throw UsageError(
        "the point budget must be -1 (automatic), 0 (no limit) or a point count, got " +
        std::to_string(pointBudget));
  }
  if (!finite(edgeTau) || edgeTau < 0.0f || edgeTau > 1.0f)
    throw UsageError("edge tau must be in [0, 1]");
  if (!finite(splatScale) || splatScale <= 0.0f || splatScale > 16.0f)
    throw UsageError("splat scale must be in (0, 16]");
  if (!finite(minOpacity) || minOpacity < 0.0f || minOpacity > 1.0f)
    throw UsageError("the minimum opacity must be in [0, 1], got " + std::to_string(minOpacity));
  for (float v : {background.r, background.g, background.b, materialColor.r, materialColor.g,
                  materialColor.b}) {
    if (!finite(v) || v < 0.0f || v > 1.0f) throw UsageError("colours must be in [0, 1]");
  }
  for (float v : {ambient, diffuse, specular}) {
    if (!finite(v) || v < 0.0f || v > 4.0f) throw UsageError("lighting weights must be in [0, 4]");
  }
  if (!finite(shininess) || shininess < 1.0f || shininess > 1024.0f)
    throw UsageError("shininess must be in [1, 1024]");
  if (!finite(keyLight.x) || !finite(keyLight.y) || !finite(keyLight.z) ||
      !(glm::length(keyLight) > 1e-6f)) {
    throw UsageError("the key light needs a direction: three finite numbers, not all 0");
  }
  if (ssaa != 1 && ssaa != 2 && ssaa != 4) {
    throw UsageError("ssaa (supersampling) must be 1, 2 or 4, got " + std::to_string(ssaa));
  }
  color.validate();
}

void PointsSettings::validate() const {
  if (width < 1 || height < 1 || width > kMaxImageSize || height > kMaxImageSize) {
    throw UsageError("image size " + std::to_string(width) + " x " + std::to_string(height) +
                     " is outside 1 .. " + std::to_string(kMaxImageSize));
  }
  if (!(pointSizePixels > 0.0f && pointSizePixels <= 256.0f)) {
    throw UsageError("point size must be in (0, 256] pixels, got " +
                     std::to_string(pointSizePixels));
  }
  color.validate();
}

}  // namespace pbpr
