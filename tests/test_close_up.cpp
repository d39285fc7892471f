// A camera that comes close. On a dolly from the default distance to a
// quarter of it, pass one's surface stays closed (the last frame has no
// more holes inside the object than the first) and the level of detail
// adds no popping (jumps between frames beyond those of every point drawn);
// strokes near the eye stay strokes: an anchored stroke far nearer than the
// frame's reference depth grows at most kMaxNearStrokeGrowth times its
// width there.

#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/coherence.h>
#include <pbpr/painterly.h>
#include <pbpr/point_cloud.h>
#include <pbpr/renderer.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "gl_fixture.h"
#include "painterly/strokes.h"

using namespace pbpr;

namespace {

struct Holes {
  int count = 0;   ///< components
  int pixels = 0;  ///< their area
};

// Holes inside the object in pass one's depth (CV_32FC1, 0 background):
// pixels that see the background or a surface more than 15% farther than
// the surface around them (a grey closing of the nearness 1 / depth over a
// 9 x 9 square, which fills what is narrower than that and keeps a
// silhouette's step), in 4-connected components that do not touch the
// image's border. A hole in a close-up is the plate or the background
// showing through the vase.
Holes holesInside(const cv::Mat& depth, cv::Mat* mask = nullptr) {
  cv::Mat nearness(depth.size(), CV_32F);
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      const float d = depth.at<float>(y, x);
      nearness.at<float>(y, x) = d > 0.0f ? 1.0f / d : 0.0f;
    }
  cv::Mat closed;
  cv::morphologyEx(nearness, closed, cv::MORPH_CLOSE,
                   cv::getStructuringElement(cv::MORPH_RECT, {9, 9}));
  const cv::Mat candidates = closed > 1.15f * nearness;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(candidates, labels, stats, centroids, 4);
  Holes h;
  if (mask) *mask = cv::Mat::zeros(depth.size(), CV_8U);
  for (int i = 1; i < n; ++i) {
    const int x = stats.at<int>(i, cv::CC_STAT_LEFT), y = stats.at<int>(i, cv::CC_STAT_TOP);
    const int w = stats.at<int>(i, cv::CC_STAT_WIDTH), hh = stats.at<int>(i, cv::CC_STAT_HEIGHT);
    if (x == 0 || y == 0 || x + w == depth.cols || y + hh == depth.rows) continue;
    ++h.count;
    h.pixels += stats.at<int>(i, cv::CC_STAT_AREA);
    if (mask) mask->setTo(255, labels == i);
  }
  return h;
}

// Frame k of n of the dolly from the default distance to a quarter of it,
// toward the framing sphere's centre along (0, 0.35, 1).
Camera dollyFrame(const Renderer& renderer, int k, int n) {
  const WorldSphere sphere = renderer.framingSphere();
  const double distance = glm::length(renderer.defaultCamera(1.0f).eye - sphere.centre);
  Camera c;
  c.target = sphere.centre;
  c.eye = sphere.centre + glm::normalize(glm::dvec3(0.0, 0.35, 1.0)) * distance *
                              (1.0 - 0.75 * static_cast<double>(k) / (n - 1));
  return c;
}

std::filesystem::path outputDir() {
  const std::filesystem::path dir = std::filesystem::path(PBPR_TEST_BINARY_DIR) / "close_up";
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace

class CloseUp : public ::testing::Test {
 protected:
  void SetUp() override { renderer = std::make_unique<Renderer>(test::glContext()); }
  std::unique_ptr<Renderer> renderer;
};

TEST_F(CloseUp, TheDollysLastFrameHasNoMoreHolesInsideTheObjectThanItsFirst) {
  // builtin:scene from the default distance to a quarter of it, where the
  // vase fills the frame. A close-up's buffer is coarse (s follows the
  // sampling interval's screen size), and the point budget must still
  // leave each of its pixels the points of every surface layer it sees.
  renderer->setPointCloud(makeScannedScene());
  EibprSettings s;
  s.width = s.height = 256;
  Holes first, last;
  for (int k : {0, 7}) {
    renderer->render(dollyFrame(*renderer, k, 8), s);
    cv::Mat mask;
    const Holes h = holesInside(renderer->readAov(Aov::Depth), &mask);
    cv::imwrite((outputDir() / ("dolly_holes_" + std::to_string(k) + ".png")).string(), mask);
    std::printf("dolly frame %d: %d holes, %d pixels\n", k, h.count, h.pixels);
    (k == 0 ? first : last) = h;
  }
  EXPECT_LE(last.pixels, first.pixels);
  EXPECT_LE(last.count, first.count);
}

TEST_F(CloseUp, TheLevelOfDetailAddsNoPoppingOnADolly) {
  // Pass one at the default level of detail and with every point (on the
  // same s and gamma, so that only the points differ), along the dolly into
  // the scene's scans; pbpr-bench --popping-frames measures the same.
  renderer->setPointCloud(makeScannedScene());
  EibprSettings lod;
  lod.width = lod.height = 128;
  EibprSettings all = lod;
  all.pointBudget = 0;
  all.lodPointsPerPixel = 0.0f;
  const WorldSphere sphere = renderer->boundingSphere();
  cv::Mat prev[2][2];
  Camera prevCamera;
  double largest = 0.0;
  const int frames = 6;
  for (int k = 0; k < frames; ++k) {
    const Camera c = dollyFrame(*renderer, k, frames);
    const Camera warped = c.withClipPlanesFor(sphere.centre, sphere.radius);
    double jump[2] = {0.0, 0.0};
    for (int i = 0; i < 2; ++i) {
      const Frame f = renderer->render(c, i == 0 ? lod : all);
      if (i == 0) {
        all.bufferRatio = f.stats.bufferRatio;
        all.gamma = f.stats.gamma;
      }
      const cv::Mat depth = renderer->readAov(Aov::Depth).clone();
      if (k > 0)
        jump[i] = warpingError(prev[i][0], prev[i][1], prevCamera, f.color, depth, warped,
                               3.0f * f.stats.gamma)
                      .jumpFraction;
      prev[i][0] = f.color.clone();
      prev[i][1] = depth;
    }
    prevCamera = warped;
    if (k == 0) continue;
    std::printf("dolly frames %d-%d: jumps %.5f with the LOD, %.5f with every point\n", k - 1, k,
                jump[0], jump[1]);
    largest = std::max(largest, jump[0] - jump[1]);
  }
  // A chunk's points enter as a prefix that grows with the approach: no
  // step. A loose bound, well above the noise of the two samplings.
  EXPECT_LT(largest, 0.005);
}

TEST_F(CloseUp, TheBufferOfADenseCloudRefinesBySmallStepsOnADolly) {
  // builtin:dense:1M at 128 x 128: from the default distance the LOD keeps
  // about a third of the points in view, nearer more. Its least s follows
  // that share (2 at a quarter, 1 at a half): a switch at a half stepped s
  // from 2 to 1 between two frames, the whole image's buffer at once.
  renderer->setPointCloud(makeBuiltin("dense:1M"));
  EibprSettings s;
  s.width = s.height = 128;
  double largest = 0.0, previous = 0.0;
  for (int k = 0; k < 12; ++k) {
    const double ratio = renderer->render(dollyFrame(*renderer, k, 12), s).stats.bufferRatio;
    if (k > 0) largest = std::max(largest, std::abs(std::log(ratio / previous)));
    previous = ratio;
  }
  std::printf("s moves by at most %.1f%% a frame\n", 100.0 * (std::exp(largest) - 1.0));
  EXPECT_LT(std::exp(largest), 1.35);
}

namespace {

// A wall (8 x 8 at z = 0, 160,000 points) and a patch in front of it (1.4
// x 1.4 at z = 8.5, 40,000 points) that hides it from the camera at z =
// 10. The eye is inside the bounding sphere, so the reference depth is the
// median depth of the points in view: the wall's, 10. On the patch, 1.5
// from the eye, world-sized strokes would be 6.7 times as wide.
PointCloud wallAndNearPatch() {
  PointCloud cloud;
  for (int i = 0; i < 400; ++i)
    for (int j = 0; j < 400; ++j)
      cloud.positions.emplace_back(-4.0f + 8.0f * (i + 0.5f) / 400.0f,
                                   -4.0f + 8.0f * (j + 0.5f) / 400.0f, 0.0f);
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j)
      cloud.positions.emplace_back(-0.7f + 1.4f * (i + 0.5f) / 200.0f,
                                   -0.7f + 1.4f * (j + 0.5f) / 200.0f, 8.5f);
  return cloud;
}

// The pieces of paint (non-white, 8-connected): their areas in pixels,
// from the smallest.
std::vector<int> paintedPieces(const cv::Mat& bgr) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  const cv::Mat paint = grey < 250;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(paint, labels, stats, centroids, 8);
  std::vector<int> areas;
  for (int i = 1; i < n; ++i) areas.push_back(stats.at<int>(i, cv::CC_STAT_AREA));
  std::sort(areas.begin(), areas.end());
  return areas;
}

}  // namespace

TEST_F(CloseUp, StrokesNearTheEyeGrowAtMostTwiceTheirWidthAtTheReferenceDepth) {
  renderer->setPointCloud(wallAndNearPatch());
  EibprSettings s;
  s.width = s.height = 192;
  Camera c;
  c.eye = {0.0, 0.0, 10.0};
  c.target = {0.0, 0.0, 0.0};
  // One layer of square strokes spaced 2.5 widths apart, without jitter,
  // edges, grain or underpaint, on a white canvas: each stroke is a piece of paint of
  // its own, at most width x width pixels.
  PainterlySettings p;
  p.layers = 1;
  p.spacing = 2.5f;
  p.aspect = 1.0f;
  p.sizeJitter = 0.0f;
  p.angleJitter = 0.0f;
  p.fade = 0.0f;
  p.canvas = glm::vec3(1.0f);
  p.underpaint = 0.0f;  // the strokes alone on the canvas
  p.post.canvasGrain = false;
  p.post.edgeDarkening = false;
  const Frame f = renderer->renderPainterly(c, s, p);
  cv::imwrite((outputDir() / "near_patch.png").string(), f.color);
  // Strokes that touch make one piece: the median piece is one stroke.
  const std::vector<int> pieces = paintedPieces(f.color);
  ASSERT_GE(pieces.size(), 3u) << "too few strokes to measure";
  const int median = pieces[pieces.size() / 2];
  const double width = p.strokeSize * kMaxNearStrokeGrowth;
  const double bound = 1.5 * width * width;  // the brush's square, and room for its edge
  std::printf(
      "strokes %.0f px wide at the reference depth; near the eye %zu pieces of paint, "
      "the median %d px (bound %.0f)\n",
      p.strokeSize, pieces.size(), median, bound);
  EXPECT_LE(median, bound);
}

TEST_F(CloseUp, StrokesOverSparseAnchorsAreCappedAndPaintedOverPassOne) {
  // A wall of 40 x 40 points 0.1 apart, seen from 0.6 away at 256 x 256:
  // the anchors lie about 35 pixels apart, and strokes that cover them
  // alone would be screen-sized smears (about 80 pixels wide). The coarse
  // layer keeps an eighth of the image, 32 pixels, with pass one's image
  // under it.
  PointCloud wall;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j)
      wall.positions.emplace_back(0.1f * i - 2.0f, 0.1f * j - 2.0f, 0.0f);
  renderer->setPointCloud(wall);
  EibprSettings s;
  s.width = s.height = 256;
  Camera c;
  c.eye = {0.0, 0.0, 0.6};
  c.target = {0.0, 0.0, 0.0};
  PainterlySettings p;
  p.canvas = glm::vec3(1.0f);
  p.post.canvasGrain = false;
  const Frame f = renderer->renderPainterly(c, s, p);
  cv::imwrite((outputDir() / "sparse_wall.png").string(), f.color);
  cv::Mat grey;
  cv::cvtColor(f.color, grey, cv::COLOR_BGR2GRAY);
  const double painted = cv::countNonZero(grey < 245) / static_cast<double>(grey.total());
  std::printf("coarse strokes %.1f px wide, %.3f of the image painted\n", f.stats.strokeSizePx,
              painted);
  EXPECT_LE(f.stats.strokeSizePx, 256.0f * kMaxCoarseShare + 0.01f);
  // The wall fills the view: no canvas between strokes but in the
  // star-shaped gaps pass one's splats leave between the points of its
  // 2 x 2 buffer (s = 128), where there is no surface to paint: 8% of the
  // image (0.92 painted; the edge line outlined them, which counted 0.97).
  EXPECT_GT(painted, 0.9);
}

TEST(CoarseWidth, CappedAtAShareOfTheImageWithAnUnderpaintThatComesInByDegrees) {
  // Below the cap nothing changes; above it the width stays at the cap and
  // the underpaint grows from 0 to 1 at twice the cap.
  EXPECT_EQ(cappedCoarseWidth(20.0f, 14.0f, 512).widthPx, 20.0f);
  EXPECT_EQ(cappedCoarseWidth(20.0f, 14.0f, 512).underpaint, 0.0f);
  EXPECT_EQ(cappedCoarseWidth(64.0f, 14.0f, 512).underpaint, 0.0f);
  EXPECT_FLOAT_EQ(cappedCoarseWidth(96.0f, 14.0f, 512).widthPx, 64.0f);
  EXPECT_FLOAT_EQ(cappedCoarseWidth(96.0f, 14.0f, 512).underpaint, 0.5f);
  EXPECT_FLOAT_EQ(cappedCoarseWidth(400.0f, 14.0f, 512).underpaint, 1.0f);
  // A style wider than the cap keeps its own width.
  EXPECT_FLOAT_EQ(cappedCoarseWidth(40.0f, 30.0f, 96).widthPx, 30.0f);
}
