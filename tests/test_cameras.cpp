// Where the cameras put a cloud: world coordinates far from 0 (the renderer
// moves cameras into the cloud's frame) and the default camera's framing of
// the dense part when a few stray points lie far away.

#include <gtest/gtest.h>
#include <pbpr/error.h>
#include <pbpr/point_cloud.h>
#include <pbpr/renderer.h>

#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "gl_fixture.h"
#include "image_compare.h"
#include "stray_cloud.h"

using namespace pbpr;

class Cameras : public ::testing::Test {
 protected:
  void SetUp() override { renderer = std::make_unique<Renderer>(test::glContext()); }
  std::unique_ptr<Renderer> renderer;
};

TEST_F(Cameras, CamerasAreInWorldCoordinatesFarFromTheOrigin) {
  // The same points at 0 and moved 4,000 km away (a georeferenced scan):
  // cameras are world coordinates, the renderer moves them into the cloud's
  // frame, so the default camera and an explicit world-space camera give
  // the same image as at 0. In float, 4e6 would leave 0.25-unit steps.
  PointCloud near = test::sphereWithStrays({}, false);
  PointCloud far = near;
  far.origin = glm::dvec3(500000.0, 4000000.0, 100.0);
  EibprSettings s;
  s.width = s.height = 96;
  renderer->setPointCloud(near);
  const cv::Mat atZero = renderer->render(renderer->defaultCamera(1.0f), s).color;
  Camera side;
  side.eye = {2.5, 0.5, 1.0};
  side.target = {0.0, 0.1, 0.0};
  const cv::Mat sideAtZero = renderer->render(side, s).color;

  renderer->setPointCloud(far);
  EXPECT_NEAR(renderer->boundingSphere().centre.y, 4000000.0, 1.0);
  const cv::Mat atFar = renderer->render(renderer->defaultCamera(1.0f), s).color;
  Camera sideFar = side;
  sideFar.eye += far.origin;
  sideFar.target += far.origin;
  const Frame sideFrame = renderer->render(sideFar, s);
  const cv::Mat sideAtFar = sideFrame.color;
  EXPECT_EQ(sideFrame.stats.gpuBytes, renderer->gpuBytes());
  EXPECT_GT(sideFrame.stats.gpuBytes, far.size() * 12);
  EXPECT_GT(cv::countNonZero(cv::Mat(atZero != 255).reshape(1)), 1000);
  EXPECT_LE(cv::norm(atZero, atFar, cv::NORM_INF), 2.0);
  EXPECT_LE(cv::norm(sideAtZero, sideAtFar, cv::NORM_INF), 2.0);
}

namespace {

// Pixels that differ from the white background.
cv::Mat foreground(const cv::Mat& bgr) {
  cv::Mat white;
  cv::inRange(bgr, cv::Scalar(255, 255, 255), cv::Scalar(255, 255, 255), white);
  return white == 0;
}

// The column of world point `p` in a width-pixel image of `camera`.
double columnOf(const Camera& camera, const glm::dvec3& p, int width) {
  const glm::vec4 clip = camera.projection(1.0f) * camera.view() * glm::vec4(glm::vec3(p), 1.0f);
  return (clip.x / clip.w * 0.5 + 0.5) * width;
}

}  // namespace

TEST_F(Cameras, StrayPointsNeitherMoveTheObjectNorShowAsDots) {
  // A sphere of 100,000 points at 0 and 48 strays in two clusters 4 and 5
  // radii to its left, as the Dragon's stray clusters lie: framed by all
  // points, the object would sit right of centre and the strays show as dots.
  EibprSettings s;
  s.width = s.height = 256;
  renderer->setPointCloud(test::sphereWithStrays({}, false));
  const cv::Mat cleanMask = foreground(renderer->render(renderer->defaultCamera(1.0f), s).color);
  renderer->setPointCloud(test::sphereWithStrays());
  const cv::Mat framed = renderer->render(renderer->defaultCamera(1.0f), s).color;
  const cv::Mat mask = foreground(framed);
  cv::imwrite(test::outputDir() + "/strays_framed.png", framed);

  // The default camera frames the object as without the strays. Measured:
  // centroid (127.5, 127.5), area 0.994 of the clean sphere's. Before (the
  // bounding sphere framed) the object sat at column 201 of 256, at a tenth
  // of that area. 1% of the width and 2% of the area leave room for another
  // rasterizer.
  const cv::Moments m = cv::moments(mask, true);
  const cv::Moments clean = cv::moments(cleanMask, true);
  ASSERT_GT(m.m00, 1000.0);
  EXPECT_NEAR(m.m10 / m.m00, 128.0, 2.56);
  EXPECT_NEAR(m.m01 / m.m00, 128.0, 2.56);
  EXPECT_NEAR(m.m00 / clean.m00, 1.0, 0.02);

  // With the strays in view (a camera on the bounding sphere), they are not
  // surface: no pixel left of the object (x < -1.5, halfway to the strays)
  // in pass one's image, nor in the painting (the same as the clean
  // sphere's there, canvas and all). Measured without the island test
  // (topology.frag): 31 such pixels, 1056 differing channels; with it, 0.
  const WorldSphere b = renderer->boundingSphere();
  const Camera all = Camera::framing(b.centre, b.radius, 1.0f);
  const int left = static_cast<int>(columnOf(all, {-1.5, 0.0, 0.0}, s.width));
  ASSERT_GT(left, 40);
  const cv::Rect strayRegion(0, 0, left, s.height);
  const cv::Mat shaded = renderer->render(all, s).color;
  const cv::Mat painted = renderer->renderPainterly(all, s, PainterlySettings{}).color;
  cv::imwrite(test::outputDir() + "/strays_in_view.png", shaded);
  cv::imwrite(test::outputDir() + "/strays_in_view_painted.png", painted);
  EXPECT_EQ(cv::countNonZero(foreground(shaded)(strayRegion)), 0);
  renderer->setPointCloud(test::sphereWithStrays({}, false));
  const cv::Mat cleanPainted = renderer->renderPainterly(all, s, PainterlySettings{}).color;
  cv::Mat differs;
  cv::absdiff(painted(strayRegion), cleanPainted(strayRegion), differs);
  EXPECT_EQ(cv::countNonZero(differs.reshape(1) > 8), 0);
}

TEST(CameraFraming, TheDefaultCameraFramesASphereOfAnySizeAlike) {
  // A radius of 1e-9 was framed as 1e-6 (the cloud a speck in the middle),
  // and a cloud 8e8 across had an eye that validate() refused.
  const Camera unit = Camera::framing(glm::dvec3(0.0), 1.0, 1.0f);
  const double unitDistance = glm::length(unit.eye - unit.target);
  for (const double radius : {1e-9, 1e-3, 1.0, 4e8}) {
    const glm::dvec3 centre(3.0 * radius, -radius, 0.5 * radius);
    const Camera c = Camera::framing(centre, radius, 1.0f);
    const double distance = glm::length(c.eye - c.target);
    EXPECT_NEAR(distance / radius, unitDistance, 1e-4 * unitDistance) << radius;
    EXPECT_GT(c.nearPlane, 0.0f) << radius;
    EXPECT_LT(c.nearPlane, distance - radius) << radius;
    EXPECT_GT(c.farPlane, distance + radius) << radius;
    EXPECT_NO_THROW(c.validate(radius)) << radius;
    EXPECT_NO_THROW(c.validate()) << radius << ": without the scene";
  }
  // One point (radius 0): a unit sphere round it.
  const Camera point = Camera::framing(glm::dvec3(1.0, 2.0, 3.0), 0.0, 1.0f);
  EXPECT_NEAR(glm::length(point.eye - point.target), unitDistance, 1e-5);
  EXPECT_NO_THROW(point.validate(0.0));
}

TEST(CameraFraming, TheEyesReachScalesWithTheScene) {
  Camera c;
  c.target = glm::dvec3(0.0);
  c.eye = glm::dvec3(0.0, 0.0, 1.3e9);
  EXPECT_NO_THROW(c.validate(4e8)) << "a million radii of a cloud 8e8 across";
  try {
    c.validate(1.0);
    FAIL() << "an eye 1.3e9 from a unit scene";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("1.3e+09 from the target; at most 1e+09"),
              std::string::npos)
        << e.what();
  }
  EXPECT_DOUBLE_EQ(Camera::maxEyeDistance(1.0), kMaxCoordinate);
  EXPECT_DOUBLE_EQ(Camera::maxEyeDistance(4e8), 4e14);
  c.eye = glm::dvec3(1e30, 0.0, 0.0);
  EXPECT_THROW(c.validate(), UsageError) << "beyond what any cloud that loads needs";
}

TEST_F(Cameras, TheDefaultCameraOfAHugeCloudRenders) {
  // Points within 4e8 of 0: the default camera 1.3e9 away was refused.
  PointCloud huge = test::sphereWithStrays({}, false);
  for (glm::vec3& p : huge.positions) p *= 4e8f;
  EibprSettings s;
  s.width = s.height = 64;
  renderer->setPointCloud(huge);
  const cv::Mat image = renderer->render(renderer->defaultCamera(1.0f), s).color;
  EXPECT_GT(cv::countNonZero(cv::Mat(image != 255).reshape(1)), 500);
}
