// Dark speckle in pass one (--effect normal): isolated dark dots over a
// random sampling's surface. Their cause: at s near 1 a random sampling
// leaves about a third of the buffer pixels where a surface faces the eye
// without a point of that surface, and there the depth test let the surface
// behind win a pixel (the dots are the far side, shaded by its own normal).
// The resolve fills such a pixel from the nearer surface that encloses it;
// these tests measure the dots, the far side's pixels left inside the
// surface, and that a far surface seen past an outline or through an
// opening still shows.

#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/io.h>
#include <pbpr/renderer.h>
#include <pbpr/style.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "gl_fixture.h"
#include "image_compare.h"
#include "paint_measures.h"

namespace pbpr::test {
namespace {

/// Pass one as `pbpr-batch render INPUT --effect normal` draws it: the
/// default style's settings and framing, at size x size.
struct PassOneFrame {
  cv::Mat color;
  cv::Mat depth;
  FrameStats stats;
};

PassOneFrame renderPassOne(Renderer& renderer, int size) {
  EibprSettings e = loadStyle("default").eibpr;
  e.width = e.height = size;
  PassOneFrame f;
  const Frame frame = renderer.render(renderer.defaultCamera(1.0f), e);
  f.color = frame.color.clone();
  f.depth = renderer.readAov(Aov::Depth).clone();
  f.stats = frame.stats;
  return f;
}

/// Of the surface's pixels at least `inset` inside its outline, the share
/// that shows a surface more than `beyond` (world units) behind the median
/// depth of its 5 x 5 neighbourhood: the far side winning a pixel of the
/// near one.
Share farSideInside(const cv::Mat& depth, float beyond, int inset = 3) {
  const cv::Mat inner = insetMask(surfaceMask(depth), inset);
  cv::Mat hits(depth.size(), CV_8U, cv::Scalar(0));
  std::vector<float> block;
  for (int y = 2; y + 2 < depth.rows; ++y) {
    for (int x = 2; x + 2 < depth.cols; ++x) {
      if (inner.at<std::uint8_t>(y, x) == 0) continue;
      block.clear();
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) block.push_back(depth.at<float>(y + dy, x + dx));
      std::nth_element(block.begin(), block.begin() + 12, block.end());
      if (depth.at<float>(y, x) > block[12] + beyond) hits.at<std::uint8_t>(y, x) = 255;
    }
  }
  Share s;
  s.pixels = static_cast<std::size_t>(cv::countNonZero(inner));
  s.hits = static_cast<std::size_t>(cv::countNonZero(hits & inner));
  s.share = s.pixels > 0 ? static_cast<double>(s.hits) / static_cast<double>(s.pixels) : 0.0;
  return s;
}

void printShare(const char* what, const Share& s) {
  std::printf("%s: %.4f%% (%zu of %zu pixels)\n", what, 100.0 * s.share, s.hits, s.pixels);
}

std::string dataPath(const std::string& rel) {
  const std::string d = dataDir();
  return d.empty() ? std::string() : (std::filesystem::path(d) / rel).string();
}

}  // namespace

class PassOneSpeckle : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    renderer = new Renderer(glContext());
    DenseSurfaceOptions o;
    o.points = 2000000;
    renderer->setPointCloud(makeDenseSurface(o));
    dense = new PassOneFrame(renderPassOne(*renderer, 768));
    cv::imwrite(outputDir() + "/speckle_dense_normal.png", dense->color);
  }
  static void TearDownTestSuite() {
    delete dense;
    delete renderer;
    dense = nullptr;
    renderer = nullptr;
  }
  static Renderer* renderer;
  static PassOneFrame* dense;
};
Renderer* PassOneSpeckle::renderer = nullptr;
PassOneFrame* PassOneSpeckle::dense = nullptr;

TEST_F(PassOneSpeckle, TheDenseCloudHasNoDarkDots) {
  const Share dark = speckle(dense->color, surfaceMask(dense->depth), Speckle::Dark);
  std::printf("builtin:dense:2M at 768, s %.3f (buffer %d x %d), gamma %.5f\n",
              dense->stats.bufferRatio, dense->stats.bufferWidth, dense->stats.bufferHeight,
              dense->stats.gamma);
  printShare("pass one dark speckle", dark);
  // The target; 1.35% where the far side wins the empty pixels (no fill).
  EXPECT_LE(dark.share, 0.0015);
}

TEST_F(PassOneSpeckle, TheFarSideWinsNoPixelInsideTheSurface) {
  // The cause, measured on the depth: the far side of builtin:dense lies
  // about 2 behind its near side; anything 0.5 behind its neighbourhood's
  // median is the far side seen through the near one.
  const Share far = farSideInside(dense->depth, 0.5f);
  printShare("builtin:dense:2M far side inside the surface", far);
  // 1.68% where the far side wins the empty pixels (no fill: almost every
  // dot); the few left (0.10% with the default framing's box fit) lie
  // where a run of empty pixels is longer than the fill's reach in some
  // direction.
  EXPECT_LE(far.share, 0.0015);
}

TEST_F(PassOneSpeckle, NoWorseOnTheBunnyAndTheScene) {
  const std::string conf = dataPath("bunny_scans/bun.conf");
  // A separate renderer: the suite's keeps the dense cloud.
  Renderer other(glContext());
  other.setPointCloud(makeScannedScene());
  const PassOneFrame scene = renderPassOne(other, 768);
  const Share sceneDark = speckle(scene.color, surfaceMask(scene.depth), Speckle::Dark);
  printShare("builtin:scene at 768 pass one dark speckle", sceneDark);
  EXPECT_LE(sceneDark.share, 0.0034);  // 0.340% without the fill, 0.334% with it
  if (conf.empty() || !std::filesystem::exists(conf))
    GTEST_SKIP() << "the bunny scans are absent (PBPR_DATA_DIR=" PBPR_TEST_DATA_DIR ")";
  other.setPointCloud(loadInputs({conf}));
  const PassOneFrame bunny = renderPassOne(other, 768);
  const Share bunnyDark = speckle(bunny.color, surfaceMask(bunny.depth), Speckle::Dark);
  printShare("bunny at 768 pass one dark speckle", bunnyDark);
  EXPECT_LE(bunnyDark.share, 0.0014);  // 0.137% with and without the fill (no pixel moves)
}

namespace {

/// A plate 2 x 2 at z = 0 sampled at random (about one point per buffer
/// pixel at the test's s = 1: the empty pixels of a random sampling), with
/// openings cut out, in front of a wall 2.4 x 2.4 at z = -1 sampled on a fine
/// grid; seen from (0, 0, 4). The plate is red, the wall blue.
struct Opening {
  float x0, y0, x1, y1;
  bool contains(float x, float y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};
constexpr int kSize = 256;
constexpr float kFov = 40.0f;
// A screen pixel on the plate (depth 4) and on the wall (depth 5).
const float kPlatePixel = 2.0f * 4.0f * std::tan(glm::radians(kFov * 0.5f)) / kSize;
constexpr float kPlateHalf = 1.0f;

PointCloud plateBeforeAWall(const std::vector<Opening>& openings) {
  PointCloud cloud;
  std::mt19937 random(29);
  std::uniform_real_distribution<float> unit(-kPlateHalf, kPlateHalf);
  const auto plateCount =
      static_cast<int>(4.0f * kPlateHalf * kPlateHalf / (kPlatePixel * kPlatePixel));
  for (int i = 0; i < plateCount; ++i) {
    const float x = unit(random), y = unit(random);
    if (std::any_of(openings.begin(), openings.end(),
                    [&](const Opening& o) { return o.contains(x, y); }))
      continue;
    cloud.positions.emplace_back(x, y, 0.0f);
    cloud.colors.emplace_back(220, 40, 40);
  }
  const float wallStep = 0.006f;  // 0.4 of the wall's screen pixel
  for (float y = -2.0f; y <= 2.0f; y += wallStep) {
    for (float x = -2.0f; x <= 2.0f; x += wallStep) {
      cloud.positions.emplace_back(x, y, -1.0f);
      cloud.colors.emplace_back(40, 40, 220);
    }
  }
  return cloud;
}

/// The pixel whose centre looks at (x, y) on the plate (z = 0).
cv::Point platePixel(float x, float y) {
  return {static_cast<int>(std::floor(kSize * 0.5f + x / kPlatePixel)),
          static_cast<int>(std::floor(kSize * 0.5f - y / kPlatePixel))};
}

/// Of the pixels of the plate's rectangle [x0, x1) x [y0, y1) inset by
/// `inset` pixels, how many show the wall (depth beyond 4.5) and how many
/// there are.
std::pair<int, int> wallPixels(const cv::Mat& depth, const Opening& r, int inset) {
  const cv::Point a = platePixel(r.x0, r.y1), b = platePixel(r.x1, r.y0);
  int wall = 0, all = 0;
  for (int y = a.y + inset; y < b.y - inset; ++y) {
    for (int x = a.x + inset; x < b.x - inset; ++x) {
      ++all;
      if (depth.at<float>(y, x) > 4.5f) ++wall;
    }
  }
  return {wall, all};
}

}  // namespace

TEST(PassOneGaps, TheWallShowsThroughOpeningsAndPastTheOutlineNotThroughTheSampling) {
  // Openings in pixels: a slit 3 wide and 60 long, a window 14 x 14, and
  // the plate's outline with a notch 20 x 20 cut from its corner (its
  // concave corner's tip).
  const float p = kPlatePixel;
  const Opening slit{0.3f, -0.6f, 0.3f + 3.0f * p, 0.1f};
  const Opening window{-0.6f, -0.3f, -0.6f + 14.0f * p, -0.3f + 14.0f * p};
  const Opening notch{kPlateHalf - 20.0f * p, kPlateHalf - 20.0f * p, kPlateHalf, kPlateHalf};
  Renderer renderer(glContext());
  renderer.setPointCloud(plateBeforeAWall({slit, window, notch}));
  EibprSettings e = loadStyle("default").eibpr;
  e.width = e.height = kSize;
  e.bufferRatio = 1.0f;  // a buffer pixel a screen pixel: about one plate point each
  e.gamma = 0.05f;
  Camera camera;
  camera.eye = {0.0, 0.0, 4.0};
  camera.target = {0.0, 0.0, 0.0};
  camera.fovYDegrees = kFov;
  const Frame frame = renderer.render(camera, e);
  const cv::Mat depth = renderer.readAov(Aov::Depth);
  cv::imwrite(outputDir() + "/speckle_plate_before_wall.png", frame.color);

  // The plate's interior away from every opening: the plate, never the wall.
  int wallOnPlate = 0, plate = 0;
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const float wx = (x + 0.5f - kSize * 0.5f) * p, wy = (kSize * 0.5f - y - 0.5f) * p;
      const float margin = 6.0f * p;
      auto near = [&](const Opening& o) {
        return wx > o.x0 - margin && wx < o.x1 + margin && wy > o.y0 - margin && wy < o.y1 + margin;
      };
      if (std::abs(wx) > kPlateHalf - margin || std::abs(wy) > kPlateHalf - margin) continue;
      if (near(slit) || near(window) || near(notch)) continue;
      ++plate;
      if (depth.at<float>(y, x) > 4.5f) ++wallOnPlate;
    }
  }
  const auto [slitWall, slitAll] = wallPixels(depth, slit, 0);
  const auto [windowWall, windowAll] = wallPixels(depth, window, 2);
  const auto [notchWall, notchAll] = wallPixels(depth, notch, 2);
  std::printf(
      "plate before a wall (s 1, %d x %d): the wall on %d of %d plate pixels; through "
      "the 3-pixel slit %d of %d, the 14-pixel window %d of %d, the notch %d of %d\n",
      kSize, kSize, wallOnPlate, plate, slitWall, slitAll, windowWall, windowAll, notchWall,
      notchAll);
  EXPECT_GT(plate, 20000);  // of the plate's 176 x 176
  // A third of the plate's pixels have no plate point (e^-1 of them), in
  // runs: the wall wins 7.3% of the interior's pixels without the fill, 0.63%
  // with it (where a run of empty pixels longer than the fill's reach of 4
  // left a ray without the plate, and no splat covered it).
  EXPECT_LE(wallOnPlate, plate / 100);
  // Openings larger than the sampling's gaps show the wall. The slit's
  // middle column at least, its sides may be covered by the plate's edge
  // splats.
  EXPECT_GE(slitWall, slitAll / 3);
  EXPECT_EQ(windowWall, windowAll);
  EXPECT_EQ(notchWall, notchAll);
}

}  // namespace pbpr::test
