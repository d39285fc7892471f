#pragma once
// Smooth 2D value noise for the procedural textures of pass two (the
// brushes' mottling and streaks, the canvas grain), from the library's
// seeded generator so that they are the same on every platform.

#include <opencv2/core.hpp>

#include "random.h"

namespace pbpr::detail {

/// CV_32FC1 noise in about 0..1 of `size`: a cols x rows grid of values
/// drawn from `rng` row by row, cubic-interpolated by cv::resize. The grid's
/// shape sets the feature size: few columns and many rows give streaks
/// along x.
cv::Mat smoothNoise(cv::Size size, int cols, int rows, SplitMix64& rng);

}  // namespace pbpr::detail
