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

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <glm/gtc/constants.hpp>
#include <iostream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "gl_fixture.h"
#include "image_compare.h"
#include "painterly/strokes.h"

using namespace pbpr;
namespace fs = std::filesystem;

namespace {

// llvmpipe is deterministic on one machine; on another CPU or Mesa the
// strokes' edges and the pass-one colours under them may move by a few
// levels, and a stroke or two may appear or vanish at a visibility margin.
const test::ImageTolerance kPaintingTolerance{40, 0.03, 0.90};

// The camera `degrees` around the y axis from the default view (which
// looks down -z), a little from above, framing the cloud.
Camera orbit(const Renderer& r, float degrees, float aspect, float elevation = -0.35f) {
  const float a = glm::radians(degrees);
  const WorldSphere b = r.boundingSphere();
  return Camera::framing(b.centre, b.radius, aspect, 40.0f, {-std::sin(a), elevation, -std::cos(a)})
      .withClipPlanesFor(b.centre, b.radius);
}

Camera turntable(const Renderer& r, int i, int n, float aspect) {
  return orbit(r, 360.0f * static_cast<float>(i) / static_cast<float>(n), aspect);
}

struct Coherence {
  double mean = 0.0;             // warping error, mean over the frame pairs
  double jumps = 0.0;            // share of compared pixels that jumped (WarpingError)
  double plainDifference = 0.0;  // without reprojection, for comparison
};

// The orbit: 8 frames 3 degrees apart, 384 x 384, seed 7; no
// canvas grain (a screen-fixed grain would count against every placement).
constexpr int kOrbitFrames = 8;
constexpr float kOrbitStep = 3.0f;
constexpr int kOrbitSize = 384;

// `camera(i)`: frame i's camera; by default the orbit's.
Coherence measureOrbit(Renderer& r, const EibprSettings& e, const PainterlySettings& p,
                       bool passOneOnly = false,
                       const std::function<Camera(int)>& camera = nullptr) {
  cv::Mat prevColor, prevDepth;
  Camera prevCamera;
  Coherence c;
  for (int i = 0; i < kOrbitFrames; ++i) {
    const Camera cam = camera ? camera(i) : orbit(r, kOrbitStep * static_cast<float>(i), 1.0f);
    const Frame f = passOneOnly ? r.render(cam, e) : r.renderPainterly(cam, e, p);
    const cv::Mat depth = r.readAov(Aov::Depth);
    if (i > 0) {
      const WarpingError w =
          warpingError(prevColor, prevDepth, prevCamera, f.color, depth, cam, 3.0f * f.stats.gamma);
      c.mean += w.meanAbsDiff;
      c.jumps += w.jumpFraction;
      cv::Mat d;
      cv::absdiff(prevColor, f.color, d);
      const cv::Scalar m = cv::mean(d);
      c.plainDifference += (m[0] + m[1] + m[2]) / 3.0;
    }
    prevColor = f.color.clone();
    prevDepth = depth.clone();
    prevCamera = cam;
  }
  const double pairs = kOrbitFrames - 1;
  c.mean /= pairs;
  c.jumps /= pairs;
  c.plainDifference /= pairs;
  return c;
}

EibprSettings orbitSettings(LightMode light = LightMode::Key) {
  EibprSettings e;
  e.width = e.height = kOrbitSize;
  e.light = light;
  return e;
}

PainterlySettings orbitStrokes(StrokePlacement placement = StrokePlacement::Anchored) {
  PainterlySettings p;
  p.seed = 7;
  p.post.canvasGrain = false;
  // The strokes alone: pass one's image painted under them would fill the
  // gaps between the pixel strokes, which swim, with its own steady surface.
  p.underpaint = 0.0f;
  p.placement = placement;
  return p;
}

struct Placements {
  Coherence passOne, anchored, pixels;
};

/// The warping error on the orbit of pass one alone, of anchored and of
/// pixel strokes, printed under `label`.
Placements comparePlacements(Renderer& r, const std::string& label,
                             LightMode light = LightMode::Key) {
  const EibprSettings e = orbitSettings(light);
  Placements m;
  m.passOne = measureOrbit(r, e, orbitStrokes(), true);
  m.anchored = measureOrbit(r, e, orbitStrokes());
  m.pixels = measureOrbit(r, e, orbitStrokes(StrokePlacement::Pixels));
  std::cout << label << " (" << toString(light) << " light), " << kOrbitFrames << "-frame orbit, "
            << kOrbitStep << " deg a step, " << kOrbitSize << " x " << kOrbitSize
            << ": warping error pass one " << m.passOne.mean << ", anchored " << m.anchored.mean
            << ", pixels " << m.pixels.mean << "; anchored / pixels "
            << m.anchored.mean / m.pixels.mean << ", anchored / pass one "
            << m.anchored.mean / m.passOne.mean << "; jumps " << m.anchored.jumps << " vs "
            << m.pixels.jumps << " (plain frame difference " << m.anchored.plainDifference << " vs "
            << m.pixels.plainDifference << ")\n";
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

// A cloud too sparse for the style's 14-pixel strokes at this size (the
// case of a print: builtin:dense:20k at 1024 x 1024 has as few points per
// pixel as the scene at 9933 x 7016): strokes sized in pixels grow until
// the points cover them. The share of pass one's surface under paint
// (alpha over half), measured: anchored 0.905 at the style's 14 pixels,
// 0.968 at the 27 the points cover; pixel strokes 0.642 at 14, 0.954 at 25
// (one a buffer pixel, s = 14). At screen sizes the style's size is kept.
TEST_F(Painterly, StrokesGrowWhereThePointsCannotCoverTheStylesSize) {
  EibprSettings e;
  e.width = e.height = 512;
  PainterlySettings p;
  renderer->renderPainterly(renderer->defaultCamera(1.0f), e, p);
  EXPECT_EQ(renderer->renderPainterly(renderer->defaultCamera(1.0f), e, p).stats.strokeSizePx,
            p.strokeSize)
      << "builtin:scene at 512 x 512 keeps the style's size";

  DenseSurfaceOptions sparse;
  sparse.points = 20000;
  renderer->setPointCloud(makeDenseSurface(sparse));
  e.width = e.height = 1024;
  e.transparentBackground = true;
  p.post.canvasGrain = false;
  p.post.edgeDarkening = false;
  const Camera c = renderer->defaultCamera(1.0f);
  for (StrokePlacement placement : {StrokePlacement::Anchored, StrokePlacement::Pixels}) {
    p.placement = placement;
    const Frame painted = renderer->renderPainterly(c, e, p);
    const cv::Mat surface = renderer->render(c, e).color;  // BGRA: pass one's coverage in alpha
    ASSERT_EQ(painted.color.type(), CV_8UC4);
    cv::Mat paintAlpha, surfaceAlpha;
    cv::extractChannel(painted.color, paintAlpha, 3);
    cv::extractChannel(surface, surfaceAlpha, 3);
    const cv::Mat onSurface = surfaceAlpha > 128;
    const double covered = static_cast<double>(cv::countNonZero((paintAlpha > 128) & onSurface)) /
                           std::max(cv::countNonZero(onSurface), 1);
    std::cout << toString(placement) << " strokes " << painted.stats.strokeSizePx
              << " px wide cover " << covered << " of the surface\n";
    EXPECT_GT(painted.stats.strokeSizePx, 1.5f * p.strokeSize) << toString(placement);
    EXPECT_GT(covered, 0.94) << toString(placement);
  }
}

TEST_F(Painterly, AnchoredStrokesHoldStillPixelStrokesSwim) {
  const Placements m = comparePlacements(*renderer, "builtin:scene");
  // Measured: pass one 3.60, anchored 3.83, pixels 9.00 (the scene's pixel
  // strokes swim less than the bunny's: its surfaces are evenly coloured).
  // Limits with a small margin for another CPU or Mesa.
  EXPECT_LT(m.anchored.mean, 0.5 * m.pixels.mean);
  EXPECT_LT(m.anchored.mean, 1.25 * m.passOne.mean);
}

TEST_F(Painterly, AnchoredStrokesHoldStillOnTheBunny) {
  const std::string conf = test::dataDir().empty() ? "" : test::dataDir() + "/bunny_scans/bun.conf";
  if (conf.empty() || !fs::exists(conf))
    GTEST_SKIP() << "the bunny scans are absent (PBPR_DATA_DIR)";
  renderer->setPointCloud(loadInputs({conf}));
  const Placements m = comparePlacements(*renderer, "bunny");
  // The targets: 0.3 x the pixel strokes', 1.2 x pass one's own.
  // Measured 0.295 and 1.18 (pass one 2.23, anchored 2.62, pixels 8.90;
  // most of the excess over pass one is at the silhouettes, where the edge
  // darkening's line moves with the view). The limits are the targets.
  EXPECT_LT(m.anchored.mean, 0.3 * m.pixels.mean);
  EXPECT_LT(m.anchored.mean, 1.2 * m.passOne.mean);
}

TEST_F(Painterly, TheHeadlightTurnsWithTheCameraTheKeyLightDoesNot) {
  const Coherence key =
      measureOrbit(*renderer, orbitSettings(LightMode::Key), orbitStrokes(), true);
  const Coherence head =
      measureOrbit(*renderer, orbitSettings(LightMode::Headlight), orbitStrokes(), true);
  std::cout << "builtin:scene pass one on the orbit: warping error " << key.mean
            << " under the key light, " << head.mean << " under the headlight\n";
  EXPECT_LT(key.mean, 0.85 * head.mean);
}

TEST_F(Painterly, StrokesFadeRatherThanPop) {
  PainterlySettings fading = orbitStrokes();
  PainterlySettings popping = orbitStrokes();
  popping.fade = 0.0f;
  const EibprSettings e = orbitSettings();
  // A dolly: the camera moves in by 4% a frame, so strokes come in at the
  // density test's margin (an orbit at one distance keeps the same set).
  const Camera start = orbit(*renderer, 20.0f, 1.0f);
  const auto dolly = [&](int i) {
    Camera c = start;
    c.eye = c.target + (c.eye - c.target) * std::pow(0.96, i);
    const WorldSphere b = renderer->boundingSphere();
    return c.withClipPlanesFor(b.centre, b.radius);
  };
  const Coherence a = measureOrbit(*renderer, e, fading, false, dolly);
  const Coherence b = measureOrbit(*renderer, e, popping, false, dolly);
  std::cout << "builtin:scene anchored strokes on a dolly: jumps " << a.jumps << " fading, "
            << b.jumps << " popping; warping error " << a.mean << " vs " << b.mean << "\n";
  // Measured 0.17% against 0.39% of the pixels (warping error 4.8 against
  // 6.5).
  EXPECT_LT(a.jumps, 0.6 * b.jumps);
  EXPECT_LT(a.mean, b.mean);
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

// The anchors the stroke pass submits (strokes.cpp, strokeCandidates): of a
// prefix of the hash order, those whose hash lies below the keep
// probability of their density, in order, with nothing the shader would keep
// left out: the filter only skips anchors the shader would drop, so the
// frames drawn are the same bytes with it as without (the goldens and
// SameSeedSameBytes... hold).
TEST(StrokeCandidates, AreTheAnchorsTheDensityTestCanKeep) {
  const std::size_t n = 20000;
  std::vector<GLuint> ids(n);
  std::vector<float> density(n);
  for (std::size_t i = 0; i < n; ++i) {
    ids[i] = static_cast<GLuint>((i * 7919u) % n);          // some order of its own
    density[i] = 1000.0f * static_cast<float>(1 + i % 50);  // a 50:1 range
  }
  density[ids[3]] = std::numeric_limits<float>::quiet_NaN();  // unknown: kept
  density[ids[5]] = 0.0f;                                     // kept
  const double spacing = 0.04;  // keep 0.016 to 0.78 over the densities
  const float fade = 0.4f;
  const std::uint32_t seed = 7, layer = 1;
  const std::vector<GLuint> kept = strokeCandidates(ids, n, density, spacing, fade, seed, layer);
  std::size_t shaderKeeps = 0, next = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const GLuint id = ids[k];
    // strokes.vert's test, in float as the shader computes it.
    const float s = static_cast<float>(spacing);
    const float keep = 1.0f / (s * s * std::max(density[id], 1e-30f)) / (1.0f - 0.5f * fade);
    const float r = static_cast<float>(strokeHash(id, seed, layer) >> 8u) / 16777216.0f;
    const bool shader = std::isnan(density[id]) || r < keep;
    // In order: the next kept id is this one when it is kept.
    const bool inKept = next < kept.size() && kept[next] == id;
    if (inKept) ++next;
    if (shader) {
      ++shaderKeeps;
      EXPECT_TRUE(inKept) << "anchor " << id << " passes the shader's test but was not submitted";
    }
  }
  EXPECT_EQ(next, kept.size()) << "kept ids out of the prefix's order";
  EXPECT_GE(kept.size(), shaderKeeps);
  EXPECT_LE(kept.size(), shaderKeeps + shaderKeeps / 100 + 2);  // the 0.1% margin only
  EXPECT_LT(kept.size(), n / 3);                                // it does filter
  EXPECT_NE(std::find(kept.begin(), kept.end(), ids[3]), kept.end());
  EXPECT_NE(std::find(kept.begin(), kept.end(), ids[5]), kept.end());
  // No densities: the whole prefix; a prefix shorter than the order.
  EXPECT_EQ(strokeCandidates(ids, 100, {}, spacing, fade, seed, layer),
            std::vector<GLuint>(ids.begin(), ids.begin() + 100));
  EXPECT_EQ(strokeCandidates(ids, n + 5, {}, spacing, fade, seed, layer).size(), n);
}
