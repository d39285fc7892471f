// A palette from a painting (painterly.palette, pbpr/palette.h): strength 0
// leaves the painting byte for byte as it is without one; the strokes'
// colours come nearer the palette as the strength grows (the mean CIELAB
// distance of the surface's pixels to the nearest palette colour, printed);
// the scan's lightness stays unless asked; k-means gives the same palette
// every run; bad palettes are clear errors with their exit codes.

#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/error.h>
#include <pbpr/palette.h>
#include <pbpr/renderer.h>
#include <pbpr/style.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "gl_fixture.h"
#include "image/srgb.h"
#include "image_compare.h"
#include "paint_measures.h"
#include "run_process.h"

namespace pbpr::test {
namespace {

namespace fs = std::filesystem;

constexpr int kSize = 384;

// What the strokes' colours are, measured over the surface's pixels.
struct ColourFigures {
  double toPalette = 0.0;  // mean CIELAB distance to the nearest palette colour
  // The same to the palette's colours each brought to the pixel's own
  // luminance (what keep_value pulls toward: the palette's hue and chroma
  // at the scan's lightness).
  double toPaletteAtValue = 0.0;
  double lightness = 0.0;  // mean L*
  // The share of the pixels within 10 (CIELAB) of a palette colour (at the
  // pixel's lightness with keep_value): how much of the colours'
  // histogram lies on the palette.
  double onPalette = 0.0;
  double onPaletteAtValue = 0.0;
};

constexpr double kOnPalette = 10.0;

float luminanceOf(const glm::vec3& linear) {
  return glm::dot(linear, glm::vec3(0.2126729f, 0.7151522f, 0.0721750f));
}

// palette.glsl's withLuminance: `linear` scaled to luminance y, mixed toward
// that grey where scaling leaves the gamut.
glm::vec3 withLuminance(const glm::vec3& linear, float y) {
  const float own = luminanceOf(linear);
  const glm::vec3 scaled = own > 1e-6f ? linear * (y / own) : glm::vec3(y);
  const float top = std::max(scaled.r, std::max(scaled.g, scaled.b));
  if (top <= 1.0f) return scaled;
  return glm::mix(glm::vec3(y), scaled, (1.0f - y) / std::max(top - y, 1e-6f));
}

glm::vec3 labOfPixel(const cv::Vec3b& bgr) {
  const glm::vec3 srgb(bgr[2] / 255.0f, bgr[1] / 255.0f, bgr[0] / 255.0f);
  return labFromLinear(srgbToLinear(srgb));
}

ColourFigures colourFigures(const cv::Mat& color, const cv::Mat& surface, const Palette& palette) {
  ColourFigures f;
  std::size_t n = 0;
  for (int y = 0; y < color.rows; ++y) {
    for (int x = 0; x < color.cols; ++x) {
      if (surface.at<std::uint8_t>(y, x) == 0) continue;
      const cv::Vec3b bgr = color.at<cv::Vec3b>(y, x);
      const glm::vec3 linear = srgbToLinear(glm::vec3(bgr[2], bgr[1], bgr[0]) / 255.0f);
      const glm::vec3 lab = labFromLinear(linear);
      double nearest = 1e30;
      double nearestAtValue = 1e30;
      for (std::size_t i = 0; i < palette.lab.size(); ++i) {
        nearest = std::min(nearest, static_cast<double>(glm::length(lab - palette.lab[i])));
        const glm::vec3 atValue =
            labFromLinear(withLuminance(srgbToLinear(palette.colors[i]), luminanceOf(linear)));
        nearestAtValue = std::min(nearestAtValue, static_cast<double>(glm::length(lab - atValue)));
      }
      f.toPalette += nearest;
      f.toPaletteAtValue += nearestAtValue;
      f.onPalette += nearest < kOnPalette ? 1.0 : 0.0;
      f.onPaletteAtValue += nearestAtValue < kOnPalette ? 1.0 : 0.0;
      f.lightness += lab.x;
      ++n;
    }
  }
  f.toPalette /= static_cast<double>(std::max<std::size_t>(n, 1));
  f.toPaletteAtValue /= static_cast<double>(std::max<std::size_t>(n, 1));
  f.onPalette /= static_cast<double>(std::max<std::size_t>(n, 1));
  f.onPaletteAtValue /= static_cast<double>(std::max<std::size_t>(n, 1));
  f.lightness /= static_cast<double>(std::max<std::size_t>(n, 1));
  return f;
}

// Mean |L*(a) - L*(b)| over the surface: how much of the value structure
// changed.
double meanLightnessChange(const cv::Mat& a, const cv::Mat& b, const cv::Mat& surface) {
  double sum = 0.0;
  std::size_t n = 0;
  for (int y = 0; y < a.rows; ++y) {
    for (int x = 0; x < a.cols; ++x) {
      if (surface.at<std::uint8_t>(y, x) == 0) continue;
      sum += std::abs(labOfPixel(a.at<cv::Vec3b>(y, x)).x - labOfPixel(b.at<cv::Vec3b>(y, x)).x);
      ++n;
    }
  }
  return sum / static_cast<double>(std::max<std::size_t>(n, 1));
}

class PaletteDefects : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    renderer = new Renderer(glContext());
    renderer->setPointCloud(makeBuiltin("scene"));
    camera = renderer->defaultCamera(1.0f);
  }
  static void TearDownTestSuite() {
    delete renderer;
    renderer = nullptr;
  }

  // The default style at kSize, the post steps that change colours off
  // (edges, grain, saturation), so that the figures are the strokes'.
  static Style plainStyle(StrokePlacement placement = StrokePlacement::Anchored) {
    Style s;
    s.eibpr.width = kSize;
    s.eibpr.height = kSize;
    s.painterly.placement = placement;
    s.painterly.post.edgeDarkening = false;
    s.painterly.post.canvasGrain = false;
    s.painterly.post.saturation = 1.0f;
    return s;
  }

  static cv::Mat paint(const Style& s) { return renderer->renderPainterly(camera, s).color; }
  static cv::Mat surface() { return surfaceMask(renderer->readAov(Aov::Depth)); }

  static Renderer* renderer;
  static Camera camera;
};

Renderer* PaletteDefects::renderer = nullptr;
Camera PaletteDefects::camera;

TEST_F(PaletteDefects, StrengthZeroIsByteIdenticalToNoPalette) {
  for (const Style& base : {Style{}, plainStyle(StrokePlacement::Pixels)}) {
    Style s = base;
    s.eibpr.width = kSize;
    s.eibpr.height = kSize;
    const cv::Mat without = paint(s);
    s.painterly.palette.image = "harvest";
    s.painterly.palette.colors = 3;
    s.painterly.palette.keepValue = false;
    s.painterly.palette.strength = 0.0f;
    const cv::Mat with = paint(s);
    ASSERT_EQ(without.size(), with.size());
    EXPECT_EQ(cv::norm(without, with, cv::NORM_INF), 0.0) << toString(s.painterly.placement);
    // And a strength above 0 changes it: the test above can fail.
    s.painterly.palette.strength = 0.5f;
    EXPECT_GT(cv::norm(without, paint(s), cv::NORM_INF), 20.0);
  }
}

TEST_F(PaletteDefects, StrokesComeNearerThePaletteAsTheStrengthGrows) {
  const std::vector<float> strengths = {0.0f, 0.25f, 0.5f, 0.75f, 1.0f};
  struct Case {
    const char* image;
    StrokePlacement placement;
    bool keepValue;
  };
  for (const Case& c : {Case{"nocturne", StrokePlacement::Anchored, true},
                        Case{"nocturne", StrokePlacement::Anchored, false},
                        Case{"harvest", StrokePlacement::Pixels, true}}) {
    Style s = plainStyle(c.placement);
    s.painterly.palette.image = c.image;
    s.painterly.palette.keepValue = c.keepValue;
    const Palette palette = extractPalette(c.image, s.painterly.palette.colors);
    std::vector<ColourFigures> figures;
    cv::Mat first;
    cv::Mat mask;
    for (float strength : strengths) {
      s.painterly.palette.strength = strength;
      const cv::Mat color = paint(s);
      if (first.empty()) {
        first = color;
        mask = surface();
      }
      figures.push_back(colourFigures(color, mask, palette));
      const ColourFigures& f = figures.back();
      std::printf(
          "palette %s, %s strokes, keep_value %d, strength %.2f: mean CIELAB distance "
          "to the palette %.2f (at the pixel's lightness %.2f), within %.0f of it "
          "%.1f%% (%.1f%%), mean L* %.2f, mean |dL*| from strength 0 %.2f\n",
          c.image, std::string(toString(c.placement)).c_str(), c.keepValue ? 1 : 0,
          static_cast<double>(strength), f.toPalette, f.toPaletteAtValue, kOnPalette,
          100.0 * f.onPalette, 100.0 * f.onPaletteAtValue, f.lightness,
          meanLightnessChange(color, first, mask));
    }
    // The distance that the pull shortens: to the palette's colours as they
    // are, or, keeping the value, to them at the pixel's lightness (the
    // plain distance keeps the lightness difference, though it falls too).
    auto pulled = [&](const ColourFigures& f) {
      return c.keepValue ? f.toPaletteAtValue : f.toPalette;
    };
    auto on = [&](const ColourFigures& f) {
      return c.keepValue ? f.onPaletteAtValue : f.onPalette;
    };
    for (std::size_t i = 1; i < figures.size(); ++i) {
      EXPECT_LT(figures[i].toPalette, figures[i - 1].toPalette) << c.image << " step " << i;
      EXPECT_LT(pulled(figures[i]), pulled(figures[i - 1])) << c.image << " step " << i;
      EXPECT_GT(on(figures[i]), on(figures[i - 1])) << c.image << " step " << i;
    }
    // At full strength more than half the way: what stays is the canvas
    // between the strokes and under their opacity (0.9), and the mix where
    // strokes of two palette colours overlap.
    EXPECT_LT(pulled(figures.back()), 0.45 * pulled(figures.front())) << c.image;
  }
}

TEST_F(PaletteDefects, KeepValueKeepsTheScansLightness) {
  Style s = plainStyle();
  const cv::Mat original = paint(s);
  const cv::Mat mask = surface();
  s.painterly.palette.image = "nocturne";
  s.painterly.palette.strength = 1.0f;
  s.painterly.palette.keepValue = true;
  const double kept = meanLightnessChange(paint(s), original, mask);
  s.painterly.palette.keepValue = false;
  const double taken = meanLightnessChange(paint(s), original, mask);
  std::printf(
      "strength 1, nocturne: mean |dL*| from the painting without a palette %.2f with "
      "keep_value, %.2f without\n",
      kept, taken);
  EXPECT_LT(kept, 4.0);
  EXPECT_GT(taken, 2.0 * kept);
}

// ---- the palette itself and bad input (no GL) -------------------------------

std::string scratchFile(const std::string& name) {
  return (fs::path(scratchDir("defects_palette")) / name).string();
}

// Three flat colours in known shares: k-means with K 3 finds them.
TEST(Palette, KMeansFindsTheColoursAndTheirSharesTheSameEveryRun) {
  cv::Mat image(40, 100, CV_8UC3);
  image(cv::Rect(0, 0, 50, 40)).setTo(cv::Scalar(40, 60, 200));   // BGR: a red, half
  image(cv::Rect(50, 0, 30, 40)).setTo(cv::Scalar(180, 90, 20));  // a blue, 30 %
  image(cv::Rect(80, 0, 20, 40)).setTo(cv::Scalar(90, 200, 90));  // a green, 20 %
  const std::string path = scratchFile("three.png");
  ASSERT_TRUE(cv::imwrite(path, image));
  const Palette p = extractPalette(path, 3);
  ASSERT_EQ(p.colors.size(), 3u);
  const glm::vec3 expected[3] = {{200, 60, 40}, {20, 90, 180}, {90, 200, 90}};
  const float shares[3] = {0.5f, 0.3f, 0.2f};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(p.shares[i], shares[i], 1e-6) << i;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(p.colors[i][c] * 255.0f, expected[i][c], 1.0) << i;
  }
  for (const std::string& name : builtinPaletteNames()) {
    const Palette a = extractPalette(name, 8);
    const Palette b = extractPalette(name, 8);
    ASSERT_EQ(a.colors.size(), 8u) << name;
    for (std::size_t i = 0; i < a.colors.size(); ++i) {
      EXPECT_EQ(a.colors[i], b.colors[i]) << name << " " << i;
      EXPECT_EQ(a.shares[i], b.shares[i]) << name << " " << i;
    }
    std::printf("palette %s:", name.c_str());
    for (std::size_t i = 0; i < a.colors.size(); ++i)
      std::printf(" #%02x%02x%02x %.0f%%", static_cast<int>(std::lround(a.colors[i].r * 255)),
                  static_cast<int>(std::lround(a.colors[i].g * 255)),
                  static_cast<int>(std::lround(a.colors[i].b * 255)),
                  100.0 * static_cast<double>(a.shares[i]));
    std::printf("\n");
  }
  EXPECT_EQ(builtinPaletteNames(), (std::vector<std::string>{"nocturne", "harvest"}));
}

TEST(Palette, LabRoundTrips) {
  for (const glm::vec3 c : {glm::vec3(0.2f, 0.5f, 0.9f), glm::vec3(1.0f), glm::vec3(0.01f, 0, 0)}) {
    const glm::vec3 back = linearFromLab(labFromLinear(c));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(back[i], c[i], 1e-4);
  }
  EXPECT_NEAR(labFromLinear(glm::vec3(1.0f)).x, 100.0f, 1e-3);
  EXPECT_NEAR(labFromLinear(glm::vec3(1.0f)).y, 0.0f, 1e-2);
}

template <typename E, typename F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("wrong exception type: ") + e.what();
  }
  return "no exception";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(Palette, BadImagesAndSettingsAreClearErrors) {
  const std::string missing = scratchFile("no-such-painting.png");
  fs::remove(missing);
  EXPECT_TRUE(contains(messageOf<Error>([&] { extractPalette(missing, 8); }), "no such file"));
  const std::string empty = scratchFile("empty.png");
  std::ofstream(empty).close();
  const std::string emptyMessage = messageOf<Error>([&] { extractPalette(empty, 8); });
  EXPECT_TRUE(contains(emptyMessage, empty) && contains(emptyMessage, "empty")) << emptyMessage;
  const std::string text = scratchFile("not-an-image.png");
  std::ofstream(text) << "a painting, in words";
  EXPECT_TRUE(contains(messageOf<Error>([&] { extractPalette(text, 8); }), "not an image"));
  const std::string folder = scratchDir("defects_palette");
  EXPECT_TRUE(contains(messageOf<Error>([&] { extractPalette(folder, 8); }), "is a folder"));
  const std::string tiny = scratchFile("two-pixels.png");
  ASSERT_TRUE(cv::imwrite(tiny, cv::Mat(1, 2, CV_8UC3, cv::Scalar(1, 2, 3))));
  EXPECT_TRUE(contains(messageOf<Error>([&] { extractPalette(tiny, 3); }), "fewer than"));
  for (int k : {0, 33, -1})
    EXPECT_TRUE(contains(messageOf<UsageError>([&] { extractPalette("harvest", k); }),
                         "painterly.palette.colors must be 1..32"));
  PaletteSettings s;
  s.strength = 1.5f;
  EXPECT_TRUE(contains(messageOf<UsageError>([&] { s.validate(); }), "painterly.palette.strength"));
  s.strength = 0.5f;  // no image
  EXPECT_TRUE(contains(messageOf<UsageError>([&] { resolvePalette(s); }), "needs"));
  s.strength = 0.0f;  // off: nothing is read
  EXPECT_TRUE(resolvePalette(s).colors.empty());
}

ProcessResult batch(std::vector<std::string> args) {
  args.insert(args.begin(), PBPR_BATCH_EXE);
  return runProcess(args, {}, 300.0);
}

// pbpr-batch: --palette-from and the style keys, their errors with exit
// codes 1 (the data) and 2 (a flag's or a key's value).
TEST(PaletteCli, FlagKeysAndErrors) {
  const std::string out = scratchFile("cli.png");
  const std::vector<std::string> small = {
      "render", "builtin:sphere", "--width", "64", "--height", "64", "-o", out};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = small;
    args.insert(args.end(), extra.begin(), extra.end());
    return batch(args);
  };
  EXPECT_EQ(with({"--palette-from", "nocturne"}).exitCode, 0);
  // A painting of the user's, as a file: two flat colours.
  cv::Mat painting(20, 40, CV_8UC3, cv::Scalar(160, 60, 30));
  painting(cv::Rect(20, 0, 20, 20)).setTo(cv::Scalar(40, 180, 220));
  const std::string paintingFile = scratchFile("two-colours.jpg");
  ASSERT_TRUE(cv::imwrite(paintingFile, painting));
  const ProcessResult file =
      with({"--palette-from", paintingFile, "--set", "painterly.palette.colors=2"});
  EXPECT_EQ(file.exitCode, 0) << file.err;
  fs::remove(scratchFile("no-such-painting.png"));
  std::ofstream(scratchFile("empty.png")).close();
  std::ofstream(scratchFile("not-an-image.png")) << "a painting, in words";
  const ProcessResult missing = with({"--palette-from", scratchFile("no-such-painting.png")});
  EXPECT_EQ(missing.exitCode, 1) << missing.err;
  EXPECT_TRUE(contains(missing.err, "no-such-painting.png: no such file")) << missing.err;
  const ProcessResult empty = with({"--palette-from", scratchFile("empty.png")});
  EXPECT_EQ(empty.exitCode, 1) << empty.err;
  EXPECT_TRUE(contains(empty.err, "empty file")) << empty.err;
  const ProcessResult text = with({"--palette-from", scratchFile("not-an-image.png")});
  EXPECT_EQ(text.exitCode, 1) << text.err;
  const ProcessResult k =
      with({"--palette-from", "nocturne", "--set", "painterly.palette.colors=40"});
  EXPECT_EQ(k.exitCode, 2) << k.err;
  EXPECT_TRUE(contains(k.err, "painterly.palette.colors must be 1..32")) << k.err;
  const ProcessResult strength = with({"--set", "painterly.palette.strength=2"});
  EXPECT_EQ(strength.exitCode, 2) << strength.err;
  const ProcessResult noImage = with({"--set", "painterly.palette.strength=0.5"});
  EXPECT_EQ(noImage.exitCode, 2) << noImage.err;
  EXPECT_TRUE(contains(noImage.err, "needs painterly.palette.image")) << noImage.err;
  // A style file whose K is out of range: the file's error, exit 1.
  const std::string style = scratchFile("bad-k.json");
  std::ofstream(style) << R"({"painterly": {"palette": {"image": "nocturne", "colors": 0}}})";
  const ProcessResult badStyle = with({"--style", style});
  EXPECT_EQ(badStyle.exitCode, 1) << badStyle.err;
  EXPECT_TRUE(contains(badStyle.err, "bad-k.json") && contains(badStyle.err, "palette.colors"))
      << badStyle.err;
}

}  // namespace
}  // namespace pbpr::test
