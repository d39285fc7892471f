// pbpr-batch's output options, as a user runs them:
// --strokes means what its style key means; --background transparent writes
// RGBA that over white is the render on white; bad values and outputs that
// hold no alpha are usage errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "image_compare.h"
#include "run_process.h"

using pbpr::test::ProcessResult;
using pbpr::test::runProcess;
namespace fs = std::filesystem;

namespace {
const std::string kBatch = PBPR_BATCH_EXE;

ProcessResult batch(std::vector<std::string> args) {
  args.insert(args.begin(), kBatch);
  return runProcess(args, {});
}

std::string out(const std::string& name) {
  return (fs::path(pbpr::test::outputDir()) / name).string();
}

// A small painting of the built-in scene with `extra` options, read back.
cv::Mat paint(const std::string& name, std::vector<std::string> extra) {
  std::vector<std::string> args = {"render",  "builtin:scene", "-o",       out(name),
                                   "--width", "160",           "--height", "120"};
  args.insert(args.end(), extra.begin(), extra.end());
  const ProcessResult r = batch(args);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return cv::imread(out(name), cv::IMREAD_UNCHANGED);
}
}  // namespace

TEST(CliStrokes, TheFlagMeansTheStyleKey) {
  for (const std::string placement : {"pixels", "anchored"}) {
    const cv::Mat flag = paint("strokes_flag_" + placement + ".png", {"--strokes", placement});
    const cv::Mat key =
        paint("strokes_key_" + placement + ".png", {"--set", "painterly.placement=" + placement});
    ASSERT_FALSE(flag.empty());
    ASSERT_FALSE(key.empty());
    // One process each, same settings: the same image, to the bit.
    EXPECT_TRUE(pbpr::test::identical(flag, key)) << placement;
  }
  // And the flag changes the painting: pixels is not the default.
  const cv::Mat pixels = cv::imread(out("strokes_flag_pixels.png"), cv::IMREAD_UNCHANGED);
  const cv::Mat anchored = cv::imread(out("strokes_flag_anchored.png"), cv::IMREAD_UNCHANGED);
  EXPECT_FALSE(pbpr::test::identical(pixels, anchored));
}

TEST(CliStrokes, ABadValueIsAUsageErrorNamingTheFlag) {
  for (const std::string cmd : {"render", "turntable"}) {
    std::vector<std::string> args = {cmd,         "builtin:sphere", "-o", out("strokes_bad"),
                                     "--strokes", "brushed"};
    if (cmd == "render") args[3] = out("strokes_bad.png");
    if (cmd == "turntable") args.insert(args.end(), {"--frames", "2"});
    const ProcessResult r = batch(args);
    EXPECT_EQ(r.exitCode, 2) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find("--strokes"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("anchored"), std::string::npos) << "names the choices: " << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  // --set still validates the key after the flag: the flag's value is checked first.
  const ProcessResult set = batch({"render", "builtin:sphere", "-o", out("strokes_bad.png"),
                                   "--strokes", "pixels", "--set", "painterly.placement=brushed"});
  EXPECT_EQ(set.exitCode, 2) << set.err;
  EXPECT_NE(set.err.find("--set"), std::string::npos) << set.err;
}

namespace {
double srgbToLinear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
double linearToSrgb(double c) {
  return c <= 0.0031308 ? c * 12.92 : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

// A straight-alpha BGRA image over an opaque colour (sRGB-encoded 0..1), in
// linear light as the renderer blends (the PNG specification's way).
cv::Mat over(const cv::Mat& bgra, double background) {
  cv::Mat out(bgra.size(), CV_8UC3);
  const double b = srgbToLinear(background);
  for (int y = 0; y < bgra.rows; ++y) {
    for (int x = 0; x < bgra.cols; ++x) {
      const cv::Vec4b p = bgra.at<cv::Vec4b>(y, x);
      const double a = p[3] / 255.0;
      for (int c = 0; c < 3; ++c) {
        const double v = a * srgbToLinear(p[c] / 255.0) + (1.0 - a) * b;
        out.at<cv::Vec3b>(y, x)[c] = cv::saturate_cast<std::uint8_t>(linearToSrgb(v) * 255.0 + 0.5);
      }
    }
  }
  return out;
}
}  // namespace

TEST(CliTransparent, OverWhiteItIsTheRenderOnWhite) {
  // Painterly without the canvas grain (the grain is the canvas's texture:
  // a transparent image has none; docs/eibpr.md) and pass one, at ssaa 1
  // and 2 (partial cover at the surface's edges too).
  const std::vector<std::vector<std::string>> cases = {
      {"--set", "painterly.post.canvas_grain=false"},
      {"--set", "painterly.post.canvas_grain=false", "--strokes", "pixels"},
      {"--effect", "normal", "--ssaa", "2"},
  };
  int index = 0;
  for (const std::vector<std::string>& extra : cases) {
    const std::string name = "transparent_" + std::to_string(index++);
    SCOPED_TRACE(name);
    std::vector<std::string> clear = extra, white = extra;
    clear.insert(clear.end(), {"--background", "transparent"});
    white.insert(white.end(), {"--background", "1,1,1"});
    const cv::Mat rgba = paint(name + ".png", clear);
    const cv::Mat opaque = paint(name + "_white.png", white);
    ASSERT_EQ(rgba.type(), CV_8UC4) << "an RGBA PNG";
    ASSERT_EQ(opaque.type(), CV_8UC3);
    // Nothing drawn in the corners; the strokes' (and the supersampled
    // surface's) own partial alpha at their edges.
    std::vector<cv::Mat> channels;
    cv::split(rgba, channels);
    const cv::Mat& alpha = channels[3];
    for (const cv::Point corner :
         {cv::Point(0, 0), cv::Point(alpha.cols - 1, 0), cv::Point(0, alpha.rows - 1),
          cv::Point(alpha.cols - 1, alpha.rows - 1)})
      EXPECT_EQ(alpha.at<std::uint8_t>(corner), 0) << corner;
    const int partial = cv::countNonZero((alpha > 0) & (alpha < 255));
    EXPECT_GT(partial, 50) << "partly covered pixels";
    EXPECT_GT(cv::countNonZero(alpha == 255), alpha.total() / 10) << "the scene itself";
    // Over white, in linear light: the render on white, but for rounding
    // (8-bit premultiplied colour divided by small alphas) and the edge
    // darkening's linear approximation beside silhouettes.
    const cv::Mat composite = over(rgba, 1.0);
    cv::imwrite(out(name + "_over_white.png"), composite);
    cv::imwrite(out(name + "_over_dark.png"), over(rgba, 0.15));  // to look at: no fringes
    const pbpr::test::ImageDiff d = pbpr::test::diffImages(composite, opaque, 6);
    EXPECT_GT(d.psnr, 45.0);
    EXPECT_GT(d.ssim, 0.995);
    EXPECT_LT(d.failingFraction, 0.002);
    std::cerr << name << " over white: " << d.psnr << " dB, " << d.failingFraction * 100.0
              << "% off by more than 6, largest " << d.maxAbsDiff << "\n";
  }
}

TEST(CliTransparent, OutputsWithoutAlphaAreUsageErrors) {
  const ProcessResult jpeg =
      batch({"render", "builtin:sphere", "-o", out("clear.jpg"), "--background", "transparent"});
  EXPECT_EQ(jpeg.exitCode, 2) << jpeg.err;
  EXPECT_NE(jpeg.err.find("alpha"), std::string::npos) << jpeg.err;
  EXPECT_FALSE(fs::exists(out("clear.jpg")));
  const ProcessResult video =
      batch({"turntable", "builtin:sphere", "-o", out("clear_turn"), "--frames", "2",
             "--background", "transparent", "--video", out("clear.mp4")});
  EXPECT_EQ(video.exitCode, 2) << video.err;
  EXPECT_NE(video.err.find("alpha"), std::string::npos) << video.err;
  EXPECT_FALSE(fs::exists(out("clear_turn"))) << "refused before the folder is made";
  for (const std::string bad : {"1,1", "2,0,0", "clear", "nan,0,0"}) {
    const ProcessResult r =
        batch({"render", "builtin:sphere", "-o", out("bg.png"), "--background", bad});
    EXPECT_EQ(r.exitCode, 2) << bad << ": " << r.err;
  }
}

TEST(CliTransparent, AColourBackgroundIsTheBackgroundAndTheCanvas) {
  // --background R,G,B: pass one's background and the painting's canvas.
  const cv::Mat normal = paint("bg_normal.png", {"--effect", "normal", "--background", "0,0,1"});
  const cv::Mat painted = paint(
      "bg_painted.png", {"--background", "0,0,1", "--set", "painterly.post.canvas_grain=false"});
  ASSERT_FALSE(normal.empty());
  ASSERT_FALSE(painted.empty());
  EXPECT_EQ(normal.at<cv::Vec3b>(0, 0), cv::Vec3b(255, 0, 0)) << "blue, BGR";
  EXPECT_EQ(painted.at<cv::Vec3b>(0, 0), cv::Vec3b(255, 0, 0));
}

TEST(CliTiles, SizesBeyondTheLimitAndBeyondMemoryAreRefused) {
  const ProcessResult tooWide =
      batch({"render", "builtin:sphere", "-o", out("wide.png"), "--width", "65537"});
  EXPECT_EQ(tooWide.exitCode, 2) << tooWide.err;
  // 65536 x 65536, painted and transparent, needs about 90 GB for the
  // stitched image: refused before any drawing on a machine with less (exit
  // 1, the sizes named); on one with more it would be drawn, for hours.
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  long long kb = 0;
  while (meminfo >> key >> kb && key != "MemAvailable:") meminfo.ignore(256, '\n');
  if (key != "MemAvailable:" || kb > 80LL * 1000 * 1000)
    GTEST_SKIP() << "memory for it, or unknown";
  const ProcessResult huge = batch({"render", "builtin:sphere", "-o", out("huge.png"), "--width",
                                    "65536", "--height", "65536", "--background", "transparent"});
  EXPECT_EQ(huge.exitCode, 1) << huge.err;
  EXPECT_NE(huge.err.find("65536 x 65536"), std::string::npos) << huge.err;
  EXPECT_NE(huge.err.find("memory"), std::string::npos) << huge.err;
  EXPECT_FALSE(fs::exists(out("huge.png")));
}

TEST(CliTiles, TileSizeDrawsTheSameImage) {
  // The library's test (test_tiles.cpp) holds tiles to the frame in one
  // piece closely; here the flag reaches it, with an AOV stitched too.
  const cv::Mat whole = paint("tiles_whole.png", {"--effect", "normal"});
  const cv::Mat tiled = paint("tiles_64.png", {"--effect", "normal", "--tile-size", "64"});
  ASSERT_EQ(whole.size(), tiled.size());
  EXPECT_GT(pbpr::test::diffImages(tiled, whole, 8).psnr, 60.0);
  const ProcessResult depth =
      batch({"render", "builtin:scene", "-o", out("tiles_depth.tiff"), "--width", "160", "--height",
             "120", "--tile-size", "64", "--aov", "depth"});
  ASSERT_EQ(depth.exitCode, 0) << depth.err;
  const cv::Mat d = cv::imread(out("tiles_depth.tiff"), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(d.type(), CV_32FC1);
  EXPECT_EQ(d.size(), whole.size());
  const ProcessResult bad =
      batch({"render", "builtin:sphere", "-o", out("t.png"), "--tile-size", "-5"});
  EXPECT_EQ(bad.exitCode, 2) << bad.err;
}

TEST(CliRender, ExplainPrintsTheFrameGraphOnStderr) {
  // Supersampled painting: the reductions run, pass one's readback is
  // dropped under pass two, the post reads the reduced AOVs; the image
  // is the only output, stdout stays empty.
  const std::string path = out("cli_explain.png");
  const ProcessResult r = batch({"render", "builtin:scene", "-o", path, "--width", "96", "--height",
                                 "96", "--ssaa", "2", "--explain"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  for (const char* line :
       {"visibility: points, selection -> nearest-depth (", "downsample: screen -> output-screen (",
        "reduce-aovs: screen -> output-aovs (", "readback: output-screen -> image (dropped)",
        "strokes: anchors, resolved, screen -> canvas (",
        "post: output-canvas, output-aovs -> image ("})
    EXPECT_NE(r.err.find(line), std::string::npos) << line << "\n" << r.err;
  // The points preview has no graph to explain.
  const ProcessResult points =
      batch({"render", "builtin:scene", "-o", path, "--effect", "points", "--explain"});
  EXPECT_EQ(points.exitCode, 2) << points.err;
  EXPECT_NE(points.err.find("--explain needs --effect painterly or normal"), std::string::npos)
      << points.err;
}
