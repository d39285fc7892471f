// Tiled rendering (Renderer::renderTiled): the windows'
// arithmetic (passes/frame_window.h, CPU only), then a tiled frame against
// the same frame in one piece, at a size both can draw: the whole image and
// a narrow band around every seam, where a tile that saw too little of its
// neighbours' clusters or strokes would show; and an image beyond the
// context's render targets.

#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/error.h>
#include <pbpr/renderer.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "gl_fixture.h"
#include "image_compare.h"
#include "passes/frame_window.h"
#include "sys/memory.h"

using namespace pbpr;

TEST(FrameWindow, TheWindowsProjectionMapsItsPartToTheWholeClipSpace) {
  const Camera camera = Camera::framing(glm::dvec3(0.0), 1.0f, 1.5f);
  const glm::mat4 p = camera.withClipPlanesFor(glm::vec3(0.0f), 1.0f).projection(1.5f);
  EXPECT_EQ(windowProjection(p, glm::dvec2(0.0), glm::dvec2(1.0)), p) << "the whole: itself";
  // The part [0.25, 0.75) x [0.5, 1): a point at the part's lower left
  // corner of the image lands at (-1, -1), its upper right at (1, 1).
  const glm::mat4 w = windowProjection(p, {0.25, 0.5}, {0.75, 1.0});
  const glm::mat4 inverse = glm::inverse(p);
  auto through = [&](glm::vec2 ndc) {  // the eye point at depth 3 on the image's ray
    glm::vec4 near = inverse * glm::vec4(ndc, -1.0f, 1.0f);
    glm::vec3 dir = glm::vec3(near) / near.w;
    dir *= 3.0f / -dir.z;
    glm::vec4 clip = w * glm::vec4(dir, 1.0f);
    return glm::vec2(clip) / clip.w;
  };
  const glm::vec2 lo = through({-0.5f, 0.0f}), hi = through({0.5f, 1.0f});
  EXPECT_NEAR(lo.x, -1.0f, 1e-5f);
  EXPECT_NEAR(lo.y, -1.0f, 1e-5f);
  EXPECT_NEAR(hi.x, 1.0f, 1e-5f);
  EXPECT_NEAR(hi.y, 1.0f, 1e-5f);
}

TEST(FrameWindow, TheBufferWindowIsWholeBufferPixelsAMarginWider) {
  // A 1000 x 600 image, its buffer 370 x 222 (s 2.7): a tile's screen at
  // x 400..700 covers buffer x 148..259, with the margin 140..267.
  const FrameWindow w{{1000, 600}, {400, 0}, {300, 600}};
  const BufferWindow b = bufferWindow(w, {370, 222});
  EXPECT_EQ(b.origin.x, 148 - kBufferMargin);
  EXPECT_EQ(b.origin.x + b.size.x, 259 + kBufferMargin);
  EXPECT_EQ(b.origin.y, 0) << "clipped to the buffer";
  EXPECT_EQ(b.size.y, 222);
}

namespace {

// The built-in scene, once per process.
Renderer& sceneRenderer() {
  static Renderer* r = [] {
    auto* renderer = new Renderer(test::glContext());
    renderer->setPointCloud(makeBuiltin("scene"));
    return renderer;
  }();
  return *r;
}

// A cloud too sparse for the style's strokes at 600 x 400: they are drawn
// wider (strokes.h, pixelStrokeWidth), and the margin must follow.
Renderer& sparseRenderer() {
  static Renderer* r = [] {
    auto* renderer = new Renderer(test::glContext());
    DenseSurfaceOptions o;
    o.points = 1000;
    renderer->setPointCloud(makeDenseSurface(o));
    return renderer;
  }();
  return *r;
}

struct Case {
  const char* name;
  bool painterly;
  StrokePlacement placement;
  bool transparent;
  int ssaa;
  bool sparse = false;
};

// PSNR (dB) and the share of pixels differing by more than 8 levels in a
// channel, over the pixels of `a` and `b` (8-bit, same size) where `mask` is set.
struct BandDiff {
  double psnr = 0.0;
  double failingFraction = 0.0;
};
BandDiff diffWhere(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  double squares = 0.0, values = 0.0, pixels = 0.0, failing = 0.0;
  for (int y = 0; y < a.rows; ++y) {
    for (int x = 0; x < a.cols; ++x) {
      if (!mask.at<std::uint8_t>(y, x)) continue;
      int worst = 0;
      for (int c = 0; c < a.channels(); ++c) {
        const int d = a.ptr<std::uint8_t>(y)[x * a.channels() + c] -
                      b.ptr<std::uint8_t>(y)[x * a.channels() + c];
        squares += d * d;
        values += 1.0;
        worst = std::max(worst, std::abs(d));
      }
      pixels += 1.0;
      failing += worst > 8 ? 1.0 : 0.0;
    }
  }
  const double mse = squares / std::max(values, 1.0);
  return {mse > 0.0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : 100.0,
          failing / std::max(pixels, 1.0)};
}

}  // namespace

TEST(TiledRender, EqualsTheFrameInOnePieceAcrossTheSeams) {
  const int width = 600, height = 400, tile = 256;  // 3 x 2 tiles, seams at x 200, 400, y 200
  const Case cases[] = {
      {"normal", false, StrokePlacement::Anchored, false, 1},
      {"anchored", true, StrokePlacement::Anchored, false, 1},
      {"pixels", true, StrokePlacement::Pixels, false, 1},
      {"transparent", true, StrokePlacement::Anchored, true, 1},
      {"anchored-ssaa2", true, StrokePlacement::Anchored, false, 2},
      {"anchored-sparse", true, StrokePlacement::Anchored, false, 1, true},
      {"pixels-sparse", true, StrokePlacement::Pixels, false, 1, true},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Renderer& r = c.sparse ? sparseRenderer() : sceneRenderer();
    EibprSettings e;
    e.width = width;
    e.height = height;
    e.ssaa = c.ssaa;
    e.transparentBackground = c.transparent;
    PainterlySettings p;
    p.placement = c.placement;
    const Camera camera = r.defaultCamera(1.5f);
    const Frame whole = c.painterly ? r.renderPainterly(camera, e, p) : r.render(camera, e);
    const Frame tiled = r.renderTiled(camera, e, c.painterly ? &p : nullptr, TileOptions{tile, {}});
    EXPECT_EQ(tiled.stats.tiles, 6);
    EXPECT_NEAR(tiled.stats.strokeSizePx, whole.stats.strokeSizePx,
                1e-3f * whole.stats.strokeSizePx);
    if (c.sparse) {
      EXPECT_GT(tiled.stats.strokeSizePx, 1.5f * p.strokeSize);
    }
    // The margin reaches as far as the strokes drawn (half the coarse
    // layer's length with its jitter), whichever width they were drawn at.
    if (c.painterly) {
      EXPECT_GE(tiled.stats.tileMargin,
                0.5f * tiled.stats.strokeSizePx * (1.0f + p.sizeJitter) * p.aspect);
    }
    ASSERT_EQ(tiled.color.size(), whole.color.size());
    ASSERT_EQ(tiled.color.type(), whole.color.type());
    // The whole image: the same but for a few pixels where a stroke's
    // depth test or a point's buffer pixel falls the other way by a
    // rounding (the tile's projection is another matrix product).
    // (Measured: 66 to 95 dB, at most 0.004% of the pixels.)
    const test::ImageDiff all = test::diffImages(tiled.color, whole.color, 8);
    EXPECT_GT(all.psnr, 55.0);
    EXPECT_GT(all.ssim, 0.999);
    EXPECT_LT(all.failingFraction, 0.001);
    // The seams, 4 pixels either side: a tile that missed its neighbours'
    // strokes or clusters differs along a seam (a cut stroke, a mesh edge,
    // an edge line). Measured: above 80 dB, no pixel off by more than 8;
    // with a margin of 12 pixels instead of the strokes' reach (about 40
    // here), 36 to 46 dB and 0.4%; with none, 27 dB and 6%.
    cv::Mat band(height, width, CV_8UC1, cv::Scalar(0));
    for (int x : {200, 400}) band(cv::Rect(x - 4, 0, 8, height)).setTo(255);
    band(cv::Rect(0, height - 200 - 4, width, 8)).setTo(255);
    const BandDiff seams = diffWhere(tiled.color, whole.color, band);
    EXPECT_GT(seams.psnr, 60.0);
    EXPECT_LT(seams.failingFraction, 0.001);
    std::cerr << c.name << " (strokes " << tiled.stats.strokeSizePx << " px, margin "
              << tiled.stats.tileMargin << "): " << all.psnr << " dB ("
              << all.failingFraction * 100.0 << "% off by more than 8), at the seams " << seams.psnr
              << " dB (" << seams.failingFraction * 100.0 << "%)\n";
    // Both, to look at.
    const std::string out = test::outputDir() + "/tiles_" + c.name;
    cv::imwrite(out + "_tiled.png", tiled.color);
    cv::imwrite(out + "_whole.png", whole.color);
  }
}

TEST(TiledRender, ImagesBeyondTheRenderTargetsAreTiledByRenderItself) {
  Renderer& r = sceneRenderer();
  EibprSettings e;
  e.width = r.maxUntiledSize() + 300;  // beyond GL_MAX_TEXTURE_SIZE: two tiles at least
  e.height = 40;
  const Camera camera = r.defaultCamera(static_cast<float>(e.width) / e.height);
  const Frame frame = r.render(camera, e);
  EXPECT_EQ(frame.color.cols, e.width);
  EXPECT_EQ(frame.color.rows, e.height);
  EXPECT_GE(frame.stats.tiles, 2);
  EXPECT_THROW(r.readAov(Aov::Depth), Error) << "the targets hold a tile, not the image";
  // The AOVs come stitched when asked for.
  const Frame withDepth = r.renderTiled(camera, e, nullptr, TileOptions{0, {Aov::Depth}});
  ASSERT_EQ(withDepth.aovs.size(), 1u);
  EXPECT_EQ(withDepth.aovs[0].second.size(), frame.color.size());
  EXPECT_EQ(withDepth.aovs[0].second.type(), CV_32FC1);
  double hi = 0.0;
  cv::minMaxLoc(withDepth.aovs[0].second, nullptr, &hi);
  EXPECT_GT(hi, 0.0) << "the scene is in view";
  // A frame in one piece again: readAov reads it.
  e.width = 64;
  r.render(r.defaultCamera(64.0f / 40.0f), e);
  EXPECT_NO_THROW(r.readAov(Aov::Depth));
}

TEST(TiledRender, AnImageThatWouldNotFitInMemoryIsRefused) {
  Renderer& r = sceneRenderer();
  EibprSettings e;
  e.width = kMaxImageSize;
  e.height = kMaxImageSize;
  const double needs = static_cast<double>(e.width) * e.height * 6.0;  // the image and its copy
  if (sys::availableMemoryBytes() == 0 || needs < static_cast<double>(sys::availableMemoryBytes()))
    GTEST_SKIP() << "this machine could hold a " << e.width << " x " << e.height << " image";
  try {
    r.renderTiled(r.defaultCamera(1.0f), e, nullptr);
    FAIL() << "no error";
  } catch (const UsageError&) {
    FAIL() << "a runtime error (exit 1), not a usage error";
  } catch (const Error& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("65536 x 65536"), std::string::npos) << what;
    EXPECT_NE(what.find("memory"), std::string::npos) << what;
  }
}

TEST(TiledRender, ATileSizeBeyondTheImageIsTheImageInOneTile) {
  // 20000 on a 64 x 64 image asked for 35.5 GB (the tile's size, not the
  // image's) and was refused.
  Renderer& r = sceneRenderer();
  EibprSettings e;
  e.width = 64;
  e.height = 48;
  const Camera camera = r.defaultCamera(64.0f / 48.0f);
  const Frame asked = r.renderTiled(camera, e, nullptr, TileOptions{20000, {}});
  EXPECT_EQ(asked.stats.tiles, 1);
  EXPECT_EQ(asked.stats.tileSize, 64) << "the image's larger side";
  const Frame whole = r.renderTiled(camera, e, nullptr, TileOptions{64, {}});
  EXPECT_TRUE(test::identical(asked.color, whole.color));
  EXPECT_NO_THROW(r.renderTiled(camera, e, nullptr, TileOptions{kMaxImageSize, {}}));
}

TEST(TiledRender, ATileSizeBelowTheSmallestSaysSoWithoutBlamingTheStrokes) {
  // --tile-size 1 --effect normal said 'the strokes need a tile margin'.
  Renderer& r = sceneRenderer();
  EibprSettings e;
  e.width = 64;
  e.height = 64;
  try {
    r.renderTiled(r.defaultCamera(1.0f), e, nullptr, TileOptions{1, {}});
    FAIL() << "no error";
  } catch (const UsageError& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("a tile size of 1 is too small: tiles are at least 16 pixels"),
              std::string::npos)
        << what;
    EXPECT_EQ(what.find("strokes"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(r.renderTiled(r.defaultCamera(1.0f), e, nullptr, TileOptions{16, {}}));
}
