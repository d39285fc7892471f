// Holes in pass one's surface: pin-holes, small pieces of
// background enclosed by surface, on the built-in scene's deep folds (the
// fluted vase, the pumpkin's ribs, the torus), seen from several sides.
// The bunny's hole figures against the reconstruction are in test_eibpr.

#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/renderer.h>

#include <glm/gtc/constants.hpp>
#include <iostream>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "gl_fixture.h"
#include "image_compare.h"

using namespace pbpr;

namespace {

/// Background components (4-connected) of `depth` (CV_32FC1, 0 background)
/// that do not touch the image's border and hold at most `maxArea` pixels:
/// pin-holes, not the gaps one sees through between objects.
int pinHoles(const cv::Mat& depth, int maxArea, cv::Mat* mask = nullptr) {
  const cv::Mat background = depth <= 0.0f;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(background, labels, stats, centroids, 4);
  int holes = 0;
  if (mask) *mask = cv::Mat::zeros(depth.size(), CV_8U);
  for (int i = 1; i < n; ++i) {
    const int x = stats.at<int>(i, cv::CC_STAT_LEFT), y = stats.at<int>(i, cv::CC_STAT_TOP);
    const int w = stats.at<int>(i, cv::CC_STAT_WIDTH), h = stats.at<int>(i, cv::CC_STAT_HEIGHT);
    const bool border = x == 0 || y == 0 || x + w == depth.cols || y + h == depth.rows;
    if (border || stats.at<int>(i, cv::CC_STAT_AREA) > maxArea) continue;
    ++holes;
    if (mask) mask->setTo(255, labels == i);
  }
  return holes;
}

}  // namespace

class Holes : public ::testing::Test {
 protected:
  void SetUp() override { renderer = std::make_unique<Renderer>(test::glContext()); }
  std::unique_ptr<Renderer> renderer;
};

TEST_F(Holes, NoPinHolesInTheScenesFolds) {
  renderer->setPointCloud(makeScannedScene());
  EibprSettings s;  // defaults, 512 x 512
  const WorldSphere b = renderer->framingSphere();
  int total = 0;
  for (float a : {0.0f, 60.0f, 150.0f, 250.0f}) {
    for (float elevation : {-0.15f, -0.8f}) {
      const glm::vec3 dir(std::sin(glm::radians(a)), elevation, -std::cos(glm::radians(a)));
      const Camera c = Camera::framing(b.centre, b.radius, 1.0f, 40.0f, dir);
      renderer->render(c, s);
      const cv::Mat depth = renderer->readAov(Aov::Depth);
      // Not a blank frame (which has no holes): the scene fills a good part.
      EXPECT_GT(cv::countNonZero(depth > 0.0f), static_cast<int>(depth.total() / 10)) << a;
      cv::Mat mask;
      const int holes = pinHoles(depth, 16, &mask);
      std::cout << "builtin:scene from " << a << " deg, elevation " << elevation << ": " << holes
                << " pin-holes\n";
      if (holes > 0) {
        cv::Mat img = renderer->readAov(Aov::Color).clone();
        img.setTo(cv::Scalar(0, 0, 255), mask);
        cv::imwrite(test::outputDir() + "/holes_scene_" + std::to_string(int(a)) + "_" +
                        std::to_string(int(-elevation * 100)) + ".png",
                    img);
      }
      total += holes;
    }
  }
  // None: the pin-holes in these views come from cells whose diagonal does
  // not join (they need splats at every corner), gaps behind an occluder
  // and one-pixel gaps (the splats must reach across them), filled holes
  // off their own pixel rays and stray points in front (the next depth
  // beyond them is tried); docs/eibpr.md, "Holes", has the figures.
  EXPECT_EQ(total, 0);
}

// 24 other views (other azimuths and elevations) than those above.
// Measured: 2 pin-holes (1 counting background 8-connected), a pixel at a
// notch of the torus's silhouette that touches the outside diagonally and
// one beside a stray point at the vase's silhouette; at 256 x 256 0, at
// 1024 x 1024 3. docs/eibpr.md, "Holes", has the figures.
TEST_F(Holes, FewPinHolesFromOtherSides) {
  renderer->setPointCloud(makeScannedScene());
  EibprSettings s;  // defaults, 512 x 512
  const WorldSphere b = renderer->framingSphere();
  int total = 0;
  for (int a = 15; a < 360; a += 30) {
    for (float elevation : {-0.3f, -0.5f}) {
      const glm::vec3 dir(std::sin(glm::radians(float(a))), elevation,
                          -std::cos(glm::radians(float(a))));
      renderer->render(Camera::framing(b.centre, b.radius, 1.0f, 40.0f, dir), s);
      const cv::Mat depth = renderer->readAov(Aov::Depth);
      EXPECT_GT(cv::countNonZero(depth > 0.0f), static_cast<int>(depth.total() / 10)) << a;
      total += pinHoles(depth, 16);
    }
  }
  std::cout << "builtin:scene, 24 other views: " << total << " pin-holes\n";
  EXPECT_LE(total, 4);
}
