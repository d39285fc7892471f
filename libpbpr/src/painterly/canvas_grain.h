#pragma once
// The canvas grain of the dynamic and surface grain spaces
// (PostSettings::grainSpace): the screen canvas's weave, unevenness and
// paper noise as a procedural function of continuous canvas coordinates,
// laid on the image as the frame's camera (and, on the surface, pass one's
// depth) place it. Every value is a function of the frame's own camera,
// settings and seed, never of another frame.

#include <pbpr/post.h>

#include <cstdint>
#include <opencv2/core.hpp>

namespace pbpr::detail {

/// The grain (CV_32FC1, about mean 0 and largest |value| 1, as the screen
/// canvas's) of an image `size` large seen through `view`: in the dynamic
/// space everywhere; in the surface space on the pixels where `depth`
/// (CV_32FC1 linear eye depth, 0 background) is above 0, with `normal`
/// (CV_32FC3 eye-space, may be empty: then facing the camera), and dynamic
/// on the background. `window` is where the image lies in the whole image
/// (a tile's part; the whole image: {0, 0, size}).
cv::Mat movingGrain(cv::Size size, const cv::Rect& window, cv::Size whole, std::uint32_t seed,
                    float scale, GrainSpace space, const CanvasView& view, const cv::Mat& depth,
                    const cv::Mat& normal);

}  // namespace pbpr::detail
