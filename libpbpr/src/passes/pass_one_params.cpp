#include "passes/pass_one_params.h"

#include <algorithm>
#include <cmath>

namespace pbpr {

PassOneParams derivePassOneParams(const EibprSettings& settings, const Camera& camera,
                                  const BoundingSphere& sphere, double samplingInterval,
                                  std::size_t points) {
  PassOneParams p;
  const float dist = std::max(glm::length(camera.eye - sphere.centre), camera.nearPlane);
  p.referenceDepth = dist;
  const float tanHalf = std::tan(glm::radians(camera.fovYDegrees) * 0.5f);
  const float screenPixel = 2.0f * dist * tanHalf / static_cast<float>(settings.height);

  // s: a buffer pixel at the cloud's centre spans `autoSamples` sampling
  // intervals, which leaves a few points in each (hole-free), unless given.
  // A cloud with more points than such a buffer can use (lodPointsPerPixel
  // a pixel) is thinned by the LOD anyway, so its buffer need not follow
  // its sampling interval below s = kDenseMinRatio.
  const float t = std::max(0.0f, settings.lodPointsPerPixel);
  auto bufferPixels = [&](float r) {
    return (static_cast<double>(settings.width) / r) * (static_cast<double>(settings.height) / r);
  };
  float ratio = settings.bufferRatio;
  if (ratio <= 0.0f) {
    ratio = static_cast<float>(settings.autoSamples * samplingInterval) /
            std::max(screenPixel, 1e-30f);
    const float natural = std::max(ratio, 1.0f);
    if (t > 0.0f && settings.pointBudget != 0 && ratio < kDenseMinRatio &&
        static_cast<double>(points) > t * bufferPixels(natural))
      ratio = kDenseMinRatio;
  }
  p.ratio = std::clamp(
      ratio, 1.0f, static_cast<float>(std::max(1, std::min(settings.width, settings.height) / 2)));
  p.bufferWidth = std::max(2, static_cast<int>(std::lround(settings.width / p.ratio)));
  p.bufferHeight = std::max(2, static_cast<int>(std::lround(settings.height / p.ratio)));
  // The budget: lodPointsPerPixel for every buffer pixel.
  if (settings.pointBudget < 0)
    p.budget = t > 0.0f ? static_cast<std::uint64_t>(
                              t * static_cast<double>(p.bufferWidth) * p.bufferHeight)
                        : 0;
  else
    p.budget = static_cast<std::uint64_t>(settings.pointBudget);

  const float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);
  p.lodView.viewProjection = camera.projection(aspect) * camera.view();
  p.lodView.eye = camera.eye;
  p.lodView.nearPlane = camera.nearPlane;
  p.lodView.footprintPerDistance = 2.0f * tanHalf / static_cast<float>(p.bufferHeight);
  p.lodView.pointsPerPixel = settings.lodPointsPerPixel;
  p.lodView.budget = p.budget;
  return p;
}

double selectedSpacing(const PassOneParams& params, const PointSelection& selection,
                       double samplingInterval) {
  if (!selection.thinned || params.lodView.pointsPerPixel <= 0.0f) return samplingInterval;
  const double footprint =
      static_cast<double>(params.lodView.footprintPerDistance) * params.referenceDepth;
  // A budget below what the density asks for thins further.
  const double perPixel =
      static_cast<double>(params.lodView.pointsPerPixel) * std::max(selection.budgetScale, 1e-6);
  return std::max(samplingInterval, footprint / std::sqrt(perPixel));
}

}  // namespace pbpr
