// What the renderer makes of a Gaussian splat capture (pbpr/splats.h): the
// generated scene (tools/splat_scene: a ground, a sphere on it and a ring
// beside it, y down and z forward as captures are, with nearly transparent
// Gaussians and large floaters) read from its 3DGS PLY, its painted
// Gaussians chosen, its up axis found, shown upright by the default camera,
// its Gaussians' normals under NormalMode::File.
#include <gtest/gtest.h>
#include <pbpr/error.h>
#include <pbpr/io.h>
#include <pbpr/renderer.h>
#include <pbpr/splats.h>
#include <pbpr/style.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <glm/gtc/quaternion.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <string>
#include <vector>

#include "angle_stats.h"
#include "gl_fixture.h"
#include "image_compare.h"
#include "splat_scene.h"

using namespace pbpr;
namespace gen = pbpr::splatgen;

namespace {

// The scene written as a 3DGS PLY under the build tree and read back.
PointCloud loadScene(const gen::Scene& scene, const std::string& name) {
  const std::string path = test::outputDir() + "/" + name + ".ply";
  const std::string bytes = gen::write3dgsPly(scene);
  std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
  return loadInput(path);
}

// The scene's Gaussians of one kind alone.
gen::Scene only(const gen::Scene& scene, gen::Kind kind) {
  gen::Scene s = scene;
  s.gaussians.clear();
  for (const gen::Gaussian& g : scene.gaussians)
    if (g.kind == kind) s.gaussians.push_back(g);
  return s;
}

const gen::Scene& generated() {
  static const gen::Scene scene = gen::makeScene();
  return scene;
}

// Pixels of the image (BGR8) whose colour is the sphere's (red-orange),
// the ground's (grey-green) or the ring's (blue): their mean rows.
struct Rows {
  double sphere = 0.0, ground = 0.0, ring = 0.0;
  double groundGreen = 0.0;  ///< the ground pixels' mean green
  int sphereCount = 0, groundCount = 0, ringCount = 0;
};

Rows meanRows(const cv::Mat& bgr) {
  Rows r;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      const int b = p[0], g = p[1], red = p[2];
      if (red > b + 80 && red > g + 20) {
        r.sphere += y;
        ++r.sphereCount;
      } else if (b > red + 60 && b > g + 20) {
        r.ring += y;
        ++r.ringCount;
      } else if (g >= b + 15 && g >= red && red >= b && g < 230) {
        r.ground += y;
        r.groundGreen += g;
        ++r.groundCount;
      }
    }
  if (r.sphereCount) r.sphere /= r.sphereCount;
  if (r.groundCount) {
    r.ground /= r.groundCount;
    r.groundGreen /= r.groundCount;
  }
  if (r.ringCount) r.ring /= r.ringCount;
  return r;
}

EibprSettings small(int side = 160) {
  EibprSettings s;
  s.width = s.height = side;
  return s;
}

}  // namespace

TEST(SplatScenes, TheTransparentGaussiansAndTheFloatersAreTheOnesLeftOut) {
  const gen::Scene& scene = generated();
  const PointCloud cloud = loadScene(scene, "splat_scene");
  ASSERT_EQ(cloud.size(), scene.gaussians.size());
  ASSERT_TRUE(cloud.hasOpacity() && cloud.hasSplats());
  const SplatSelection painted = selectPaintedSplats(cloud, kDefaultMinOpacity);
  std::size_t surface = 0, transparent = 0, floaters = 0;
  for (const gen::Gaussian& g : scene.gaussians) {
    surface += g.kind == gen::Kind::Surface;
    transparent += g.kind == gen::Kind::Transparent;
    floaters += g.kind == gen::Kind::Floater;
  }
  ASSERT_GT(transparent, 0u);
  ASSERT_GT(floaters, 0u);
  EXPECT_EQ(painted.faint, transparent);
  EXPECT_EQ(painted.floaters, floaters);
  // The reader keeps the file's order: the kept indices are the surface
  // Gaussians', every one of them.
  ASSERT_EQ(painted.kept.size(), surface);
  for (std::size_t i : painted.kept) EXPECT_EQ(scene.gaussians[i].kind, gen::Kind::Surface) << i;

  // Without opacities nothing is faint; the floaters go all the same.
  PointCloud opaque = cloud;
  opaque.opacities.clear();
  const SplatSelection big = selectPaintedSplats(opaque, kDefaultMinOpacity);
  EXPECT_EQ(big.faint, 0u);
  EXPECT_EQ(big.floaters, floaters);
  // A cloud that is not a splat scene keeps every point.
  PointCloud plain;
  plain.positions = cloud.positions;
  EXPECT_EQ(selectPaintedSplats(plain, 0.5f).kept.size(), plain.size());
}

TEST(SplatScenes, FloatersNearTheSurfacesAreKept) {
  // A large Gaussian lying on the ground (within twice its size of the
  // surface Gaussians) is part of the scene, however large.
  gen::Scene scene = only(generated(), gen::Kind::Surface);
  gen::Gaussian onGround = scene.gaussians.front();
  onGround.logScale = glm::log(glm::vec3(0.4f, 0.4f, 0.01f));
  scene.gaussians.push_back(onGround);
  const PointCloud cloud = loadScene(scene, "splat_large_on_ground");
  EXPECT_EQ(selectPaintedSplats(cloud, kDefaultMinOpacity).floaters, 0u);
}

TEST(SplatScenes, TheUpAxisOfACaptureIsFoundFromItsSurfaces) {
  const PointCloud cloud = loadScene(generated(), "splat_scene_up");
  EXPECT_EQ(detectUpAxis(cloud), UpAxis::NegY);  // y down, as captures are
  // The same scene turned so that z is up (as nerfstudio exports): +z.
  PointCloud turned = cloud;
  const glm::quat yDownToZUp = glm::angleAxis(glm::radians(-90.0f), glm::vec3(1, 0, 0));
  for (glm::vec3& p : turned.positions) p = yDownToZUp * p;
  for (glm::quat& q : turned.splatRotations) q = yDownToZUp * q;
  EXPECT_EQ(glm::round(yDownToZUp * glm::vec3(0, -1, 0)), glm::vec3(0, 0, 1));
  EXPECT_EQ(detectUpAxis(turned), UpAxis::PosZ);
  // Upside down (y up): +y.
  PointCloud flipped = cloud;
  for (glm::vec3& p : flipped.positions) p.y = -p.y;
  for (glm::quat& q : flipped.splatRotations) q = glm::quat(0, 0, 0, 1) * q;  // half a turn about z
  for (glm::vec3& p : flipped.positions) p.x = -p.x;
  EXPECT_EQ(detectUpAxis(flipped), UpAxis::PosY);
  // A cloud that is not a splat scene: +y, as every default camera had it.
  PointCloud plain;
  plain.positions = cloud.positions;
  EXPECT_EQ(detectUpAxis(plain), UpAxis::PosY);
}

TEST(SplatScenes, UpAxisNames) {
  EXPECT_EQ(parseUpAxis("-y"), UpAxis::NegY);
  EXPECT_EQ(parseUpAxis("z"), UpAxis::PosZ);
  EXPECT_EQ(toString(UpAxis::NegZ), "-z");
  EXPECT_THROW(parseUpAxis("up"), UsageError);
  for (UpAxis a :
       {UpAxis::PosX, UpAxis::NegX, UpAxis::PosY, UpAxis::NegY, UpAxis::PosZ, UpAxis::NegZ}) {
    EXPECT_NEAR(glm::dot(upVector(a), viewDirection(a)), 0.0f, 1e-6f) << toString(a);
    EXPECT_EQ(parseUpAxis(toString(a)), a);
  }
  // The key light follows the axis: +y's light from the upper left, in
  // front, is so for a capture's -y too.
  EXPECT_EQ(turnedToUpAxis(UpAxis::PosY, glm::vec3(-0.4f, 0.5f, 0.77f)),
            glm::vec3(-0.4f, 0.5f, 0.77f));
  EXPECT_EQ(turnedToUpAxis(UpAxis::NegY, glm::vec3(-0.4f, 0.5f, 0.77f)),
            glm::vec3(-0.4f, -0.5f, -0.77f));
  EXPECT_NEAR(glm::dot(turnedToUpAxis(UpAxis::PosZ, glm::vec3(0, 1, 0)), glm::vec3(0, 0, 1)), 1.0f,
              1e-6f);
}

TEST(SplatScenes, TheDefaultCameraShowsACaptureUpright) {
  // The sphere rests on the ground: upright, its pixels lie above the
  // ground's. The camera of +y up (every other cloud's) shows it upside
  // down, the ground above.
  Renderer renderer(test::glContext());
  renderer.setPointCloud(loadScene(generated(), "splat_scene_upright"));
  EXPECT_EQ(renderer.upAxis(), UpAxis::NegY);
  const EibprSettings s = small();
  const Camera camera = renderer.defaultCamera(1.0f);
  EXPECT_GT(glm::dot(camera.up, generated().up), 0.99f);
  const cv::Mat upright = renderer.render(camera, s).color;
  cv::imwrite(test::outputDir() + "/splat_scene_upright.png", upright);
  const Rows r = meanRows(upright);
  ASSERT_GT(r.sphereCount, 100);
  ASSERT_GT(r.groundCount, 100);
  ASSERT_GT(r.ringCount, 100);
  EXPECT_LT(r.sphere + 10.0, r.ground);
  // The key light turned with the up axis: the ground faces it (lit from
  // below, +y's light, it got the fill alone: green 34 of 255 on average).
  EXPECT_GT(r.groundGreen, 60.0);

  const cv::Mat wrong = renderer.render(renderer.defaultCamera(1.0f, UpAxis::PosY), s).color;
  cv::imwrite(test::outputDir() + "/splat_scene_upside_down.png", wrong);
  const Rows w = meanRows(wrong);
  EXPECT_GT(w.sphere, w.ground + 10.0);
}

TEST(SplatScenes, TheMinimumOpacityDecidesWhatIsPainted) {
  // The scene with its transparent Gaussians and floaters paints as its
  // surface Gaussians alone do; at min_opacity 0 the transparent ones
  // (and the floaters, which the floater test alone now drops) paint too.
  Renderer renderer(test::glContext());
  renderer.setPointCloud(loadScene(only(generated(), gen::Kind::Surface), "splat_surface"));
  const Camera camera = renderer.defaultCamera(1.0f);
  Style style;
  style.eibpr = small();
  const cv::Mat surfaceOnly = renderer.renderPainterly(camera, style).color;

  renderer.setPointCloud(loadScene(generated(), "splat_scene_painted"));
  const cv::Mat whole = renderer.renderPainterly(camera, style).color;
  style.eibpr.minOpacity = 0.0f;
  const cv::Mat everything = renderer.renderPainterly(camera, style).color;
  style.eibpr.minOpacity = kDefaultMinOpacity;
  const cv::Mat again = renderer.renderPainterly(camera, style).color;
  cv::imwrite(test::outputDir() + "/splat_scene_painted.png", whole);
  cv::imwrite(test::outputDir() + "/splat_scene_min_opacity_0.png", everything);

  const auto differing = [](const cv::Mat& a, const cv::Mat& b) {
    cv::Mat d;
    cv::absdiff(a, b, d);
    return cv::countNonZero(d.reshape(1) > 24);
  };
  // Same painted points, same strokes: a few pixels of the level of
  // detail's order at most (measured: 0).
  EXPECT_LE(differing(whole, surfaceOnly), whole.total() / 200);
  EXPECT_GT(differing(everything, surfaceOnly), static_cast<int>(whole.total() / 100));
  EXPECT_EQ(differing(again, whole), 0);  // chosen again from the whole scene
}

TEST(SplatScenes, TheMinimumOpacityIsAStyleKey) {
  Style style = styleFromJson(R"({"eibpr": {"min_opacity": 0.5}})", "splats.json");
  EXPECT_FLOAT_EQ(style.eibpr.minOpacity, 0.5f);
  EXPECT_THROW(applyOverrides(style, {"eibpr.min_opacity=1.5"}), UsageError);
  EXPECT_NE(toJson(Style{}).find("\"min_opacity\": 0.25"), std::string::npos);
}

namespace {

// The sphere of the generated scene: its Gaussians' centre and mean
// distance from it (they are the red ones, spread over its whole area).
struct Sphere {
  glm::vec3 centre{0.0f};
  float radius = 0.0f;
};

Sphere sphereOf(const gen::Scene& scene) {
  std::vector<glm::vec3> on;
  for (const gen::Gaussian& g : scene.gaussians)
    if (g.kind == gen::Kind::Surface && g.color().r > 0.7f && g.color().b < 0.3f)
      on.push_back(g.position);
  Sphere s;
  for (const glm::vec3& p : on) s.centre += p / static_cast<float>(on.size());
  for (const glm::vec3& p : on)
    s.radius += glm::length(p - s.centre) / static_cast<float>(on.size());
  return s;
}

// Per pixel of the last frame that shows the sphere (its point within 3%
// of the radius from it), the angle between the normal AOV and the
// sphere's (unsigned: the AOV faces the eye).
test::AngleStats normalError(const Renderer& r, const Camera& camera, const EibprSettings& s,
                             const Sphere& sphere) {
  const cv::Mat normal = r.readAov(Aov::Normal), depth = r.readAov(Aov::Depth);
  const WorldSphere b = r.boundingSphere();
  const Camera cam = camera.withClipPlanesFor(b.centre, b.radius);
  const glm::mat4 view = cam.view(), proj = cam.projection(1.0f), toWorld = glm::inverse(view);
  std::vector<double> angles;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const float d = depth.at<float>(y, x);
      if (d <= 0.0f) continue;
      const glm::vec3 eye = test::eyePointOfPixel(proj, x, y, s.width, s.height, d);
      const glm::vec3 world = glm::vec3(toWorld * glm::vec4(eye, 1.0f));
      if (std::abs(glm::length(world - sphere.centre) - sphere.radius) > 0.03f * sphere.radius)
        continue;
      const cv::Vec3f n = normal.at<cv::Vec3f>(y, x);
      const glm::vec3 shown = glm::vec3(toWorld * glm::vec4(n[0], n[1], n[2], 0.0f));
      if (glm::length(shown) < 0.5f) continue;
      const glm::vec3 truth = world - sphere.centre;
      angles.push_back(std::min(test::angleDeg(shown, truth), test::angleDeg(-shown, truth)));
    }
  return test::angleStats(angles);
}

}  // namespace

TEST(SplatScenes, TheGaussiansNormalsShadeTheSurfaceTheyWereMadeFrom) {
  // NormalMode::File averages the Gaussians' shortest axes (turned toward
  // the eye) over each pixel's neighbourhood: on the sphere of a dense
  // scene the median pixel is within 2 degrees of the sphere's normal.
  gen::SceneOptions dense;
  dense.surfaceGaussians = 40000;  // the sphere 27 spacings in radius (8 at the default 4000)
  const gen::Scene scene = gen::makeScene(dense);
  const Sphere sphere = sphereOf(scene);
  Renderer renderer(test::glContext());
  renderer.setPointCloud(loadScene(scene, "splat_scene_normals"));
  ASSERT_EQ(renderer.origin(), glm::dvec3(0.0));
  EibprSettings s = small(192);
  const Camera camera = renderer.defaultCamera(1.0f);
  s.normals = NormalMode::File;
  renderer.render(camera, s);
  const test::AngleStats file = normalError(renderer, camera, s, sphere);
  s.normals = NormalMode::Pca;
  renderer.render(camera, s);
  const test::AngleStats pca = normalError(renderer, camera, s, sphere);
  std::printf(
      "the sphere's normals from the Gaussians: median %.2f, p95 %.2f degrees over %zu "
      "pixels; PCA: median %.2f, p95 %.2f\n",
      file.median, file.p95, file.pixels, pca.median, pca.p95);
  ASSERT_GT(file.pixels, 1000u);
  EXPECT_LT(file.median, 2.0);
}

namespace {

// The generated scene with its ground in few large Gaussians: one in 8
// kept, its two longer axes sqrt(8) x longer (the same cover), as a
// capture's textureless floor beside detailed objects.
gen::Scene sparseGround() {
  gen::SceneOptions o;
  o.surfaceGaussians = 12000;
  const gen::Scene dense = only(gen::makeScene(o), gen::Kind::Surface);
  gen::Scene s = dense;
  s.gaussians.clear();
  int k = 0;
  for (const gen::Gaussian& g : dense.gaussians) {
    const bool ground = std::abs(glm::dot(g.surfaceNormal, dense.up)) > 0.999f &&
                        std::abs(glm::dot(g.position, dense.up) + 0.5f) < 0.01f;
    if (!ground) {
      s.gaussians.push_back(g);
    } else if (k++ % 8 == 0) {
      gen::Gaussian large = g;
      glm::vec3 scale = g.scale();
      const float thin = std::min(scale.x, std::min(scale.y, scale.z));
      for (int i = 0; i < 3; ++i)
        if (scale[i] != thin) scale[i] *= std::sqrt(8.0f);
      large.logScale = glm::log(scale);
      s.gaussians.push_back(large);
    }
  }
  return s;
}

// The share of the middle of the image (where the ground fills the view
// from above) that is drawn.
double coveredMiddle(const cv::Mat& bgr) {
  const cv::Mat middle = bgr(cv::Rect(bgr.cols / 4, bgr.rows / 4, bgr.cols / 2, bgr.rows / 2));
  cv::Mat white;
  cv::inRange(middle, cv::Scalar(255, 255, 255), cv::Scalar(255, 255, 255), white);
  return 1.0 - static_cast<double>(cv::countNonZero(white)) / static_cast<double>(white.total());
}

}  // namespace

TEST(SplatScenes, LargeGaussiansArePaintedOverTheirFootprint) {
  // The ground's few large Gaussians as points alone are islands in a
  // floor of holes; painted as points over their footprints
  // (spreadLargeSplats) they close it.
  const PointCloud cloud = loadScene(sparseGround(), "splat_sparse_ground");
  PointCloud centres;  // the same points, no longer Gaussians
  centres.positions = cloud.positions;
  centres.colors = cloud.colors;
  Camera above;  // 5.5 above the ground's middle: the ground fills the view
  above.eye = {0.0, -5.0, 4.0};
  above.target = {0.0, 0.5, 4.0};
  above.up = {0.0f, 0.0f, 1.0f};
  const EibprSettings s = small(256);
  Renderer renderer(test::glContext());
  renderer.setPointCloud(centres);
  const cv::Mat islands = renderer.render(above, s).color;
  renderer.setPointCloud(cloud);
  const cv::Mat spread = renderer.render(above, s).color;
  cv::imwrite(test::outputDir() + "/splat_sparse_ground_centres.png", islands);
  cv::imwrite(test::outputDir() + "/splat_sparse_ground_spread.png", spread);
  const double before = coveredMiddle(islands), after = coveredMiddle(spread);
  std::printf("the ground from above: %.1f%% covered by the centres, %.1f%% spread\n",
              100.0 * before, 100.0 * after);
  EXPECT_LT(before, 0.75);
  EXPECT_GT(after, 0.95);
}
