// The warping error of two frames (pbpr/coherence.h), on frames ray-traced
// here from a patterned plane: zero for the same frame, small for a pattern
// fixed on the surface, large for one that slides ("shower door"), and
// occluded or background pixels left out. No GL context.
#include <gtest/gtest.h>
#include <pbpr/camera.h>
#include <pbpr/coherence.h>
#include <pbpr/error.h>

#include <cmath>
#include <glm/glm.hpp>
#include <opencv2/core.hpp>

using namespace pbpr;

namespace {

constexpr int kW = 160;
constexpr int kH = 120;

// A smooth colour pattern on the plane z = 0, a function of the world
// position (periods of 0.55 to 0.9 world units: 30 to 50 pixels here, so
// bilinear sampling adds well under one grey level).
cv::Vec3b planeColour(double x, double y) {
  const double pi = 3.14159265358979;
  auto c = [](double v) { return static_cast<uchar>(std::lround(128.0 + 90.0 * v)); };
  return {c(std::sin(2 * pi * x / 0.7)), c(std::sin(2 * pi * y / 0.55)),
          c(std::sin(2 * pi * (x + y) / 0.9 + 1.0))};
}

Camera testCamera(const glm::vec3& eye, const glm::vec3& target) {
  Camera c;
  c.eye = eye;
  c.target = target;
  c.fovYDegrees = 40.0f;
  c.nearPlane = 0.1f;
  c.farPlane = 20.0f;
  return c;
}

struct TestFrame {
  cv::Mat color;  // CV_8UC3
  cv::Mat depth;  // CV_32FC1, 0: background
};

// Ray-traces the square |x|, |y| < 0.9 of the plane z = 0 (the pattern
// shifted by `shift` world units: a "shower door" pattern when the shift
// changes between frames) and optionally an occluder, the black square
// |x|, |y| < 0.2 at z = 0.5.
TestFrame traceFrame(const Camera& cam, glm::dvec2 shift = {0.0, 0.0}, bool occluder = false) {
  TestFrame f{cv::Mat(kH, kW, CV_8UC3, cv::Scalar::all(255)),
              cv::Mat(kH, kW, CV_32FC1, cv::Scalar(0.0f))};
  const glm::dmat4 p(cam.projection(static_cast<float>(kW) / kH));
  const glm::dmat4 eyeToWorld = glm::inverse(glm::dmat4(cam.view()));
  const glm::dvec3 origin(cam.eye);
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const double ndcX = (x + 0.5) / kW * 2.0 - 1.0;
      const double ndcY = 1.0 - (y + 0.5) / kH * 2.0;
      // Eye-space direction with z = -1: the ray parameter is the eye depth.
      const glm::dvec3 dir(eyeToWorld * glm::dvec4(ndcX / p[0][0], ndcY / p[1][1], -1.0, 0.0));
      if (occluder) {
        const double t = (0.5 - origin.z) / dir.z;
        const glm::dvec3 hit = origin + t * dir;
        if (t > 0 && std::abs(hit.x) < 0.2 && std::abs(hit.y) < 0.2) {
          f.color.at<cv::Vec3b>(y, x) = cv::Vec3b(0, 0, 0);
          f.depth.at<float>(y, x) = static_cast<float>(t);
          continue;
        }
      }
      const double t = -origin.z / dir.z;
      const glm::dvec3 hit = origin + t * dir;
      if (t <= 0 || std::abs(hit.x) >= 0.9 || std::abs(hit.y) >= 0.9) continue;
      f.color.at<cv::Vec3b>(y, x) = planeColour(hit.x + shift.x, hit.y + shift.y);
      f.depth.at<float>(y, x) = static_cast<float>(t);
    }
  }
  return f;
}

const Camera kCamPrev = testCamera({0.0f, 0.0f, 3.0f}, {0.0f, 0.0f, 0.0f});
const Camera kCamNext = testCamera({0.25f, 0.1f, 2.9f}, {0.03f, 0.0f, 0.0f});
constexpr float kTolerance = 0.05f;  // world units; the plane is 3 units away

}  // namespace

TEST(WarpingError, SameFrameIsZero) {
  const TestFrame f = traceFrame(kCamPrev);
  const WarpingError e =
      warpingError(f.color, f.depth, kCamPrev, f.color, f.depth, kCamPrev, kTolerance);
  EXPECT_EQ(e.pixels, static_cast<std::size_t>(cv::countNonZero(f.depth)));
  EXPECT_LT(e.meanAbsDiff, 0.01);  // the float round trip moves taps by ~1e-6 pixel
}

TEST(WarpingError, SurfaceFixedPatternIsSmallShowerDoorIsLarge) {
  const TestFrame prev = traceFrame(kCamPrev);
  const TestFrame next = traceFrame(kCamNext);
  const WarpingError exact =
      warpingError(prev.color, prev.depth, kCamPrev, next.color, next.depth, kCamNext, kTolerance);
  const int surfacePixels = cv::countNonZero(next.depth);
  EXPECT_GT(exact.pixels, static_cast<std::size_t>(0.8 * surfacePixels));
  EXPECT_LE(exact.pixels, static_cast<std::size_t>(surfacePixels));
  // 8-bit rounding of both frames plus bilinear sampling of a smooth pattern.
  EXPECT_LT(exact.meanAbsDiff, 2.0);

  // The same camera motion, but the pattern slid over the surface.
  const TestFrame swum = traceFrame(kCamNext, {0.17, 0.11});
  const WarpingError shower =
      warpingError(prev.color, prev.depth, kCamPrev, swum.color, swum.depth, kCamNext, kTolerance);
  EXPECT_EQ(shower.pixels, exact.pixels);  // same geometry
  EXPECT_GT(shower.meanAbsDiff, 20.0);
  EXPECT_GT(shower.meanAbsDiff, 10.0 * exact.meanAbsDiff);
}

TEST(WarpingError, CamerasAtGeoReferencedCoordinatesGiveTheSameError) {
  // The same frames, their cameras in world coordinates 4,000 km from 0 (a
  // UTM scan): as at 0. With the views built from world coordinates in
  // float, the eyes moved in steps of 0.25 (y = 4e6) and the reprojection
  // missed (measured: 10,088 pixels compared instead of 10,159).
  const glm::dvec3 utm(500000.0, 4000000.0, 50.0);
  auto moved = [&](Camera c) {
    c.eye += utm;
    c.target += utm;
    return c;
  };
  const TestFrame prev = traceFrame(kCamPrev);
  const TestFrame next = traceFrame(kCamNext);
  const WarpingError atZero =
      warpingError(prev.color, prev.depth, kCamPrev, next.color, next.depth, kCamNext, kTolerance);
  const WarpingError far = warpingError(prev.color, prev.depth, moved(kCamPrev), next.color,
                                        next.depth, moved(kCamNext), kTolerance);
  EXPECT_EQ(far.pixels, atZero.pixels);
  EXPECT_NEAR(far.meanAbsDiff, atZero.meanAbsDiff, 0.01);
}

TEST(WarpingError, OccludedAndBackgroundPixelsAreLeftOut) {
  const TestFrame next = traceFrame(kCamNext);
  const TestFrame prev = traceFrame(kCamPrev);
  const TestFrame prevOccluded = traceFrame(kCamPrev, {0.0, 0.0}, /*occluder=*/true);
  const WarpingError clear =
      warpingError(prev.color, prev.depth, kCamPrev, next.color, next.depth, kCamNext, kTolerance);
  const WarpingError hidden = warpingError(prevOccluded.color, prevOccluded.depth, kCamPrev,
                                           next.color, next.depth, kCamNext, kTolerance);
  // The occluder (about 30 x 30 pixels in frame t) hides part of the plane:
  // those pixels are not compared, so its black does not count either.
  EXPECT_LT(hidden.pixels + 500, clear.pixels);
  EXPECT_GT(hidden.pixels, clear.pixels / 2);
  EXPECT_LT(hidden.meanAbsDiff, 2.0);

  // Frame t+1 all background: nothing to compare.
  const cv::Mat none(kH, kW, CV_32FC1, cv::Scalar(0.0f));
  const WarpingError empty =
      warpingError(prev.color, prev.depth, kCamPrev, next.color, none, kCamNext, kTolerance);
  EXPECT_EQ(empty.pixels, 0u);
  EXPECT_EQ(empty.meanAbsDiff, 0.0);

  // A camera turned away in frame t: the points land off its image.
  const Camera away = testCamera({0.0f, 0.0f, 3.0f}, {10.0f, 0.0f, 3.0f});
  const TestFrame awayFrame = traceFrame(away);
  EXPECT_EQ(warpingError(awayFrame.color, awayFrame.depth, away, next.color, next.depth, kCamNext,
                         kTolerance)
                .pixels,
            0u);
}

TEST(WarpingError, BadInputsAreUsageErrors) {
  const TestFrame f = traceFrame(kCamPrev);
  const cv::Mat small(kH / 2, kW, CV_8UC3, cv::Scalar::all(0));
  EXPECT_THROW(warpingError(f.color, f.depth, kCamPrev, small, f.depth, kCamPrev, kTolerance),
               UsageError);
  cv::Mat depth16;
  f.depth.convertTo(depth16, CV_16UC1);
  EXPECT_THROW(warpingError(f.color, f.depth, kCamPrev, f.color, depth16, kCamPrev, kTolerance),
               UsageError);
  cv::Mat gray(kH, kW, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(warpingError(gray, f.depth, kCamPrev, f.color, f.depth, kCamPrev, kTolerance),
               UsageError);
  EXPECT_THROW(warpingError(f.color, f.depth, kCamPrev, f.color, f.depth, kCamPrev, 0.0f),
               UsageError);
  Camera noClip = kCamPrev;
  noClip.nearPlane = 0.0f;
  noClip.farPlane = 0.0f;
  EXPECT_THROW(warpingError(f.color, f.depth, noClip, f.color, f.depth, kCamPrev, kTolerance),
               UsageError);
  EXPECT_THROW(warpingError(cv::Mat(), f.depth, kCamPrev, f.color, f.depth, kCamPrev, kTolerance),
               UsageError);
}
