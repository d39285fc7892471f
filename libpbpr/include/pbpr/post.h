#pragma once
// Post-processing of the painted image (OpenCV): canvas grain, edge
// darkening from pass one's depth and normal discontinuities, colour
// quantisation and saturation.

#include <pbpr/painterly.h>

#include <opencv2/core.hpp>

namespace pbpr {

/// Applies the steps of `post` that are on, in the order: saturation,
/// quantisation, edge darkening, canvas grain. `color` is CV_8UC3 (BGR),
/// or CV_8UC4 (BGRA, straight alpha: a transparent background), whose
/// colour steps leave alpha alone and whose gains are composited: over any
/// background the result looks like the opaque post over it, the edge
/// darkening beside a silhouette as black at partial alpha, the grain on
/// the paint alone (there is no canvas to grain); `depth` (CV_32FC1 linear eye depth, 0 background)
/// and `normal` (CV_32FC3 eye-space, 0 background) are pass one's AOVs of the same size (they may
/// be empty when edge darkening is off). `seed` keeps the grain fixed for a
/// given run. Returns a new image; never modifies the inputs.
cv::Mat postProcess(const cv::Mat& color, const cv::Mat& depth, const cv::Mat& normal,
                    const PostSettings& post, std::uint32_t seed = 1);

}  // namespace pbpr
