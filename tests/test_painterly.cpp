// Pass two measured: determinism, temporal coherence (anchored against
// pixel strokes, by the warping error), golden images of each brush and
// each built-in style.
#include <gtest/gtest.h>
#include <pbpr/brush.h>
#include <pbpr/builtin.h>
#include <pbpr/coherence.h>
#include <pbpr/error.h>
#include <pbpr/io.h>
#include <pbpr/renderer.h>
#include <pbpr/style.h>

#include <filesystem>
#include <glm/gtc/constants.hpp>
#include <opencv2/imgcodecs.hpp>

#include "gl_fixture.h"
#include "image_compare.h"

using namespace pbpr;
namespace fs = std::filesystem;

namespace {

// llvmpipe is deterministic on one machine; on another CPU or Mesa the
// strokes' edges and the pass-one colours under them may move by a few
// levels, and a stroke or two may appear or vanish at a visibility margin.
const test::ImageTolerance kPaintingTolerance{40, 0.03, 0.90};

Camera turntable(const Renderer& r, int i, int n, float aspect, float elevation = -0.35f) {
  const float a = 2.0f * glm::pi<float>() * static_cast<float>(i) / static_cast<float>(n);
  const WorldSphere b = r.boundingSphere();
  return Camera::framing(b.centre, b.radius, aspect, 40.0f, {-std::sin(a), elevation, -std::cos(a)})
      .withClipPlanesFor(b.centre, b.radius);
}

struct Coherence {
  double mean = 0.0;
  double plainDifference = 0.0;  // without reprojection, for comparison
};

Coherence measureTurntable(Renderer& r, EibprSettings e, PainterlySettings p, int frames,
                           bool passOneOnly = false) {
  cv::Mat prevColor, prevDepth;
  Camera prevCamera;
  double sum = 0.0, plain = 0.0;
  int pairs = 0;
  for (int i = 0; i < frames; ++i) {
    const Camera c = turntable(r, i, frames, float(e.width) / float(e.height));
    const Frame f = passOneOnly ? r.render(c, e) : r.renderPainterly(c, e, p);
    const cv::Mat depth = r.readAov(Aov::Depth);
    if (i > 0) {
      const WarpingError w =
          warpingError(prevColor, prevDepth, prevCamera, f.color, depth, c, 3.0f * f.stats.gamma);
      sum += w.meanAbsDiff;
      cv::Mat d;
      cv::absdiff(prevColor, f.color, d);
      const cv::Scalar m = cv::mean(d);
      plain += (m[0] + m[1] + m[2]) / 3.0;
      ++pairs;
    }
    prevColor = f.color.clone();
    prevDepth = depth.clone();
    prevCamera = c;
  }
  return {sum / pairs, plain / pairs};
}

struct Placements {
  Coherence passOne, anchored, pixels;
};

/// The warping error of 36-frame turntables at 256 x 256 of pass one
/// alone, of anchored and of pixel strokes, printed under `label`. No
/// canvas grain: a screen-fixed grain would count against both placements.
Placements comparePlacements(Renderer& r, const std::string& label) {
  EibprSettings e;
  e.width = e.height = 256;
  PainterlySettings p;
  p.post.canvasGrain = false;
  Placements m;
  m.passOne = measureTurntable(r, e, p, 36, true);
  m.anchored = measureTurntable(r, e, p, 36);
  p.placement = StrokePlacement::Pixels;
  m.pixels = measureTurntable(r, e, p, 36);
  const double own = m.passOne.mean;
  std::cout << label << " pass one alone: " << own << "; strokes add " << m.anchored.mean - own
            << " (anchored) and " << m.pixels.mean - own << " (pixels), ratio "
            << (m.anchored.mean - own) / (m.pixels.mean - own) << "\n";
  std::cout << label << ", 36-frame turntable, 256 x 256: warping error anchored "
            << m.anchored.mean << ", pixels " << m.pixels.mean << ", ratio "
            << m.anchored.mean / m.pixels.mean << " (plain frame difference "
            << m.anchored.plainDifference << " vs " << m.pixels.plainDifference << ")\n";
  return m;
}

}  // namespace

class Painterly : public ::testing::Test {
 protected:
  void SetUp() override {
    renderer = std::make_unique<Renderer>(test::glContext());
    renderer->setPointCloud(makeScannedScene());
  }
  std::unique_ptr<Renderer> renderer;
};

TEST_F(Painterly, SameSeedSameBytesOtherSeedOtherPainting) {
  EibprSettings e;
  e.width = e.height = 256;
  PainterlySettings p;
  const Camera c = renderer->defaultCamera(1.0f);
  const cv::Mat a = renderer->renderPainterly(c, e, p).color;
  const cv::Mat b = renderer->renderPainterly(c, e, p).color;
  std::vector<uchar> pa, pb;
  cv::imencode(".png", a, pa);
  cv::imencode(".png", b, pb);
  EXPECT_EQ(pa, pb) << "identical PNG bytes for the same input, settings and seed";
  // No state carries over: another frame in between changes nothing.
  renderer->renderPainterly(turntable(*renderer, 5, 36, 1.0f), e, p);
  EXPECT_EQ(cv::norm(a, renderer->renderPainterly(c, e, p).color, cv::NORM_INF), 0.0);
  p.seed = 2;
  EXPECT_GT(cv::norm(a, renderer->renderPainterly(c, e, p).color, cv::NORM_L1), 0.0);
}

TEST_F(Painterly, ItPaintsOverTheCanvas) {
  EibprSettings e;
  e.width = e.height = 256;
  PainterlySettings p;
  p.post.canvasGrain = false;
  p.post.edgeDarkening = false;
  const Camera c = renderer->defaultCamera(1.0f);
  const cv::Mat shaded = renderer->render(c, e).color;
  const cv::Mat painted = renderer->renderPainterly(c, e, p).color;
  // The corner is canvas, the centre is paint, and the painting is not
  // pass one's image.
  const cv::Vec3b canvas = painted.at<cv::Vec3b>(2, 2);
  EXPECT_NEAR(canvas[2], 0.95 * 255, 2);  // R of the default canvas (BGR order)
  EXPECT_NE(painted.at<cv::Vec3b>(128, 128), canvas);
  const test::ImageDiff d = test::diffImages(painted, shaded, 16);
  EXPECT_GT(d.failingFraction, 0.2) << "strokes change the image";
}

TEST_F(Painterly, AnchoredStrokesHoldStillPixelStrokesSwim) {
  const Placements m = comparePlacements(*renderer, "builtin:scene");
  // Measured 0.77 here (pass one's own headlight shading, which turns with
  // the camera, is 7.8 of the 9.9): the strokes' own share is 0.43 of the
  // pixel strokes'. Both limits with a margin.
  EXPECT_LT(m.anchored.mean, 0.85 * m.pixels.mean);
  EXPECT_LT(m.anchored.mean - m.passOne.mean, 0.6 * (m.pixels.mean - m.passOne.mean));
}

TEST_F(Painterly, AnchoredStrokesHoldStillOnTheBunny) {
  const std::string conf = test::dataDir().empty() ? "" : test::dataDir() + "/bunny_scans/bun.conf";
  if (conf.empty() || !fs::exists(conf))
    GTEST_SKIP() << "the bunny scans are absent (PBPR_DATA_DIR)";
  renderer->setPointCloud(loadInputs({conf}));
  const Placements m = comparePlacements(*renderer, "bunny");
  // Measured 0.86; pass one alone is 12.1 of the 13.4 (its headlight
  // shading of the scans' fine bumps turns with the camera): the strokes'
  // own share is 0.37 of the pixel strokes'. Limits with a margin.
  EXPECT_LT(m.anchored.mean, 0.92 * m.pixels.mean);
  EXPECT_LT(m.anchored.mean - m.passOne.mean, 0.6 * (m.pixels.mean - m.passOne.mean));
}

TEST_F(Painterly, GoldenPerBrush) {
  EibprSettings e;
  e.width = e.height = 256;
  const Camera c = renderer->defaultCamera(1.0f);
  for (const std::string& brush : builtinBrushNames()) {
    PainterlySettings p;
    p.brush = brush;
    const cv::Mat img = renderer->renderPainterly(c, e, p).color;
    cv::imwrite(test::outputDir() + "/painterly_brush_" + brush + ".png", img);
    EXPECT_IMAGE_MATCHES(img, "painterly_brush_" + brush, kPaintingTolerance);
  }
}

TEST_F(Painterly, GoldenPerStyle) {
  for (const std::string& name : builtinStyleNames()) {
    Style style = loadStyle(name);
    style.eibpr.width = style.eibpr.height = 256;
    const Camera c = renderer->defaultCamera(1.0f);
    const cv::Mat img = renderer->renderPainterly(c, style).color;  // the Style overload
    cv::imwrite(test::outputDir() + "/painterly_style_" + name + ".png", img);
    EXPECT_IMAGE_MATCHES(img, "painterly_style_" + name, kPaintingTolerance);
  }
}

TEST_F(Painterly, BadSettingsAreUsageErrors) {
  EibprSettings e;
  e.width = e.height = 32;
  PainterlySettings p;
  p.layers = 4;
  EXPECT_THROW(renderer->renderPainterly(renderer->defaultCamera(1.0f), e, p), UsageError);
  p = PainterlySettings{};
  p.brush = "no-such-brush";
  EXPECT_THROW(renderer->renderPainterly(renderer->defaultCamera(1.0f), e, p), UsageError);
}
