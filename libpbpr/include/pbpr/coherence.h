#pragma once
// Temporal coherence of an animation: the warping error between two
// consecutive frames, frame t reprojected into frame t+1 through pass one's
// depth and the two known cameras (exact flow, no optical-flow estimate).

#include <pbpr/camera.h>

#include <opencv2/core.hpp>

namespace pbpr {

struct WarpingError {
  double meanAbsDiff = 0.0;  ///< mean absolute colour difference (0..255 per channel, averaged)
  std::size_t pixels = 0;    ///< pixels compared (visible in both frames, not occluded)
  /// Share of the compared pixels whose colour jumped by more than
  /// kWarpingJump levels (mean over the channels): strokes that pop in or
  /// out rather than fade.
  double jumpFraction = 0.0;
};

/// What counts as a jump in WarpingError::jumpFraction (0..255 levels).
inline constexpr double kWarpingJump = 64.0;

/// For each pixel of frame t+1 on the surface (depthNext > 0): its world
/// point (from depthNext and cameraNext), projected into frame t; compared
/// with frame t's colour there when that point is visible in frame t (its
/// depth in frame t agrees with depthPrev within `depthTolerance` world
/// units). Colours CV_8UC3, depths CV_32FC1 linear eye depth (0:
/// background), all the same size; cameras with their clip planes set.
WarpingError warpingError(const cv::Mat& colorPrev, const cv::Mat& depthPrev, const Camera& cameraPrev,
                          const cv::Mat& colorNext, const cv::Mat& depthNext, const Camera& cameraNext,
                          float depthTolerance);

}  // namespace pbpr
