// Smooth 2D value noise (noise.h).
#include "painterly/noise.h"

#include <opencv2/imgproc.hpp>

namespace pbpr::detail {

cv::Mat smoothNoise(cv::Size size, int cols, int rows, SplitMix64& rng) {
  cv::Mat grid(rows, cols, CV_32F);
  for (int y = 0; y < rows; ++y) {
    float* p = grid.ptr<float>(y);
    for (int x = 0; x < cols; ++x) p[x] = rng.uniform();
  }
  cv::Mat out;
  cv::resize(grid, out, size, 0, 0, cv::INTER_CUBIC);
  return out;
}

}  // namespace pbpr::detail
