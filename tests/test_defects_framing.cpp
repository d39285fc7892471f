// The default framing measured on rendered frames (objectBox of pass one's
// depth): a handful of stray points, near the object or far from it, in one
// cluster or spread all round, neither moves nor shrinks the object's box,
// which the default camera centres and fits to the image's aspect
// (kFramingFill, 0.85 of the image along the axis the box fills first), on a
// sphere, a wide rod and a tall slab. The orbits' framing sphere (the dense
// part's) is the same with and without the strays.

#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/io.h>
#include <pbpr/renderer.h>
#include <pbpr/splats.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "gl_fixture.h"
#include "image_compare.h"
#include "paint_measures.h"
#include "stray_cloud.h"

namespace pbpr::test {
namespace {

// 4:3 frames: the fit follows the image's aspect, not the smaller field.
constexpr int kWidth = 320;
constexpr int kHeight = 240;
// The box's larger side is kFramingFill (0.85) of the image by construction
// (the fit's points are a sample of the dense part); pass one's splats reach
// a pixel or two past the points each side (measured 0.856 to 0.871), and a
// stray's pixels may touch the outline: 0.83 to 0.89, above the issue's 0.8.
constexpr double kFillLow = 0.83;
constexpr double kFillHigh = 0.89;
// Centred within 0.02 of the image (the issue's target); measured within
// 0.013 (0.003 but where a stray cluster's pixels touch the outline).
constexpr double kOffCentre = 0.02;
// With and without the strays, the same eye within 5e-3 of the object's
// radius (measured: under 5e-4 on the shapes, 2e-3 on the bunny, whose own
// specks, small parts of its scans, are left out with the strays and so
// leave its outline) and the same framing sphere within a hundredth of it.
// The box itself can differ where a stray cluster in view touches the
// object's outline in the image: its pixels join the object's part (a
// cluster 1.5 radii left of the sphere and behind it).
constexpr double kSameCamera = 5e-3;
constexpr double kSameSphere = 0.01;

class DefectsFraming : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { renderer = std::make_unique<Renderer>(glContext()); }
  static void TearDownTestSuite() { renderer.reset(); }

  // The object's box in the default camera's frame of `cloud`, the frame
  // written as framing_NAME.png (and the cloud as NAME.ply under
  // $PBPR_FRAMING_CLOUDS, for pbpr-batch to render the same clouds).
  static ObjectBox boxOf(const PointCloud& cloud, const std::string& name, int width = kWidth,
                         int height = kHeight, Camera* used = nullptr) {
    if (const char* dir = std::getenv("PBPR_FRAMING_CLOUDS"))
      writePointCloudPly(std::string(dir) + "/" + name + ".ply", cloud);
    renderer->setPointCloud(cloud);
    EibprSettings s;
    s.width = width;
    s.height = height;
    const Camera camera = renderer->defaultCamera(float(width) / float(height));
    if (used) *used = camera;
    const Frame frame = renderer->render(camera, s);
    cv::imwrite(outputDir() + "/framing_" + name + ".png", frame.color);
    return objectBox(surfaceMask(renderer->readAov(Aov::Depth)));
  }

  static std::unique_ptr<Renderer> renderer;
};

std::unique_ptr<Renderer> DefectsFraming::renderer;

void print(const std::string& name, const ObjectBox& b) {
  std::printf("framing %-22s box %.3f x %.3f (larger %.3f), off centre %+.4f %+.4f\n", name.c_str(),
              b.sideX, b.sideY, b.largerSide(), b.offsetX, b.offsetY);
}

TEST_F(DefectsFraming, StraysNearOrFarNeitherMoveNorShrinkTheObjectsBox) {
  for (const FramingShape shape : {FramingShape::Sphere, FramingShape::Rod, FramingShape::Slab}) {
    FramingCloudOptions o;
    o.layout = StrayLayout::None;
    const PointCloud clean = shapeWithStrays(shape, o);
    const BoundingSphere cleanSphere = clean.framingSphere();
    Camera cleanCamera;
    const ObjectBox cleanBox = boxOf(clean, toString(shape), kWidth, kHeight, &cleanCamera);
    print(toString(shape), cleanBox);
    EXPECT_GE(cleanBox.largerSide(), kFillLow) << toString(shape);
    EXPECT_LE(cleanBox.largerSide(), kFillHigh) << toString(shape);
    EXPECT_LE(cleanBox.offCentre(), kOffCentre) << toString(shape);
    for (const StrayLayout layout : {StrayLayout::Cluster, StrayLayout::Spread}) {
      for (const float radii : {1.2f, 1.5f, 2.0f, 5.0f}) {
        o.layout = layout;
        o.strayRadii = radii;
        const PointCloud cloud = shapeWithStrays(shape, o);
        char name[64];
        std::snprintf(name, sizeof name, "%s_%s_%.1f", toString(shape), toString(layout), radii);
        Camera camera;
        const ObjectBox b = boxOf(cloud, name, kWidth, kHeight, &camera);
        const double moved = glm::length(camera.eye - cleanCamera.eye);
        print(name, b);
        std::printf("framing %-22s camera moved %.2g radii\n", name, moved / cleanSphere.radius);
        EXPECT_LE(b.offCentre(), kOffCentre) << name;
        EXPECT_GE(b.largerSide(), kFillLow) << name;
        EXPECT_LE(b.largerSide(), kFillHigh) << name;
        EXPECT_LE(moved, kSameCamera * cleanSphere.radius) << name;
        // What orbits frame: the same sphere.
        const BoundingSphere f = cloud.framingSphere();
        EXPECT_LE(glm::length(f.centre - cleanSphere.centre), kSameSphere * cleanSphere.radius)
            << name;
        EXPECT_NEAR(f.radius, cleanSphere.radius, kSameSphere * cleanSphere.radius) << name;
      }
    }
  }
}

TEST_F(DefectsFraming, TheBoxFitsTheImagesAspect) {
  // Portrait frames: the wide rod fills the width, the tall slab the height,
  // each centred.
  for (const FramingShape shape : {FramingShape::Sphere, FramingShape::Rod, FramingShape::Slab}) {
    FramingCloudOptions o;
    o.layout = StrayLayout::Spread;
    o.strayRadii = 1.5f;
    const std::string name = std::string(toString(shape)) + "_portrait";
    const ObjectBox b = boxOf(shapeWithStrays(shape, o), name, kHeight, kWidth);
    print(name, b);
    EXPECT_GE(b.largerSide(), kFillLow) << name;
    EXPECT_LE(b.largerSide(), kFillHigh) << name;
    EXPECT_LE(b.offCentre(), kOffCentre) << name;
    if (shape == FramingShape::Rod) {
      EXPECT_GT(b.sideX, b.sideY);
    }
    if (shape == FramingShape::Slab) {
      EXPECT_GT(b.sideY, b.sideX);
    }
  }
}

TEST_F(DefectsFraming, TheBunnyWithTheIssuesStrays) {
  // A scan as the issue found it: 25 strays within the old framing's reach,
  // 11 in a cluster 1.3 radii to one side and 14 spread 1.3 radii behind.
  const std::string data = dataDir();
  if (data.empty()) GTEST_SKIP() << "no PBPR_DATA_DIR";
  const PointCloud scans = loadInputs({data + "/bunny_scans/bun.conf"});
  PointCloud bunny;  // the positions alone, one scan: room for the strays
  bunny.positions = scans.positions;
  bunny.origin = scans.origin;
  bunny.samplingInterval = scans.samplingInterval;
  Camera cleanCamera, camera;
  const ObjectBox clean = boxOf(bunny, "bunny", kWidth, kHeight, &cleanCamera);
  const BoundingSphere sphere = bunny.boundingSphere();
  const glm::vec3 view = -viewDirection(UpAxis::PosY);  // toward the camera
  const glm::vec3 side = glm::normalize(glm::cross(view, glm::vec3(0.0f, 1.0f, 0.0f)));
  for (int i = 0; i < 25; ++i) {
    const float t = float(i) / 25.0f;
    const glm::vec3 d = i < 11
                            ? side + 0.02f * glm::vec3(std::sin(9.0f * t), std::cos(7.0f * t), t)
                            : glm::normalize(-view + 0.5f * glm::vec3(std::sin(40.0f * t),
                                                                      std::cos(40.0f * t), 0.0f));
    bunny.positions.push_back(sphere.centre + 1.3f * sphere.radius * d);
  }
  const ObjectBox b = boxOf(bunny, "bunny_strays", kWidth, kHeight, &camera);
  print("bunny", clean);
  print("bunny_strays", b);
  EXPECT_LE(b.offCentre(), kOffCentre);
  EXPECT_GE(b.largerSide(), kFillLow);
  EXPECT_LE(b.largerSide(), kFillHigh);
  const double moved = glm::length(camera.eye - cleanCamera.eye);
  std::printf("framing bunny_strays           camera moved %.2g radii\n", moved / sphere.radius);
  EXPECT_LE(moved, kSameCamera * sphere.radius);
}

TEST_F(DefectsFraming, ALineSeenEndOnKeepsTheEyeOutsideIt) {
  // Points along the view axis project to one pixel from any distance: the
  // eye stays 1.5 radii behind the centre (kFramingNearestEye), looking at
  // the line.
  PointCloud line;
  for (int i = 0; i < 2000; ++i) line.positions.emplace_back(0.0f, 0.0f, -1.0f + 0.001f * float(i));
  renderer->setPointCloud(line);
  const Camera c = renderer->defaultCamera(1.0f);
  const WorldSphere s = renderer->framingSphere();
  EXPECT_NEAR(glm::length(c.eye - s.centre), 1.5 * s.radius, 1e-3 * s.radius);
  EXPECT_NEAR(c.eye.x, s.centre.x, 1e-6);
  EXPECT_NEAR(c.eye.y, s.centre.y, 1e-6);
  EXPECT_GT(c.eye.z, s.centre.z);
}

TEST(DefectsFramingCost, TheDensePartOfAMillionPoints) {
  // What preparing a cloud spends on its framing, printed: the clean
  // surface (the sample's grid and parts), then with 500 strays (0.05%; a
  // pass over every point as well).
  DenseSurfaceOptions o;
  o.points = 1000000;
  PointCloud c = makeDenseSurface(o);
  auto timed = [](const PointCloud& cloud) {
    const auto start = std::chrono::steady_clock::now();
    const BoundingSphere f = cloud.framingSphere();
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return std::make_pair(f, ms);
  };
  const float allRadius = c.boundingSphere().radius;
  const auto [clean, cleanMs] = timed(c);
  for (int i = 0; i < 500; ++i)
    c.positions.push_back(glm::vec3(-1.5f - 0.001f * float(i % 7), 0.2f, 0.001f * float(i)));
  const auto [withStrays, straysMs] = timed(c);
  std::printf("framing cost: 1M points %.1f ms clean, %.1f ms with 500 strays\n", cleanMs,
              straysMs);
  EXPECT_EQ(clean.radius, allRadius);  // nothing left out
  EXPECT_GT(c.boundingSphere().radius, 1.1f * allRadius);
  EXPECT_NEAR(withStrays.radius, clean.radius, 0.01f * clean.radius);
}

}  // namespace
}  // namespace pbpr::test
