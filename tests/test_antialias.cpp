// Antialiasing and colour (EibprSettings::ssaa, linear light): supersampled
// edges take intermediate values and lose their stair steps, the AOVs keep
// one sample per pixel, blending is in linear light, pixel sizes stay
// output pixels, and the settings, the style key and the limits.
#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/error.h>
#include <pbpr/renderer.h>
#include <pbpr/style.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "gl_fixture.h"
#include "image_compare.h"

using namespace pbpr;
namespace fs = std::filesystem;

namespace {

double srgbToLinear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// A sphere without scan colour, lit flat black (ambient 1 times a black
// material) on white: at ssaa 1 every pixel is 0 or 255, so whatever lies
// between comes from the supersampling.
PointCloud blackSphere() {
  PointCloud c = makeSphere(200000, 1.0f);
  c.colors.clear();
  c.name = "black sphere";
  return c;
}

EibprSettings flatBlack(int ssaa) {
  EibprSettings e;
  e.width = e.height = 256;
  e.ssaa = ssaa;
  e.materialColor = glm::vec3(0.0f);
  e.background = glm::vec3(1.0f);
  e.ambient = 1.0f;
  e.diffuse = 0.0f;
  e.specular = 0.0f;
  return e;
}

struct EdgeMeasure {
  int intermediate = 0;    ///< pixels strictly between surface (0) and background (255)
  double stairStep = 0.0;  ///< mean |second difference| of the rows' edge positions, pixels
  int rows = 0;            ///< rows measured
};

// The silhouette of a dark disc on white. Each row's left and right edge
// positions are taken from coverage (1 - linear light, the area the disc
// covers in each pixel), so that an antialiased edge gives its sub-pixel
// position and an aliased one whole pixels; along a smooth outline the
// second difference of the positions is small, a stair step makes it jump.
EdgeMeasure measureEdges(const cv::Mat& bgr) {
  cv::Mat gray;
  cv::extractChannel(bgr, gray, 0);
  EdgeMeasure m;
  m.intermediate = cv::countNonZero((gray > 8) & (gray < 247));
  std::vector<double> left, right;
  int top = gray.rows, bottom = -1;
  for (int y = 0; y < gray.rows; ++y) {
    if (cv::countNonZero(gray.row(y) < 128) > 0) {
      top = std::min(top, y);
      bottom = std::max(bottom, y);
    }
  }
  const int centreX = gray.cols / 2;
  // The middle 60% of the disc's height, where the outline is steep.
  const int span = bottom - top;
  for (int y = top + span / 5; y <= bottom - span / 5; ++y) {
    double coveredLeft = 0.0, coveredRight = 0.0;
    for (int x = 0; x < gray.cols; ++x) {
      const double coverage = 1.0 - srgbToLinear(gray.at<std::uint8_t>(y, x) / 255.0);
      (x < centreX ? coveredLeft : coveredRight) += coverage;
    }
    left.push_back(centreX - coveredLeft);
    right.push_back(centreX + coveredRight);
  }
  double sum = 0.0;
  int n = 0;
  for (const std::vector<double>* edge : {&left, &right}) {
    for (std::size_t i = 1; i + 1 < edge->size(); ++i) {
      sum += std::abs((*edge)[i + 1] - 2.0 * (*edge)[i] + (*edge)[i - 1]);
      ++n;
    }
  }
  m.stairStep = n > 0 ? sum / n : 0.0;
  m.rows = static_cast<int>(left.size());
  return m;
}

}  // namespace

class Antialias : public ::testing::Test {
 protected:
  void SetUp() override {
    renderer = std::make_unique<Renderer>(test::glContext());
    renderer->setPointCloud(blackSphere());
    camera = renderer->defaultCamera(1.0f);
  }
  std::unique_ptr<Renderer> renderer;
  Camera camera;
};

TEST_F(Antialias, SupersampledEdgesTakeIntermediateValuesAndLoseTheirSteps) {
  const EdgeMeasure one = measureEdges(renderer->render(camera, flatBlack(1)).color);
  const EdgeMeasure four = measureEdges(renderer->render(camera, flatBlack(4)).color);
  std::printf("ssaa 1: %d intermediate pixels, stair step %.3f px over %d rows\n", one.intermediate,
              one.stairStep, one.rows);
  std::printf("ssaa 4: %d intermediate pixels, stair step %.3f px over %d rows\n",
              four.intermediate, four.stairStep, four.rows);
  // Measured (256 x 256, llvmpipe): ssaa 1 has no intermediate pixel and a
  // stair step of 0.59 px; ssaa 4 has 724 intermediate pixels (about the
  // outline's length, 2 x 144 rows plus the top and bottom) and 0.41 px.
  // What remains at ssaa 4 is the outline's own relief, the splats of the
  // buffer's pixels, the same at any ssaa; the thresholds leave room for
  // another rasterizer.
  ASSERT_GT(one.rows, 100);
  EXPECT_EQ(one.intermediate, 0);
  EXPECT_GT(four.intermediate, 2 * one.rows);
  EXPECT_LT(four.stairStep, 0.8 * one.stairStep);
}

TEST_F(Antialias, AovsKeepOneSamplePerPixel) {
  const Frame f = renderer->render(camera, flatBlack(4));
  const cv::Mat depth = renderer->readAov(Aov::Depth);
  const cv::Mat normal = renderer->readAov(Aov::Normal);
  const cv::Mat count = renderer->readAov(Aov::Count);
  ASSERT_EQ(depth.size(), cv::Size(256, 256));
  ASSERT_EQ(normal.size(), cv::Size(256, 256));
  ASSERT_EQ(f.color.size(), cv::Size(256, 256));
  int mismatched = 0, notUnit = 0, surface = 0;
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      const bool onSurface = depth.at<float>(y, x) > 0.0f;
      // A pixel with any sample on the disc has the nearest sample's depth
      // and is darker than the background, and only then.
      const bool darker = f.color.at<cv::Vec3b>(y, x)[0] < 255;
      if (onSurface != darker) ++mismatched;
      // The count is the nearest sample's too: 0 off the surface (and on
      // hole-filled pixels, whose own cluster is empty), never negative.
      if (count.at<float>(y, x) < 0.0f || (!onSurface && count.at<float>(y, x) != 0.0f))
        ++mismatched;
      if (!onSurface) continue;
      ++surface;
      const cv::Vec3f n = normal.at<cv::Vec3f>(y, x);
      if (std::abs(cv::norm(n) - 1.0) > 2e-3) ++notUnit;  // RGBA16F: 1e-3 steps
    }
  }
  EXPECT_GT(surface, 10000);
  EXPECT_EQ(mismatched, 0);
  EXPECT_EQ(notUnit, 0) << "normals are averaged and renormalised";
}

TEST_F(Antialias, TheBufferAndItsRatioAreTheSameAtAnySsaa) {
  // s is chosen in world terms (a buffer pixel spans so many sampling
  // intervals) and stays in output pixels: steps 1 to 3 do not change.
  const FrameStats one = renderer->render(camera, flatBlack(1)).stats;
  for (int n : {2, 4}) {
    const FrameStats s = renderer->render(camera, flatBlack(n)).stats;
    EXPECT_EQ(s.ssaa, n);
    EXPECT_EQ(s.bufferRatio, one.bufferRatio);
    EXPECT_EQ(s.bufferWidth, one.bufferWidth);
    EXPECT_EQ(s.bufferHeight, one.bufferHeight);
    EXPECT_EQ(s.pointsSelected, one.pointsSelected);
  }
}

TEST_F(Antialias, TilesBeyondTheRenderTargetsAreUsageErrorsNamingThem) {
  // An image beyond the render targets is drawn in tiles (test_tiles.cpp);
  // tiles asked for beyond them are a usage error before any drawing.
  EibprSettings e = flatBlack(4);
  e.width = e.height = 16384;  // valid alone, 65536 x 65536 supersampled
  try {
    renderer->renderTiled(camera, e, nullptr, TileOptions{16384, {}});
    FAIL() << "no UsageError";
  } catch (const UsageError& error) {
    const std::string m = error.what();
    EXPECT_NE(m.find("65536 x 65536"), std::string::npos) << m;
    EXPECT_NE(m.find("GL_MAX_TEXTURE_SIZE"), std::string::npos) << m;
    EXPECT_NE(m.find("GL_MAX_RENDERBUFFER_SIZE"), std::string::npos) << m;
  }
}

TEST(LinearLight, HalfOpaqueWhiteOverBlackIsSrgb188) {
  // One layer of sparse, square, fully opaque strokes of white at opacity
  // 0.5 on a black canvas, no jitter and no post: inside a stroke the paint
  // is half the light, 0.5 linear, which sRGB encodes as 188 (blending the
  // encoded values would give 128).
  cv::Mat square(64, 64, CV_8UC4, cv::Scalar(255, 255, 255, 255));
  const std::string brush = (fs::path(test::scratchDir("linear_light")) / "square.png").string();
  ASSERT_TRUE(cv::imwrite(brush, square));
  Renderer renderer(test::glContext());
  PointCloud sphere = makeSphere(100000, 1.0f);
  sphere.colors.clear();
  renderer.setPointCloud(std::move(sphere));
  EibprSettings e;
  e.width = e.height = 192;
  e.materialColor = glm::vec3(1.0f);
  e.ambient = 1.0f;
  e.diffuse = 0.0f;
  e.specular = 0.0f;
  PainterlySettings p;
  p.brush = brush;
  p.layers = 1;
  p.opacity = 0.5f;
  p.aspect = 1.0f;
  p.spacing = 3.0f;  // strokes three widths apart: few overlap
  p.sizeJitter = p.angleJitter = 0.0f;
  p.hueJitter = p.saturationJitter = p.valueJitter = 0.0f;
  p.canvas = glm::vec3(0.0f);
  p.underpaint = 0.0f;  // the strokes alone over the black canvas
  p.post.canvasGrain = false;
  p.post.edgeDarkening = false;
  p.post.saturation = 1.0f;
  for (int n : {1, 2}) {
    SCOPED_TRACE("ssaa " + std::to_string(n));
    e.ssaa = n;
    const cv::Mat painted = renderer.renderPainterly(renderer.defaultCamera(1.0f), e, p).color;
    cv::Mat gray;
    cv::extractChannel(painted, gray, 1);
    std::vector<int> histogram(256, 0);
    for (int y = 0; y < gray.rows; ++y)
      for (int x = 0; x < gray.cols; ++x) ++histogram[gray.at<std::uint8_t>(y, x)];
    int mode = 1;  // the most common value that is not the canvas
    for (int v = 1; v < 256; ++v)
      if (histogram[static_cast<std::size_t>(v)] > histogram[static_cast<std::size_t>(mode)])
        mode = v;
    std::printf("ssaa %d: most common painted value %d (%d pixels), 128: %d pixels\n", n, mode,
                histogram[static_cast<std::size_t>(mode)], histogram[128]);
    EXPECT_NEAR(mode, 188, 2);
    EXPECT_GT(histogram[static_cast<std::size_t>(mode)], 500);
  }
}

TEST(Ssaa, APaintingLooksTheSameAtAnySsaa) {
  // Stroke sizes, spacing and the post are in output pixels: supersampled,
  // the same strokes land in the same places, only their edges smoother.
  // The yardstick is the same painting with another seed (other strokes,
  // the same sizes), which differs everywhere. Measured (192 x 192): ssaa 1
  // against 2 differ by 2.2 levels (anchored) and 2.4 (pixels), the seeds
  // by 14.7 and 10.3; strokes left at canvas pixels (half the size at ssaa
  // 2) gave 8.9 and 14.0.
  Renderer renderer(test::glContext());
  renderer.setPointCloud(makeScannedScene());
  const Camera camera = renderer.defaultCamera(1.0f);
  EibprSettings e;
  e.width = e.height = 192;
  PainterlySettings p;
  const auto meanDiff = [](const cv::Mat& a, const cv::Mat& b) {
    cv::Mat d;
    cv::absdiff(a, b, d);
    const cv::Scalar m = cv::mean(d);
    return (m[0] + m[1] + m[2]) / 3.0;
  };
  for (StrokePlacement placement : {StrokePlacement::Anchored, StrokePlacement::Pixels}) {
    SCOPED_TRACE(std::string(toString(placement)));
    p.placement = placement;
    p.seed = 1;
    e.ssaa = 1;
    const cv::Mat one = renderer.renderPainterly(camera, e, p).color;
    e.ssaa = 2;
    const cv::Mat two = renderer.renderPainterly(camera, e, p).color;
    p.seed = 2;
    e.ssaa = 1;
    const cv::Mat reseeded = renderer.renderPainterly(camera, e, p).color;
    const double ssaaDiff = meanDiff(one, two), seedDiff = meanDiff(one, reseeded);
    std::printf("%s: ssaa 1 against 2 %.2f, seed 1 against 2 %.2f (mean abs diff, levels)\n",
                std::string(toString(placement)).c_str(), ssaaDiff, seedDiff);
    EXPECT_LT(ssaaDiff, 0.35 * seedDiff);
  }
}

TEST(Ssaa, ValidateTakesOneTwoOrFour) {
  EibprSettings e;
  EXPECT_EQ(e.ssaa, 1);
  for (int n : {1, 2, 4}) {
    e.ssaa = n;
    EXPECT_NO_THROW(e.validate()) << n;
  }
  for (int n : {0, 3, 8, -1}) {
    e.ssaa = n;
    try {
      e.validate();
      ADD_FAILURE() << "ssaa " << n << " accepted";
    } catch (const UsageError& error) {
      EXPECT_NE(std::string(error.what()).find("1, 2 or 4"), std::string::npos) << error.what();
    }
  }
}

TEST(Ssaa, StyleKeyRoundTripsAndIsSettable) {
  Style s;
  s.eibpr.ssaa = 4;
  const std::string text = toJson(s);
  EXPECT_NE(text.find("\"ssaa\": 4"), std::string::npos) << text;
  EXPECT_EQ(styleFromJson(text, "round-trip").eibpr.ssaa, 4);
  Style t;
  applyOverrides(t, {"eibpr.ssaa=2"});
  EXPECT_EQ(t.eibpr.ssaa, 2);
  EXPECT_THROW(applyOverrides(t, {"eibpr.ssaa=3"}), UsageError);
  EXPECT_THROW(styleFromJson(R"({"eibpr": {"ssaa": 8}})", "bad"), Error);  // an input error
}
