#pragma once
// The parameters pass one derives per frame from the cloud, the camera and
// the settings: the buffer ratio s and the buffer's size, what the level of
// detail selects, and the spacing (so gamma) of the points it selected.
// Pure CPU code: tested without a context.

#include <pbpr/camera.h>
#include <pbpr/eibpr.h>
#include <pbpr/point_cloud.h>

#include <cstdint>

#include "lod/point_lod.h"

namespace pbpr {

struct PassOneParams {
  float ratio = 1.0f;  ///< s
  int bufferWidth = 2;
  int bufferHeight = 2;
  std::uint64_t budget = 0;  ///< points a frame may draw (0: no limit)
  LodView lodView;           ///< what selectPoints() needs
  float referenceDepth = 1.0f;  ///< distance from the eye to the cloud's centre
};

/// s, the buffer and the LOD view. `camera` has its clip planes set.
/// `points` is the cloud's size: a cloud with more points than the
/// automatic s's buffer can use (lodPointsPerPixel a pixel) is drawn with an
/// automatic s of at least kDenseMinRatio (its density is chosen by the LOD,
/// so the buffer need not follow the sampling interval down). The automatic
/// budget is lodPointsPerPixel x the buffer's pixels.
PassOneParams derivePassOneParams(const EibprSettings& settings, const Camera& camera,
                                  const BoundingSphere& sphere, double samplingInterval,
                                  std::size_t points);

inline constexpr float kDenseMinRatio = 2.0f;

/// The spacing that gamma and the splats refer to: the cloud's sampling
/// interval, or, where the LOD thinned the cloud, the spacing of
/// pointsPerPixel points in a buffer pixel at the cloud's distance.
double selectedSpacing(const PassOneParams& params, const PointSelection& selection,
                       double samplingInterval);

}  // namespace pbpr
