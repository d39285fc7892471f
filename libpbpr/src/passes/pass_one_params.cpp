#include "passes/pass_one_params.h"

#include <algorithm>
#include <cmath>

namespace pbpr {

float denseMinRatio(double keptShare) {
  // Geometric between the two shares: as a camera approaches a dense cloud
  // the share the LOD keeps grows smoothly, and so does s (a switch at one
  // share stepped s from 2 to 1 between two frames of a dolly).
  const double t =
      std::clamp((kDenseKeptShare - keptShare) / (kDenseKeptShare - kDenseFullShare), 0.0, 1.0);
  return static_cast<float>(std::pow(static_cast<double>(kDenseMinRatio), t));
}

double budgetPixels(const EibprSettings& settings, const PassOneParams& params) {
  // As the camera approaches, s grows (a buffer pixel spans so many
  // sampling intervals of a nearer surface) and the buffer shrinks, but
  // each of its pixels must still hold a few points on every surface layer
  // it sees (the object's far side, what lies behind it), so the budget
  // keeps following the screen: a close-up's buffer of 52 x 52 on
  // builtin:scene at 384 x 384 would draw 40% of the points the density
  // rule asks for, and holes open where the far surface shows through.
  const double buffer = static_cast<double>(params.bufferWidth) * params.bufferHeight;
  const double screen = static_cast<double>(settings.width) * settings.height /
                        (static_cast<double>(kDenseMinRatio) * kDenseMinRatio);
  return std::max(buffer, screen);
}

PassOneParams derivePassOneParams(const EibprSettings& settings, const Camera& camera,
                                  const BoundingSphere& sphere, double samplingInterval, bool dense,
                                  const SeenPoints* seen, double keptShare) {
  PassOneParams p;
  const bool inside = seen != nullptr && seen->measured;
  const float toCentre = inside ? seen->depth : glm::length(glm::vec3(camera.eye) - sphere.centre);
  const float dist = std::max(toCentre, camera.nearPlane);
  samplingInterval = plannedInterval(samplingInterval, seen);
  p.referenceDepth = dist;
  const float tanHalf = std::tan(glm::radians(camera.fovYDegrees) * 0.5f);
  const float screenPixel = 2.0f * dist * tanHalf / static_cast<float>(settings.height);

  // s: a buffer pixel at the reference depth spans `autoSamples` sampling
  // intervals, which leaves a few points in each (hole-free), unless given;
  // a dense cloud's at least kDenseMinRatio (planPassOne).
  const float t = std::max(0.0f, settings.lodPointsPerPixel);
  float ratio = settings.bufferRatio;
  if (ratio <= 0.0f) {
    ratio =
        static_cast<float>(settings.autoSamples * samplingInterval) / std::max(screenPixel, 1e-30f);
    if (dense) ratio = std::max(ratio, denseMinRatio(keptShare));
  }
  const auto largest =
      static_cast<float>(std::max(1, std::min(settings.width, settings.height) / 2));
  p.ratio = std::clamp(ratio, 1.0f, largest);
  p.tooSparse = settings.bufferRatio <= 0.0f && ratio > largest;
  p.bufferWidth = std::max(2, static_cast<int>(std::lround(settings.width / p.ratio)));
  p.bufferHeight = std::max(2, static_cast<int>(std::lround(settings.height / p.ratio)));
  // The budget: lodPointsPerPixel for every buffer pixel, of the points
  // inside the view volume (every prefix shrinks by the same factor, so
  // the part of the chunks outside it takes its share); never fewer than a
  // buffer at s = kDenseMinRatio would get (budgetPixels).
  const double share = inside ? std::max(seen->shareInView, 1e-6) : 1.0;
  if (settings.pointBudget < 0)
    p.budget = t > 0.0f ? static_cast<std::uint64_t>(t * budgetPixels(settings, p) / share) : 0;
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

PassOnePlan planPassOne(const EibprSettings& settings, const Camera& camera,
                        const BoundingSphere& sphere, double samplingInterval, const PointLod& lod,
                        const SeenPoints* seen) {
  PassOnePlan plan;
  plan.params = derivePassOneParams(settings, camera, sphere, samplingInterval, false, seen);
  plan.selection = selectPoints(lod, plan.params.lodView);
  // Dense: the LOD would leave out more than half the points in view.
  const double kept =
      plan.selection.wanted / std::max(static_cast<double>(plan.selection.inView), 1.0);
  if (settings.bufferRatio <= 0.0f && settings.lodPointsPerPixel > 0.0f &&
      settings.pointBudget != 0 && plan.params.ratio < kDenseMinRatio && kept < kDenseKeptShare) {
    plan.params = derivePassOneParams(settings, camera, sphere, samplingInterval, true, seen, kept);
    plan.selection = selectPoints(lod, plan.params.lodView);
  }
  plan.spacing =
      selectedSpacing(plan.params, plan.selection, plannedInterval(samplingInterval, seen));
  plan.gamma = settings.gamma > 0.0f ? settings.gamma
                                     : static_cast<float>(settings.gammaFactor * plan.spacing);
  return plan;
}

double plannedInterval(double samplingInterval, const SeenPoints* seen) {
  if (seen == nullptr || !seen->measured) return samplingInterval;
  return std::max(samplingInterval, seen->spacing);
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
