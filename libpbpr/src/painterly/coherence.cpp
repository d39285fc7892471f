// The warping error of an animation (temporal coherence): frame t warped
// into frame t+1 through pass one's depth and the two known cameras. The
// flow is exact (no optical-flow estimate), so what remains is what the
// renderer changed on the surface between the frames: strokes that swim
// ("shower door") score high, strokes fixed to the surface score low.

#include <pbpr/coherence.h>
#include <pbpr/error.h>

#include <cmath>
#include <glm/glm.hpp>
#include <string>

namespace pbpr {

namespace {

void requireClipPlanes(const Camera& c, const char* which) {
  if (!(c.nearPlane > 0.0f) || !(c.farPlane > c.nearPlane)) {
    throw UsageError(std::string("warping error: ") + which +
                     " needs its clip planes set (0 < near < far), e.g. through "
                     "Camera::withClipPlanesFor");
  }
  c.validate();
}

std::string sizeOf(const cv::Mat& m) {
  return std::to_string(m.cols) + " x " + std::to_string(m.rows);
}

void validateWarpingInputs(const cv::Mat& colorPrev, const cv::Mat& depthPrev,
                           const Camera& cameraPrev, const cv::Mat& colorNext,
                           const cv::Mat& depthNext, const Camera& cameraNext,
                           float depthTolerance) {
  if (colorPrev.empty() || depthPrev.empty() || colorNext.empty() || depthNext.empty()) {
    throw UsageError("warping error: an input image is empty");
  }
  if (colorPrev.type() != CV_8UC3 || colorNext.type() != CV_8UC3) {
    throw UsageError("warping error: colours must be CV_8UC3 (BGR)");
  }
  if (depthPrev.type() != CV_32FC1 || depthNext.type() != CV_32FC1) {
    throw UsageError("warping error: depths must be CV_32FC1 (linear eye depth, 0: background)");
  }
  if (colorPrev.size() != depthPrev.size() || colorPrev.size() != colorNext.size() ||
      colorPrev.size() != depthNext.size()) {
    throw UsageError("warping error: all four images must have the same size, got colour " +
                     sizeOf(colorPrev) + ", depth " + sizeOf(depthPrev) + " (frame t) and colour " +
                     sizeOf(colorNext) + ", depth " + sizeOf(depthNext) + " (frame t+1)");
  }
  if (!std::isfinite(depthTolerance) || depthTolerance <= 0.0f) {
    throw UsageError("warping error: the depth tolerance must be > 0 world units");
  }
  requireClipPlanes(cameraPrev, "the camera of frame t");
  requireClipPlanes(cameraNext, "the camera of frame t+1");
}

/// Frame t, the one a pixel of frame t+1 is reprojected into.
struct PreviousFrame {
  const cv::Mat& color;
  const cv::Mat& depth;
  double tolerance;

  /// Its depth at pixel (x, y) agrees with `d` (> 0, within the tolerance).
  bool visible(int x, int y, double d) const {
    const float dp = depth.at<float>(y, x);
    return dp > 0.0f && std::abs(static_cast<double>(dp) - d) <= tolerance;
  }

  /// Its colour at (px, py), pixel centres at integers: bilinear between the
  /// four pixel centres around it, over those taps that see the surface at
  /// depth `d`, so that at a silhouette the background or an occluder does
  /// not bleed in. False where no tap does.
  bool colourAt(double px, double py, double d, double colour[3]) const {
    const int w = color.cols, h = color.rows;
    const int x0 = static_cast<int>(std::floor(px));
    const int y0 = static_cast<int>(std::floor(py));
    const double fx = px - x0;
    const double fy = py - y0;
    colour[0] = colour[1] = colour[2] = 0.0;
    double weightSum = 0.0;
    for (int j = 0; j < 2; ++j) {
      for (int i = 0; i < 2; ++i) {
        const int sx = x0 + i;
        const int sy = y0 + j;
        if (sx < 0 || sy < 0 || sx >= w || sy >= h || !visible(sx, sy, d)) continue;
        const double wgt = (i ? fx : 1.0 - fx) * (j ? fy : 1.0 - fy);
        if (wgt <= 0.0) continue;
        const cv::Vec3b c = color.at<cv::Vec3b>(sy, sx);
        for (int k = 0; k < 3; ++k) colour[k] += wgt * c[k];
        weightSum += wgt;
      }
    }
    if (weightSum <= 0.0) return false;
    for (int k = 0; k < 3; ++k) colour[k] /= weightSum;
    return true;
  }
};

}  // namespace

WarpingError warpingError(const cv::Mat& colorPrev, const cv::Mat& depthPrev,
                          const Camera& cameraPrev, const cv::Mat& colorNext,
                          const cv::Mat& depthNext, const Camera& cameraNext,
                          float depthTolerance) {
  validateWarpingInputs(colorPrev, depthPrev, cameraPrev, colorNext, depthNext, cameraNext,
                        depthTolerance);
  const int w = colorNext.cols;
  const int h = colorNext.rows;
  const double aspect = static_cast<double>(w) / static_cast<double>(h);
  // Double precision: the round trip pixel -> world -> pixel should not add
  // an error of its own at large depths. The views are of a frame whose 0 is
  // frame t+1's target (the cameras' world coordinates less it, in double),
  // so that cameras at geo-referenced coordinates keep their millimetres:
  // the "world" points of the round trip are relative to it.
  const glm::dvec3 frameOrigin = cameraNext.target;
  const glm::dmat4 projNext(cameraNext.projection(static_cast<float>(aspect)));
  const glm::dmat4 eyeToWorldNext = glm::inverse(glm::dmat4(cameraNext.view(frameOrigin)));
  const glm::dmat4 worldToEyePrev(cameraPrev.view(frameOrigin));
  const glm::dmat4 projPrev(cameraPrev.projection(static_cast<float>(aspect)));
  const PreviousFrame prev{colorPrev, depthPrev, depthTolerance};

  double sum = 0.0;
  std::size_t pixels = 0;
  std::size_t jumps = 0;
  for (int y = 0; y < h; ++y) {
    const float* depthRow = depthNext.ptr<float>(y);
    const cv::Vec3b* colorRow = colorNext.ptr<cv::Vec3b>(y);
    for (int x = 0; x < w; ++x) {
      const double d = depthRow[x];
      if (!(d > 0.0) || !std::isfinite(d)) continue;  // background of frame t+1
      const double ndcX = (x + 0.5) / w * 2.0 - 1.0;
      const double ndcY = 1.0 - (y + 0.5) / h * 2.0;  // images are top row first
      const glm::dvec4 eyeNext(ndcX * d / projNext[0][0], ndcY * d / projNext[1][1], -d, 1.0);
      const glm::dvec4 world = eyeToWorldNext * eyeNext;
      const glm::dvec4 eyePrev = worldToEyePrev * world;
      const double dPrev = -eyePrev.z;
      if (!(dPrev > 0.0)) continue;  // behind frame t's camera
      const glm::dvec4 clip = projPrev * eyePrev;
      const double px = (clip.x / clip.w + 1.0) * 0.5 * w - 0.5;  // pixel centres at integers
      const double py = (1.0 - clip.y / clip.w) * 0.5 * h - 0.5;
      const int nx = static_cast<int>(std::floor(px + 0.5));
      const int ny = static_cast<int>(std::floor(py + 0.5));
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;  // off frame t's image
      if (!prev.visible(nx, ny, dPrev)) continue;            // occluded (or background) in frame t
      // The nearest pixel is one of the taps and passed the test above, with
      // a weight of at least 1/4, so colourAt finds a colour; the test stays
      // as a guard.
      double colour[3];
      if (!prev.colourAt(px, py, dPrev, colour)) continue;
      double diff = 0.0;
      for (int k = 0; k < 3; ++k) diff += std::abs(colour[k] - colorRow[x][k]);
      sum += diff / 3.0;
      if (diff / 3.0 > kWarpingJump) ++jumps;
      ++pixels;
    }
  }
  WarpingError result;
  result.pixels = pixels;
  result.meanAbsDiff = pixels ? sum / static_cast<double>(pixels) : 0.0;
  result.jumpFraction = pixels ? static_cast<double>(jumps) / static_cast<double>(pixels) : 0.0;
  return result;
}

}  // namespace pbpr
