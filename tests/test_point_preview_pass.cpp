// The first pixels: the points pass through the public Renderer.
#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/error.h>
#include <pbpr/renderer.h>

#include <opencv2/imgproc.hpp>

#include "gl_fixture.h"
#include "image_compare.h"

using namespace pbpr;

namespace {

// llvmpipe is deterministic on one machine, but another CPU (a different
// SIMD width) or Mesa version may rasterize point edges a pixel apart:
// allow a few percent of pixels to move by more than a small amount, and
// hold the structure with SSIM.
const test::ImageTolerance kPointsTolerance{/*maxAbsDiff=*/24, /*maxFailingFraction=*/0.02,
                                            /*minSsim=*/0.95};

double coveredFraction(const cv::Mat& bgr, const cv::Vec3b& background) {
  cv::Mat mask;
  cv::inRange(bgr, cv::Scalar(background[0], background[1], background[2]),
              cv::Scalar(background[0], background[1], background[2]), mask);
  return 1.0 - static_cast<double>(cv::countNonZero(mask)) / static_cast<double>(bgr.total());
}

}  // namespace

class PointPreviewPass : public ::testing::Test {
 protected:
  void SetUp() override {
    renderer = std::make_unique<Renderer>(test::glContext());
    renderer->setPointCloud(makeSphere(100000));
  }
  std::unique_ptr<Renderer> renderer;
};

TEST_F(PointPreviewPass, SphereGolden) {
  PointsSettings s;
  s.width = 160;
  s.height = 120;
  s.pointSizePixels = 2.0f;
  const cv::Mat img = renderer->renderPoints(renderer->defaultCamera(160.0f / 120.0f), s);
  ASSERT_EQ(img.type(), CV_8UC3);
  ASSERT_EQ(img.cols, 160);
  ASSERT_EQ(img.rows, 120);
  EXPECT_IMAGE_MATCHES(img, "points_sphere_160x120", kPointsTolerance);
}

TEST_F(PointPreviewPass, SphereFromAnExplicitCameraGolden) {
  PointsSettings s;
  s.width = 128;
  s.height = 128;
  Camera c;
  c.eye = {1.8f, 1.5f, 1.8f};
  c.target = {0.0f, 0.0f, 0.0f};
  c.fovYDegrees = 50.0f;
  const cv::Mat img = renderer->renderPoints(c, s);
  EXPECT_IMAGE_MATCHES(img, "points_sphere_oblique_128", kPointsTolerance);
}

TEST_F(PointPreviewPass, ImageIsUprightAndNotMirrored) {
  // The sphere's colour follows its direction (+x red, +y green): seen from
  // +z with +y up, the top of the image is greener than the bottom and the
  // right is redder than the left.
  PointsSettings s;
  s.width = s.height = 96;
  const cv::Mat img = renderer->renderPoints(renderer->defaultCamera(1.0f), s);
  const cv::Scalar top = cv::mean(img(cv::Rect(32, 8, 32, 16)));
  const cv::Scalar bottom = cv::mean(img(cv::Rect(32, 72, 32, 16)));
  const cv::Scalar left = cv::mean(img(cv::Rect(8, 32, 16, 32)));
  const cv::Scalar right = cv::mean(img(cv::Rect(72, 32, 16, 32)));
  EXPECT_GT(top[1], bottom[1] + 20) << "green (BGR index 1): top vs bottom";
  EXPECT_GT(right[2], left[2] + 20) << "red (BGR index 2): right vs left";
}

TEST_F(PointPreviewPass, DefaultCameraFramesTheWholeCloud) {
  PointsSettings s;
  s.width = 200;
  s.height = 100;  // wide: the height limits the framing
  const cv::Mat img = renderer->renderPoints(renderer->defaultCamera(2.0f), s);
  const cv::Vec3b bg(255, 255, 255);
  // The border rows and columns stay background: nothing is cut off.
  for (int x = 0; x < img.cols; ++x) {
    ASSERT_EQ(img.at<cv::Vec3b>(0, x), bg);
    ASSERT_EQ(img.at<cv::Vec3b>(img.rows - 1, x), bg);
  }
  const double covered = coveredFraction(img, bg);
  // A disc of diameter ~0.9 x 100 px in a 200 x 100 image covers ~0.32.
  EXPECT_GT(covered, 0.25);
  EXPECT_LT(covered, 0.40);
}

TEST_F(PointPreviewPass, AnySizeFromOnePixelUp) {
  for (auto [w, h] : {std::pair{1, 1}, std::pair{3, 517}, std::pair{1031, 7}}) {
    PointsSettings s;
    s.width = w;
    s.height = h;
    const cv::Mat img = renderer->renderPoints(renderer->defaultCamera(float(w) / float(h)), s);
    EXPECT_EQ(img.cols, w);
    EXPECT_EQ(img.rows, h);
  }
}

TEST_F(PointPreviewPass, AbsurdSettingsAreUsageErrors) {
  PointsSettings s;
  s.width = 0;
  EXPECT_THROW(renderer->renderPoints(renderer->defaultCamera(1.0f), s), UsageError);
  s = PointsSettings{};
  s.height = kMaxImageSize + 1;
  EXPECT_THROW(renderer->renderPoints(renderer->defaultCamera(1.0f), s), UsageError);
  s = PointsSettings{};
  s.pointSizePixels = -1.0f;
  EXPECT_THROW(renderer->renderPoints(renderer->defaultCamera(1.0f), s), UsageError);
}

TEST_F(PointPreviewPass, EmptyCloudGivesTheBackground) {
  renderer->setPointCloud(PointCloud{});
  PointsSettings s;
  s.width = s.height = 16;
  const cv::Mat img = renderer->renderPoints(renderer->defaultCamera(1.0f), s);
  EXPECT_EQ(coveredFraction(img, cv::Vec3b(255, 255, 255)), 0.0);
}
