// The defect measures themselves (tests/support/paint_measures.h), on
// images made here whose answers are known.

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "paint_measures.h"

namespace pbpr::test {
namespace {

/// A 100 x 100 depth with a 60 x 60 square of surface at (20, 20).
cv::Mat squareDepth() {
  cv::Mat depth(100, 100, CV_32F, cv::Scalar(0.0f));
  depth(cv::Rect(20, 20, 60, 60)).setTo(2.0f);
  depth.at<float>(50, 50) = std::numeric_limits<float>::quiet_NaN();
  return depth;
}

TEST(PaintMeasures, SurfaceAndInset) {
  const cv::Mat surface = surfaceMask(squareDepth());
  EXPECT_EQ(cv::countNonZero(surface), 60 * 60 - 1);  // the NaN pixel is off the surface
  // More than 7 pixels in: rows and columns 27..72, less the NaN's
  // neighbourhood.
  const cv::Mat inner = insetMask(surface, 7);
  EXPECT_EQ(inner.at<std::uint8_t>(27, 27), 255);
  EXPECT_EQ(inner.at<std::uint8_t>(26, 40), 0);
  EXPECT_EQ(inner.at<std::uint8_t>(50, 45), 0);  // 5 px from the NaN hole
  // The image's border is outside.
  const cv::Mat full(10, 10, CV_8U, cv::Scalar(255));
  EXPECT_EQ(cv::countNonZero(insetMask(full, 2)), 6 * 6);
}

TEST(PaintMeasures, InteriorDarkenedCountsDropsInsideOnly) {
  const cv::Mat surface = surfaceMask(squareDepth());
  cv::Mat without(100, 100, CV_8UC3, cv::Scalar(200, 200, 200));
  cv::Mat with = without.clone();
  with(cv::Rect(30, 30, 10, 10)).setTo(cv::Scalar(150, 150, 150));  // inside, -50
  with(cv::Rect(60, 30, 10, 10)).setTo(cv::Scalar(185, 185, 185));  // inside, -15: not counted
  with(cv::Rect(20, 73, 7, 7)).setTo(cv::Scalar(0, 0, 0));          // at the outline: not counted
  const Share s = interiorDarkened(with, without, surface);
  EXPECT_EQ(s.hits, 100u);
  EXPECT_EQ(s.pixels, static_cast<std::size_t>(cv::countNonZero(insetMask(surface, 7))));
  EXPECT_EQ(darkenedPixels(with, without).hits, 149u);
  // Relative: -50 of 200 and the black square are over 15%, -15 is not;
  // 30 levels off a dark 60 are.
  EXPECT_EQ(edgePixels(with, without).hits, 149u);
  cv::Mat darkWithout(100, 100, CV_8UC3, cv::Scalar(60, 60, 60)), darkWith = darkWithout.clone();
  darkWith(cv::Rect(30, 30, 10, 10)).setTo(cv::Scalar(45, 45, 45));
  EXPECT_EQ(darkenedPixels(darkWith, darkWithout).hits, 0u);
  EXPECT_EQ(edgePixels(darkWith, darkWithout).hits, 100u);
  EXPECT_EQ(edgePixels(darkWith, darkWithout, insetMask(surface, 7)).hits, 100u);
}

TEST(PaintMeasures, SpeckleFindsIsolatedDotsNotGradients) {
  const cv::Mat surface = surfaceMask(squareDepth());
  cv::Mat image(100, 100, CV_8UC3);
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 100; ++x)
      image.at<cv::Vec3b>(y, x) = cv::Vec3b::all(static_cast<std::uint8_t>(60 + 2 * x));  // a ramp
  image.at<cv::Vec3b>(30, 30) = cv::Vec3b::all(0);    // dark dot
  image.at<cv::Vec3b>(40, 60) = cv::Vec3b::all(0);    // dark dot
  image.at<cv::Vec3b>(60, 40) = cv::Vec3b::all(255);  // light dot
  EXPECT_EQ(speckle(image, surface, Speckle::Dark).hits, 2u);
  EXPECT_EQ(speckle(image, surface, Speckle::Light).hits, 1u);
}

TEST(PaintMeasures, CanvasShownByTheDifferenceOfTwoCanvases) {
  const cv::Mat surface = surfaceMask(squareDepth());
  cv::Mat a(100, 100, CV_8UC3, cv::Scalar(255, 0, 255)),
      b(100, 100, CV_8UC3, cv::Scalar(0, 255, 0));
  // Strokes over the whole surface but a 5 x 5 gap and a half-covered 5 x 5.
  const cv::Rect all(20, 20, 60, 60), gap(40, 40, 5, 5), half(60, 60, 5, 5);
  a(all).setTo(cv::Scalar(30, 90, 120));
  b(all).setTo(cv::Scalar(30, 90, 120));
  a(gap).setTo(cv::Scalar(255, 0, 255));
  b(gap).setTo(cv::Scalar(0, 255, 0));
  a(half).setTo(cv::Scalar(188, 30, 188));  // sRGB 188 ~ linear 0.5: half canvas
  b(half).setTo(cv::Scalar(30, 188, 30));
  EXPECT_EQ(canvasShown(a, b, surface).hits, 50u);
  EXPECT_EQ(canvasShown(a, b, surface, 3, 0.75).hits, 25u);
}

TEST(PaintMeasures, ObjectBoxLeavesTheStraysDotsOut) {
  cv::Mat surface(200, 100, CV_8U, cv::Scalar(0));
  surface(cv::Rect(10, 50, 80, 100)).setTo(255);
  surface(cv::Rect(0, 0, 2, 2)).setTo(255);  // a stray's dot
  const ObjectBox b = objectBox(surface);
  EXPECT_EQ(b.box, cv::Rect(10, 50, 80, 100));
  EXPECT_DOUBLE_EQ(b.offsetX, 0.0);
  EXPECT_DOUBLE_EQ(b.sideX, 0.8);
  EXPECT_DOUBLE_EQ(b.sideY, 0.5);
  EXPECT_DOUBLE_EQ(b.largerSide(), 0.8);
  surface(cv::Rect(95, 100, 5, 50)).setTo(255);  // a part of the object, not a dot
  EXPECT_GT(objectBox(surface).offsetX, 0.0);
}

}  // namespace
}  // namespace pbpr::test
