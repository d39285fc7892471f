// The post-processing of a transparent image (BGRA, straight alpha):
// opaque pixels get exactly what the BGR post gives them, the
// colour steps leave alpha alone, the edge darkening outside a silhouette
// becomes black at partial alpha, the grain leaves the transparent
// background transparent.
#include <gtest/gtest.h>
#include <pbpr/error.h>
#include <pbpr/post.h>

#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "image_compare.h"
#include "post_steps_off.h"

using namespace pbpr;

namespace {

// A square object (depth 2, facing the camera) in the middle of `n` x `n`
// pixels of background (depth 0): its AOVs.
void squareObject(int n, cv::Rect object, cv::Mat& depth, cv::Mat& normal) {
  depth = cv::Mat(n, n, CV_32F, cv::Scalar(0.0f));
  normal = cv::Mat(n, n, CV_32FC3, cv::Scalar::all(0));
  depth(object).setTo(2.0f);
  normal(object).setTo(cv::Scalar(0, 0, 1));
}

cv::Mat alphaOf(const cv::Mat& bgra) {
  cv::Mat a;
  cv::extractChannel(bgra, a, 3);
  return a;
}
}  // namespace

TEST(PostAlpha, OpaquePixelsGetTheOpaquePost) {
  const int n = 48;
  cv::Mat bgr(n, n, CV_8UC3);
  cv::randu(bgr, 0, 256);
  cv::Mat bgra;
  cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);  // alpha 255
  cv::Mat depth, normal;
  squareObject(n, cv::Rect(12, 12, 24, 24), depth, normal);
  PostSettings p;  // every step on, as the default style has them
  p.quantizeLevels = 6;
  const cv::Mat opaque = postProcess(bgr, depth, normal, p, 3);
  const cv::Mat withAlpha = postProcess(bgra, depth, normal, p, 3);
  ASSERT_EQ(withAlpha.type(), CV_8UC4);
  cv::Mat colour;
  cv::cvtColor(withAlpha, colour, cv::COLOR_BGRA2BGR);
  EXPECT_TRUE(test::identical(colour, opaque));
  EXPECT_EQ(cv::countNonZero(alphaOf(withAlpha) != 255), 0);
}

TEST(PostAlpha, TheColourStepsLeaveAlpha) {
  cv::Mat bgra(16, 64, CV_8UC4);
  cv::randu(bgra, 0, 256);
  PostSettings p = test::postStepsOff();
  p.quantizeLevels = 4;
  p.saturation = 1.6f;
  const cv::Mat out = postProcess(bgra, {}, {}, p);
  EXPECT_TRUE(test::identical(alphaOf(out), alphaOf(bgra)));
  for (auto it = out.begin<cv::Vec4b>(); it != out.end<cv::Vec4b>(); ++it)
    for (int c = 0; c < 3; ++c) ASSERT_EQ((*it)[c] % 85, 0);
}

TEST(PostAlpha, TheEdgeLineOutsideASilhouetteIsBlackAtPartialAlpha) {
  const int n = 64;
  const cv::Rect object(16, 16, 32, 32);
  cv::Mat bgra(n, n, CV_8UC4, cv::Scalar::all(0));     // nothing drawn...
  bgra(object).setTo(cv::Scalar(200, 180, 160, 255));  // ...but the object
  cv::Mat depth, normal;
  squareObject(n, object, depth, normal);
  PostSettings p = test::postStepsOff();
  p.edgeDarkening = true;
  p.edgeStrength = 0.6f;
  const cv::Mat out = postProcess(bgra, depth, normal, p);
  const cv::Mat alpha = alphaOf(out);
  // Just outside the silhouette: the line, black, partly opaque.
  const cv::Vec4b outside = out.at<cv::Vec4b>(32, 14);
  EXPECT_GT(outside[3], 20);
  EXPECT_LT(outside[3], 255);
  EXPECT_EQ(outside[0], 0);
  EXPECT_EQ(outside[2], 0);
  // Far from it: nothing, fully transparent.
  for (const cv::Point far : {cv::Point(0, 0), cv::Point(4, 32), cv::Point(63, 63)})
    EXPECT_EQ(alpha.at<std::uint8_t>(far), 0) << far;
  // Inside, the opaque post's line: darker than the flat middle.
  EXPECT_LT(out.at<cv::Vec4b>(32, 17)[0], out.at<cv::Vec4b>(32, 32)[0]);
  EXPECT_EQ(out.at<cv::Vec4b>(32, 32), cv::Vec4b(200, 180, 160, 255));
  // Composited over white, the line outside is as dark as the opaque post
  // of the image on white makes it (linear light; within a few levels).
  cv::Mat onWhite(n, n, CV_8UC3, cv::Scalar::all(255));
  cv::Mat objectOnly;
  cv::cvtColor(bgra, objectOnly, cv::COLOR_BGRA2BGR);
  objectOnly(object).copyTo(onWhite(object));
  const int opaqueLine = postProcess(onWhite, depth, normal, p).at<cv::Vec3b>(32, 14)[1];
  const double a = outside[3] / 255.0;
  auto decode = [](double c) {
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
  };
  auto encode = [](double c) {
    return c <= 0.0031308 ? c * 12.92 : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
  };
  const double composite = 255.0 * encode((1.0 - a) * decode(1.0) + a * decode(outside[1] / 255.0));
  EXPECT_NEAR(composite, opaqueLine, 3.0);
}

TEST(PostAlpha, TheGrainLeavesTheBackgroundTransparent) {
  cv::Mat bgra(40, 40, CV_8UC4, cv::Scalar::all(0));
  bgra(cv::Rect(10, 10, 20, 20)).setTo(cv::Scalar(120, 140, 160, 255));
  PostSettings p = test::postStepsOff();
  p.canvasGrain = true;
  p.grainStrength = 0.5f;
  const cv::Mat out = postProcess(bgra, {}, {}, p, 9);
  EXPECT_TRUE(test::identical(alphaOf(out), alphaOf(bgra)));
  // The paint is grained.
  cv::Scalar mean, stddev;
  cv::meanStdDev(out(cv::Rect(10, 10, 20, 20)), mean, stddev);
  EXPECT_GT(stddev[0], 2.0);
}
