// Strokes cover the surface: of pass one's surface, the share the painting
// leaves as canvas (canvasShown: the same frame on a magenta and on a green
// canvas) on the dense cloud, the bunny and builtin:scene at 768 x 768 with
// the default style, with pass one's underpaint and without it (the strokes'
// own cover); and strokes that stay where they are seen: a thin wall in
// front of a differently coloured one, no stroke of the back wall over the
// front, the back wall covered up to the front one's outline.

#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/io.h>
#include <pbpr/painterly.h>
#include <pbpr/point_cloud.h>
#include <pbpr/renderer.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "gl_fixture.h"
#include "image_compare.h"
#include "paint_measures.h"

namespace pbpr::test {
namespace {

namespace fs = std::filesystem;

// The settings canvasShown asks for: grain, edges and saturation off, so
// that strokes are the same bytes on both canvases.
PainterlySettings onCanvas(PainterlySettings p, const float (&canvas)[3]) {
  p.canvas = glm::vec3(canvas[0], canvas[1], canvas[2]);
  p.post.canvasGrain = false;
  p.post.edgeDarkening = false;
  p.post.saturation = 1.0f;
  return p;
}

struct Cover {
  Share canvas;     ///< pass one's surface left as canvas
  cv::Mat depth;    ///< pass one's depth AOV
  cv::Mat magenta;  ///< the painting on the magenta canvas
  cv::Mat green;    ///< ... on the green one
};

// The frame painted on the two canvases; the depth from the second render.
Cover coverOf(Renderer& renderer, const Camera& camera, const EibprSettings& eibpr,
              const PainterlySettings& painterly) {
  Cover c;
  c.magenta = renderer.renderPainterly(camera, eibpr, onCanvas(painterly, kMeasureCanvasA)).color;
  c.green = renderer.renderPainterly(camera, eibpr, onCanvas(painterly, kMeasureCanvasB)).color;
  c.depth = renderer.readAov(Aov::Depth).clone();
  c.canvas = canvasShown(c.magenta, c.green, surfaceMask(c.depth));
  return c;
}

void save(const cv::Mat& image, const std::string& name) {
  const fs::path dir = fs::path(outputDir()) / "defects_cover";
  fs::create_directories(dir);
  cv::imwrite((dir / name).string(), image);
}

class StrokesCover : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { renderer = std::make_unique<Renderer>(glContext()); }
  static void TearDownTestSuite() { renderer.reset(); }

  // The default style and framing at 768 x 768: the canvas shown with the
  // underpaint (the default) and, printed, without it.
  static void measure(const std::string& name, double strokesAloneBound) {
    EibprSettings e;
    e.width = e.height = 768;
    const Camera camera = renderer->defaultCamera(1.0f);
    PainterlySettings p;
    const Cover painted = coverOf(*renderer, camera, e, p);
    p.underpaint = 0.0f;
    const Cover strokes = coverOf(*renderer, camera, e, p);
    save(painted.magenta, name + "_magenta.png");
    save(strokes.magenta, name + "_strokes_alone_magenta.png");
    std::printf(
        "%s at 768: canvas shown %.4f%% (%zu of %zu pixels); strokes alone (underpaint 0) "
        "%.4f%% (%zu)\n",
        name.c_str(), 100.0 * painted.canvas.share, painted.canvas.hits, painted.canvas.pixels,
        100.0 * strokes.canvas.share, strokes.canvas.hits);
    EXPECT_GT(painted.canvas.pixels, 10000u) << "too little surface to measure";
    EXPECT_LE(painted.canvas.share, 0.003);  // the target
    EXPECT_LE(strokes.canvas.share, strokesAloneBound);
  }

  static std::unique_ptr<Renderer> renderer;
};
std::unique_ptr<Renderer> StrokesCover::renderer;

// The strokes' own cover, a guard on the visibility test: measured 1.07%
// on the dense cloud, 0.80% on the bunny and 4.55% on the scene (pass
// one's outline reaches past the outermost strokes there) with the
// default framing's box fit and pass one without the far side's dots
// (which had the finer layer fill the coarse one's gaps on the dense
// cloud); the bounds leave a fifth more. The underpaint covers the rest.
TEST_F(StrokesCover, DenseCloudShowsNoCanvasOnItsSurface) {
  renderer->setPointCloud(makeBuiltin("dense:2M"));
  measure("dense2M", 0.013);
}

TEST_F(StrokesCover, BunnyShowsNoCanvasOnItsSurface) {
  const std::string conf = dataDir().empty() ? "" : dataDir() + "/bunny_scans/bun.conf";
  if (conf.empty() || !fs::exists(conf))
    GTEST_SKIP() << "the bunny scans are absent (PBPR_DATA_DIR)";
  renderer->setPointCloud(loadInputs({conf}));
  measure("bunny", 0.0097);
}

TEST_F(StrokesCover, SceneShowsNoCanvasOnItsSurface) {
  renderer->setPointCloud(makeScannedScene());
  measure("scene", 0.055);
}

// A thin wall (0.3 x 2.4, blue) 0.6 in front of a wall (3 x 3, red), both
// of points 0.01 apart, seen face-on from 6 away at 256 x 256: the strokes
// are 0.23 wide and 0.5 long there, so a stroke of the back wall whose
// centre lies behind the thin one reaches past its outline on both sides.
PointCloud thinWallBeforeWall() {
  PointCloud cloud;
  for (int i = 0; i < 300; ++i)
    for (int j = 0; j < 300; ++j) {
      cloud.positions.emplace_back(-1.5f + 0.01f * (i + 0.5f), -1.5f + 0.01f * (j + 0.5f), 0.0f);
      cloud.colors.emplace_back(200, 40, 30);
    }
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 240; ++j) {
      cloud.positions.emplace_back(-0.15f + 0.01f * (i + 0.5f), -1.2f + 0.01f * (j + 0.5f), 0.6f);
      cloud.colors.emplace_back(30, 60, 200);
    }
  return cloud;
}

// Of the masked pixels, the share where red outweighs blue (sRGB levels):
// the back wall's paint.
Share backWallPaint(const cv::Mat& bgr, const cv::Mat& mask) {
  Share s;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      if (mask.at<std::uint8_t>(y, x) == 0) continue;
      ++s.pixels;
      const cv::Vec3b c = bgr.at<cv::Vec3b>(y, x);
      if (c[2] > c[0] + 20) ++s.hits;
    }
  s.share = s.pixels > 0 ? static_cast<double>(s.hits) / static_cast<double>(s.pixels) : 0.0;
  return s;
}

TEST_F(StrokesCover, NoStrokeOfAWallBehindPaintsOverTheThinWallInFront) {
  renderer->setPointCloud(thinWallBeforeWall());
  EibprSettings e;
  e.width = e.height = 256;
  Camera camera;
  camera.eye = {0.0, 0.0, 6.0};
  camera.target = {0.0, 0.0, 0.0};
  PainterlySettings p;
  p.underpaint = 0.0f;  // the strokes alone, so that a gap shows as canvas
  const Cover c = coverOf(*renderer, camera, e, p);
  // The thin wall's pixels (nearer than 5.7) and, beside its outline, the
  // back wall's within 12 pixels of it.
  const cv::Mat front = (c.depth > 0.0f) & (c.depth < 5.7f);
  cv::Mat near;
  cv::dilate(front, near, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(25, 25)));
  const cv::Mat beside = near & ~front & (c.depth > 5.7f);
  const Share over = backWallPaint(c.magenta, insetMask(front, 1));
  const Share canvasBeside = canvasShown(c.magenta, c.green, beside, 0);
  // The same with a tolerance that lets every stroke through.
  PainterlySettings loose = p;
  loose.depthTolerance = 1000.0f;
  const cv::Mat leaked =
      renderer->renderPainterly(camera, e, onCanvas(loose, kMeasureCanvasA)).color;
  const Share overLoose = backWallPaint(leaked, insetMask(front, 1));
  save(c.magenta, "thin_wall_magenta.png");
  save(leaked, "thin_wall_tolerance_1000_magenta.png");
  std::printf(
      "thin wall: back wall's paint over it %.4f%% (%zu of %zu pixels; %.2f%% with "
      "depth_tolerance 1000); canvas shown beside it %.4f%% (%zu of %zu)\n",
      100.0 * over.share, over.hits, over.pixels, 100.0 * overLoose.share,
      100.0 * canvasBeside.share, canvasBeside.hits, canvasBeside.pixels);
  ASSERT_GT(over.pixels, 2000u) << "the thin wall is not in view";
  EXPECT_EQ(over.hits, 0u);
  EXPECT_GT(overLoose.share, 0.01);  // the measure sees a leak where there is one
  EXPECT_LE(canvasBeside.share, 0.01);
}

}  // namespace
}  // namespace pbpr::test
