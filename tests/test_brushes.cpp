// Brushes (pbpr/brush.h): the built-in patterns (clean, deterministic,
// the same at every size, each with its own character), PNG brushes and
// the atlas, measured on the masks themselves. No GL context.
#include <gtest/gtest.h>
#include <pbpr/brush.h>
#include <pbpr/error.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "image_compare.h"

using namespace pbpr;
using pbpr::test::identical;
namespace fs = std::filesystem;

namespace {

std::string outPath(const std::string& name) {
  return test::scratchDir("brushes") + "/" + name;
}

/// Share of `region` darker than a quarter of full paint.
double holeFraction(const cv::Mat& brush, const cv::Rect& region) {
  const cv::Mat holes = brush(region) < 64;
  return static_cast<double>(cv::countNonZero(holes)) / region.area();
}

/// The stroke's core: the middle 60% of its length, 30% of the width.
cv::Rect core(int size) {
  return {size / 5, size / 2 - size * 3 / 20, size * 3 / 5, size * 3 / 10};
}

}  // namespace

TEST(Brushes, BuiltinNames) {
  EXPECT_EQ(builtinBrushNames(), (std::vector<std::string>{"round", "flat", "dry"}));
}

TEST(Brushes, BuiltinsAreCleanDeterministicMasks) {
  for (const std::string& name : builtinBrushNames()) {
    SCOPED_TRACE(name);
    for (int size : {8, 32, 128, 1024}) {
      SCOPED_TRACE(size);
      const cv::Mat b = makeBrush(name, size);
      ASSERT_EQ(b.type(), CV_8UC1);
      ASSERT_EQ(b.size(), cv::Size(size, size));
      // Zero border: a clamped texture lookup shows no edge.
      EXPECT_EQ(cv::countNonZero(b.row(0)), 0);
      EXPECT_EQ(cv::countNonZero(b.row(size - 1)), 0);
      EXPECT_EQ(cv::countNonZero(b.col(0)), 0);
      EXPECT_EQ(cv::countNonZero(b.col(size - 1)), 0);
      double peak = 0.0;
      cv::minMaxLoc(b, nullptr, &peak);
      EXPECT_GE(peak, 250.0);
      const double coverage = cv::mean(b)[0] / 255.0;
      EXPECT_GT(coverage, 0.05);
      EXPECT_LT(coverage, 0.6);
      EXPECT_TRUE(identical(b, makeBrush(name, size))) << "not deterministic";
    }
  }
}

TEST(Brushes, BuiltinsLookTheSameAtEverySize) {
  // Drawn in normalised coordinates and box-filtered: a 256 brush shrunk to
  // 128 is the 128 brush up to filtering.
  for (const std::string& name : builtinBrushNames()) {
    SCOPED_TRACE(name);
    cv::Mat shrunk;
    cv::resize(makeBrush(name, 256), shrunk, cv::Size(128, 128), 0, 0, cv::INTER_AREA);
    cv::Mat diff;
    cv::absdiff(shrunk, makeBrush(name, 128), diff);
    EXPECT_LT(cv::mean(diff)[0], 2.0);
  }
}

TEST(Brushes, FlatAndDryAreLongerThanWideRoundIsRound) {
  // Second central moments: the paint spreads along x (the stroke's length).
  for (const char* name : {"flat", "dry"}) {
    const cv::Moments m = cv::moments(makeBrush(name, 128));
    EXPECT_GT(m.mu20, 2.0 * m.mu02) << name;
  }
  const cv::Moments r = cv::moments(makeBrush("round", 128));
  EXPECT_NEAR(r.mu20 / r.mu02, 1.0, 0.15);
  // Centred: the mass centre within 3% of the cell's middle across the stroke.
  for (const std::string& name : builtinBrushNames()) {
    const cv::Moments m = cv::moments(makeBrush(name, 128));
    EXPECT_NEAR(m.m01 / m.m00, 64.0, 4.0) << name;
  }
}

TEST(Brushes, RoundFallsOffSmoothly) {
  const cv::Mat b = makeBrush("round", 128);
  auto ringMean = [&](double r0, double r1) {
    cv::Mat mask = cv::Mat::zeros(b.size(), CV_8U);
    cv::circle(mask, {64, 64}, static_cast<int>(r1 * 64), cv::Scalar(255), cv::FILLED);
    cv::circle(mask, {64, 64}, static_cast<int>(r0 * 64), cv::Scalar(0), cv::FILLED);
    return cv::mean(b, mask)[0];
  };
  const double centre = ringMean(0.0, 0.2), middle = ringMean(0.45, 0.6),
               rim = ringMean(0.75, 0.85);
  EXPECT_GT(centre, 230.0);
  EXPECT_GT(centre, middle + 20.0);
  EXPECT_GT(middle, rim + 20.0);
  EXPECT_LT(ringMean(0.96, 1.0), 1.0);  // nothing in the cell's corners' ring
}

TEST(Brushes, DryHasHolesFlatDoesNotAndDryFadesToTheTail) {
  const cv::Mat flat = makeBrush("flat", 128), dry = makeBrush("dry", 128);
  const double flatHoles = holeFraction(flat, core(128)), dryHoles = holeFraction(dry, core(128));
  EXPECT_LT(flatHoles, 0.02);
  EXPECT_GT(dryHoles, 0.2);
  EXPECT_GT(dryHoles, 10.0 * flatHoles + 0.1);
  // Lighter at the tail (right) than at the head (left).
  const cv::Rect head(16, 40, 32, 48), tail(80, 40, 32, 48);
  EXPECT_GT(cv::mean(dry(head))[0], 1.8 * cv::mean(dry(tail))[0]);
}

TEST(Brushes, FlatHasStreaksAlongX) {
  // Bristles: across the stroke (down a column) the paint varies much more
  // than along it (across a row), in the stroke's middle.
  const cv::Mat b = makeBrush("flat", 128);
  cv::Mat mid;
  b(cv::Rect(32, 40, 48, 48)).convertTo(mid, CV_32F);
  cv::Mat dx, dy;
  cv::Sobel(mid, dx, CV_32F, 1, 0);
  cv::Sobel(mid, dy, CV_32F, 0, 1);
  EXPECT_GT(cv::mean(cv::abs(dy))[0], 3.0 * cv::mean(cv::abs(dx))[0]);
}

TEST(Brushes, GoldenImages) {
  // CPU-generated and deterministic: 2 levels for libm and OpenCV's SIMD
  // resize rounding on other CPUs.
  for (const std::string& name : builtinBrushNames()) {
    const cv::Mat b = makeBrush(name, 128);
    cv::imwrite(outPath("brush_" + name + ".png"), b);
    EXPECT_IMAGE_MATCHES(b, "brush_" + name, (test::ImageTolerance{2, 0.0, 0.99}));
  }
}

TEST(Brushes, SizeOutOfRangeIsAUsageError) {
  EXPECT_THROW(makeBrush("round", 7), UsageError);
  EXPECT_THROW(makeBrush("flat", 1025), UsageError);
  EXPECT_THROW(makeBrush("dry", -1), UsageError);
  EXPECT_THROW(makeBrushAtlas({"round"}, 4), UsageError);
}

TEST(Brushes, UnknownNameIsAUsageErrorListingTheBuiltins) {
  for (const char* name : {"sponge", "Round", ""}) {
    try {
      makeBrush(name);
      FAIL() << "no exception for '" << name << "'";
    } catch (const UsageError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("round"), std::string::npos) << m;
      EXPECT_NE(m.find("flat"), std::string::npos) << m;
      EXPECT_NE(m.find("dry"), std::string::npos) << m;
    }
  }
}

TEST(Brushes, PngWithAlphaUsesTheAlphaChannelLetterboxed) {
  // 64 x 32, colours random (they must not matter), alpha an opaque ellipse.
  cv::Mat bgra(32, 64, CV_8UC4);
  cv::randu(bgra, 0, 256);
  cv::Mat alpha = cv::Mat::zeros(32, 64, CV_8U);
  cv::ellipse(alpha, {32, 16}, {28, 12}, 0, 0, 360, cv::Scalar(255), cv::FILLED);
  cv::insertChannel(alpha, bgra, 3);
  const std::string path = outPath("user_alpha.png");
  ASSERT_TRUE(cv::imwrite(path, bgra));

  const cv::Mat b = makeBrush(path, 64);
  ASSERT_EQ(b.type(), CV_8UC1);
  ASSERT_EQ(b.size(), cv::Size(64, 64));
  // Fitted into 62 x 31 inside a 1-pixel border, centred: rows 16..46.
  cv::Mat expected = cv::Mat::zeros(64, 64, CV_8U);
  cv::resize(alpha, expected(cv::Rect(1, 16, 62, 31)), cv::Size(62, 31), 0, 0, cv::INTER_AREA);
  cv::Mat diff;
  cv::absdiff(b, expected, diff);
  double worst = 0.0;
  cv::minMaxLoc(diff, nullptr, &worst);
  EXPECT_LE(worst, 1.0);
  EXPECT_EQ(cv::countNonZero(b(cv::Rect(0, 0, 64, 16))), 0);   // letterbox, top
  EXPECT_EQ(cv::countNonZero(b(cv::Rect(0, 48, 64, 16))), 0);  // and bottom
  EXPECT_EQ(b.at<uchar>(32, 32), 255);
}

TEST(Brushes, PngWithoutAlphaUsesInvertedLuminance) {
  // A dark disc on white, as grey and as colour: dark is paint.
  cv::Mat grey(40, 40, CV_8U, cv::Scalar(255));
  cv::circle(grey, {20, 20}, 12, cv::Scalar(0), cv::FILLED);
  cv::Mat colour;
  cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);
  colour.setTo(cv::Scalar(0, 0, 40), grey == 0);  // dark red: still dark
  for (const auto& [name, image] : std::vector<std::pair<std::string, cv::Mat>>{
           {"user_grey.png", grey}, {"user_bgr.png", colour}}) {
    SCOPED_TRACE(name);
    const std::string path = outPath(name);
    ASSERT_TRUE(cv::imwrite(path, image));
    const cv::Mat b = makeBrush(path, 40);
    ASSERT_EQ(b.size(), cv::Size(40, 40));
    EXPECT_GE(b.at<uchar>(20, 20), 240);  // the disc: paint
    EXPECT_EQ(b.at<uchar>(3, 3), 0);      // the white corner: none
    EXPECT_EQ(cv::countNonZero(b.row(0)) + cv::countNonZero(b.col(0)), 0);
  }
}

TEST(Brushes, UnreadableFilesAreErrorsNamingThePath) {
  const std::string missing = outPath("no_such_brush.png");
  fs::remove(missing);
  const std::string garbage = outPath("garbage.png");
  {
    std::ofstream f(garbage, std::ios::binary);
    f << "this is not a PNG file at all";
  }
  const std::string blank = outPath("blank.png");
  ASSERT_TRUE(cv::imwrite(blank, cv::Mat(16, 16, CV_8UC4, cv::Scalar(0, 0, 0, 0))));
  for (const std::string& path : {missing, garbage, blank}) {
    try {
      makeBrush(path);
      FAIL() << "no exception for " << path;
    } catch (const UsageError& e) {
      FAIL() << "a file that cannot be used is an input error, not a usage error: " << e.what();
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

TEST(Brushes, AtlasPlacesCellsSideBySide) {
  const std::string user = outPath("user_atlas.png");
  cv::Mat grey(20, 30, CV_8U, cv::Scalar(255));
  cv::rectangle(grey, {5, 5}, {24, 14}, cv::Scalar(0), cv::FILLED);
  ASSERT_TRUE(cv::imwrite(user, grey));

  const std::vector<std::string> names{"round", "flat", "dry", user, "round"};
  const BrushAtlas atlas = makeBrushAtlas(names, 64);
  ASSERT_EQ(atlas.image.type(), CV_8UC1);
  EXPECT_EQ(atlas.image.size(), cv::Size(64 * 5, 64));
  EXPECT_EQ(atlas.cellSize, 64);
  EXPECT_EQ(atlas.names, names);
  for (std::size_t i = 0; i < names.size(); ++i) {
    SCOPED_TRACE(names[i]);
    const cv::Mat cell = atlas.image(cv::Rect(static_cast<int>(i) * 64, 0, 64, 64));
    EXPECT_TRUE(identical(cell, makeBrush(names[i], 64)));
  }
  EXPECT_THROW(makeBrushAtlas({}, 64), UsageError);
  EXPECT_THROW(makeBrushAtlas({"round", "sponge"}, 64), UsageError);
}
