// The warping error of two frames (pbpr/coherence.h), on frames ray-traced
// here from a patterned plane: zero for the same frame, small for a pattern
// fixed on the surface, large for one that slides ("shower door"), and
// occluded or background pixels left out. No GL context.
#include <gtest/gtest.h>
#include <pbpr/camera.h>
#include <pbpr/coherence.h>
#include <pbpr/error.h>
#include <pbpr/post.h>

#include <cmath>
#include <glm/glm.hpp>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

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

// The canvas grain as the camera moves (PostSettings::grainSpace): a grey
// plane with only the grain on it, so that the warping error is the
// grain's own, through a small orbit, a turn of the camera and a dolly.
namespace {

constexpr int kGrainSize = 160;

// Only the grain: edge darkening and saturation off, a plain grey surface
// (the traced plane's depth) and white background.
PostSettings grainOnly(GrainSpace space) {
  PostSettings post;
  post.edgeDarkening = false;
  post.saturation = 1.0f;
  post.grainSpace = space;
  post.grainStrength = 0.2f;  // strong, so that the grain's error dominates the rounding
  return post;
}

// The plane seen from `cam`, grained in `space`; the anchor is the plane's
// centre, the nominal size at 3 units.
TestFrame grainedPlane(const Camera& cam, GrainSpace space) {
  TestFrame f = traceFrame(cam);
  f.color.setTo(cv::Scalar::all(150), f.depth > 0.0f);
  const CanvasView view{cam, glm::dvec3(0.0), 3.0};
  const cv::Mat noNormal;
  f.color = postProcess(f.color, f.depth, noNormal, grainOnly(space), 7, &view);
  return f;
}

double grainError(const Camera& a, const Camera& b, GrainSpace space) {
  const TestFrame fa = grainedPlane(a, space), fb = grainedPlane(b, space);
  return warpingError(fa.color, fa.depth, a, fb.color, fb.depth, b, kTolerance).meanAbsDiff;
}

double grainContrast(GrainSpace space) {
  const TestFrame f = grainedPlane(kCamPrev, space);
  cv::Scalar mean, dev;
  cv::meanStdDev(f.color, mean, dev, f.depth > 0.0f);
  return dev[0];
}

}  // namespace

TEST(CanvasGrain, EverySpaceHasTheScreenCanvasContrast) {
  const double screen = grainContrast(GrainSpace::Screen);
  for (GrainSpace space : {GrainSpace::Dynamic, GrainSpace::Surface}) {
    const double moving = grainContrast(space);
    std::cout << toString(space) << " grain: standard deviation " << moving << " levels, screen "
              << screen << "\n";
    // Measured 0.98 (dynamic) and 1.14 (surface: its texels span 4 to 8
    // pixels, which the pixel grid filters less than the screen's 1).
    EXPECT_GT(moving, 0.6 * screen);
    EXPECT_LT(moving, 1.6 * screen);
  }
}

TEST(CanvasGrain, MovingSpacesFollowTheCamera) {
  // From 3 units before the plane: a turn of the camera by 2 degrees about
  // its eye, a sideways move of 0.06 units (about 3 pixels), a dolly 5%
  // nearer. A screen-fixed grain slides over the plane in each; the dynamic
  // canvas follows the turn and the move (the plane is at the anchor's
  // distance) and most of the dolly; the surface grain stays on the plane.
  const Camera start = testCamera({0.0f, 0.0f, 3.0f}, {0.0f, 0.0f, 0.0f});
  const float t = glm::radians(2.0f);
  const Camera turned =
      testCamera({0.0f, 0.0f, 3.0f}, {3.0f * std::sin(t), 0.0f, 3.0f - 3.0f * std::cos(t)});
  const Camera moved = testCamera({0.06f, 0.0f, 3.0f}, {0.06f, 0.0f, 0.0f});
  const Camera dollied = testCamera({0.0f, 0.0f, 2.85f}, {0.0f, 0.0f, 0.0f});
  struct Case {
    const char* name;
    Camera next;
    double bound;  // of the moving spaces' error over the screen grain's
  };
  // Measured: turn 0.31 (dynamic) and 0.19 (surface) of the screen
  // grain's error, move 0.66 and 0.12, dolly 0.55 and 0.26; what remains
  // is the octaves' blend changing with the distance (dolly), the dynamic
  // canvas's one scale for the whole image, and the weave resampled
  // between the frames (the error's bilinear taps).
  for (const Case& c :
       {Case{"turn", turned, 0.75}, Case{"move", moved, 0.85}, Case{"dolly", dollied, 0.9}}) {
    const double screen = grainError(start, c.next, GrainSpace::Screen);
    const double dynamic = grainError(start, c.next, GrainSpace::Dynamic);
    const double surface = grainError(start, c.next, GrainSpace::Surface);
    std::cout << c.name << ": grain warping error screen " << screen << ", dynamic " << dynamic
              << ", surface " << surface << "\n";
    EXPECT_LT(dynamic, c.bound * screen) << c.name;
    EXPECT_LT(surface, c.bound * screen) << c.name;
  }
}

TEST(CanvasGrain, AFramesGrainIsAFunctionOfItsCameraAlone) {
  // Frame 2 of a dolly made alone equals frame 2 made after frames 0 and 1
  // (no state carries from frame to frame: shards and --resume hold), and
  // differs from frame 1 (the grain does move).
  const auto camera = [](int i) {
    return testCamera({0.0f, 0.0f, 3.0f - 0.2f * static_cast<float>(i)}, {0.0f, 0.0f, 0.0f});
  };
  for (GrainSpace space : {GrainSpace::Dynamic, GrainSpace::Surface}) {
    const cv::Mat alone = grainedPlane(camera(2), space).color;
    grainedPlane(camera(0), space);
    const cv::Mat first = grainedPlane(camera(1), space).color;
    const cv::Mat inSequence = grainedPlane(camera(2), space).color;
    EXPECT_EQ(cv::norm(alone, inSequence, cv::NORM_INF), 0.0) << toString(space);
    EXPECT_GT(cv::norm(alone, first, cv::NORM_L1), 0.0) << toString(space);
  }
}

TEST(CanvasGrain, ScreenSpaceIgnoresTheViewAndMovingSpacesNeedIt) {
  const TestFrame f = traceFrame(kCamPrev);
  const cv::Mat noNormal;
  const CanvasView view{kCamNext, glm::dvec3(0.0), 3.0};
  const cv::Mat without = postProcess(f.color, f.depth, noNormal, grainOnly(GrainSpace::Screen), 7);
  const cv::Mat with =
      postProcess(f.color, f.depth, noNormal, grainOnly(GrainSpace::Screen), 7, &view);
  EXPECT_EQ(cv::norm(without, with, cv::NORM_INF), 0.0);
  for (GrainSpace space : {GrainSpace::Dynamic, GrainSpace::Surface}) {
    EXPECT_THROW(postProcess(f.color, f.depth, noNormal, grainOnly(space), 7), UsageError)
        << toString(space);
  }
  CanvasView bad = view;
  bad.referenceDistance = 0.0;
  EXPECT_THROW(postProcess(f.color, f.depth, noNormal, grainOnly(GrainSpace::Dynamic), 7, &bad),
               UsageError);
}
