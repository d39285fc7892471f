// The post-processing steps (pbpr/post.h): saturation, quantisation, edge
// darkening and canvas grain, each measured on synthetic images and AOVs,
// their odd settings and bad inputs, a golden image and the timing at 512.
// No GL context.
#include <gtest/gtest.h>
#include <pbpr/error.h>
#include <pbpr/post.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <string>
#include <vector>

#include "image_compare.h"
#include "post_steps_off.h"

using namespace pbpr;
using pbpr::test::identical;

namespace {

std::string outPath(const std::string& name) {
  return test::scratchDir("post") + "/" + name;
}

bool sharesMemory(const cv::Mat& a, const cv::Mat& b) {
  return a.datastart < b.dataend && b.datastart < a.dataend;
}

/// A colourful test image: hue across x, saturation down y, a grey band.
cv::Mat colourChart(int w = 96, int h = 64) {
  cv::Mat hsv(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      hsv.at<cv::Vec3b>(y, x) =
          cv::Vec3b(static_cast<uchar>(x * 180 / w), static_cast<uchar>(y * 255 / (h - 1)),
                    static_cast<uchar>(80 + (x * 7 + y * 3) % 170));
    }
  }
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  bgr(cv::Rect(0, 0, w, 4)).setTo(cv::Scalar(128, 128, 128));
  return bgr;
}

}  // namespace

TEST(Post, AllOffReturnsAnIdenticalNewImage) {
  const cv::Mat in = colourChart();
  const cv::Mat out = postProcess(in, {}, {}, test::postStepsOff());
  EXPECT_TRUE(identical(out, in));
  EXPECT_FALSE(sharesMemory(out, in));
}

TEST(Post, NeverTouchesOrSharesTheInputs) {
  const cv::Mat in = colourChart();
  cv::Mat depth(in.size(), CV_32F, cv::Scalar(2.0f));
  depth(cv::Rect(0, 0, 40, in.rows)).setTo(0.0f);
  cv::Mat normal(in.size(), CV_32FC3, cv::Scalar(0, 0, 1));
  const cv::Mat inCopy = in.clone(), depthCopy = depth.clone(), normalCopy = normal.clone();
  PostSettings p;
  p.quantizeLevels = 5;
  p.saturation = 1.4f;
  const cv::Mat out = postProcess(in, depth, normal, p, 3);
  EXPECT_EQ(out.size(), in.size());
  EXPECT_EQ(out.type(), CV_8UC3);
  EXPECT_TRUE(identical(in, inCopy));
  EXPECT_TRUE(identical(depth, depthCopy));
  EXPECT_TRUE(identical(normal, normalCopy));
  EXPECT_FALSE(sharesMemory(out, in));
  // A second call gives a second buffer, equal to the first.
  const cv::Mat again = postProcess(in, depth, normal, p, 3);
  EXPECT_FALSE(sharesMemory(out, again));
  EXPECT_TRUE(identical(out, again));
  // A view into a larger image is read through its step.
  cv::Mat big(in.rows + 10, in.cols + 10, CV_8UC3, cv::Scalar(1, 2, 3));
  in.copyTo(big(cv::Rect(5, 5, in.cols, in.rows)));
  EXPECT_TRUE(identical(
      postProcess(big(cv::Rect(5, 5, in.cols, in.rows)), {}, {}, test::postStepsOff()), in));
}

TEST(Post, SaturationScalesHsvSaturationAndNothingElse) {
  const cv::Mat in = colourChart();
  for (float k : {0.0f, 0.5f, 1.08f, 1.6f, 4.0f}) {
    SCOPED_TRACE(k);
    PostSettings p = test::postStepsOff();
    p.saturation = k;
    const cv::Mat out = postProcess(in, {}, {}, p);
    // OpenCV's float HSV as the reference: S scaled and clamped, H and V kept.
    cv::Mat f, hsv;
    in.convertTo(f, CV_32F, 1.0 / 255.0);
    cv::cvtColor(f, hsv, cv::COLOR_BGR2HSV);
    std::vector<cv::Mat> ch;
    cv::split(hsv, ch);
    ch[1] = cv::min(ch[1] * k, 1.0);
    cv::merge(ch, hsv);
    cv::cvtColor(hsv, f, cv::COLOR_HSV2BGR);
    cv::Mat expected;
    f.convertTo(expected, CV_8U, 255.0);
    EXPECT_LE(cv::norm(out, expected, cv::NORM_INF), 1.0);
    // The grey band stays grey and unchanged.
    EXPECT_TRUE(identical(out(cv::Rect(0, 0, in.cols, 4)), in(cv::Rect(0, 0, in.cols, 4))));
  }
}

TEST(Post, QuantizeGivesAtMostNLevelsPerChannel) {
  cv::Mat ramp(16, 256, CV_8UC3);
  for (int x = 0; x < 256; ++x) ramp.col(x).setTo(cv::Scalar(x, 255 - x, (x * 5) % 256));
  for (int levels : {2, 4, 7}) {
    SCOPED_TRACE(levels);
    PostSettings p = test::postStepsOff();
    p.quantizeLevels = levels;
    const cv::Mat out = postProcess(ramp, {}, {}, p);
    std::vector<cv::Mat> ch;
    cv::split(out, ch);
    for (const cv::Mat& c : ch) {
      std::set<int> values(c.begin<uchar>(), c.end<uchar>());
      EXPECT_EQ(static_cast<int>(values.size()), levels);
      EXPECT_EQ(*values.begin(), 0);
      EXPECT_EQ(*values.rbegin(), 255);
    }
    // Each value goes to its nearest level.
    cv::Mat diff;
    cv::absdiff(out, ramp, diff);
    EXPECT_LE(cv::norm(diff, cv::NORM_INF), 255.0 / (levels - 1) / 2.0 + 1.0);
  }
  // Quantisation comes after saturation: still only the levels.
  PostSettings p = test::postStepsOff();
  p.quantizeLevels = 4;
  p.saturation = 1.5f;
  const cv::Mat out = postProcess(colourChart(), {}, {}, p);
  for (auto it = out.begin<cv::Vec3b>(); it != out.end<cv::Vec3b>(); ++it) {
    for (int c = 0; c < 3; ++c) ASSERT_EQ((*it)[c] % 85, 0);
  }
}

TEST(Post, EdgeDarkeningAtADepthStepLeavesFlatAreas) {
  const int w = 64, h = 48;
  const cv::Mat in(h, w, CV_8UC3, cv::Scalar(200, 180, 160));
  // Left half nearer (2.0) than the right (3.0); a gentle slope on both.
  cv::Mat depth(h, w, CV_32F);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) depth.at<float>(y, x) = (x < 32 ? 2.0f : 3.0f) + 0.002f * y;
  }
  PostSettings p = test::postStepsOff();
  p.edgeDarkening = true;
  p.edgeStrength = 0.5f;
  const cv::Mat out = postProcess(in, depth, {}, p);
  cv::Mat grey;
  cv::cvtColor(out, grey, cv::COLOR_BGR2GRAY);
  const double flat = cv::mean(grey(cv::Rect(0, 0, 8, h)))[0];
  // The line's peak: 1 - 0.5 x 0.69 (the blurred two-pixel line's 0.49 at
  // sigma 1.5, boosted 1.4) = 0.65 of the flat grey.
  for (int x : {31, 32}) EXPECT_LT(cv::mean(grey.col(x))[0], 0.7 * flat) << "column " << x;
  // Away from the step nothing changes at all.
  EXPECT_TRUE(identical(out(cv::Rect(0, 0, 26, h)), in(cv::Rect(0, 0, 26, h))));
  EXPECT_TRUE(identical(out(cv::Rect(38, 0, 26, h)), in(cv::Rect(38, 0, 26, h))));
  // Stronger darkens more.
  p.edgeStrength = 1.0f;
  cv::Mat strong;
  cv::cvtColor(postProcess(in, depth, {}, p), strong, cv::COLOR_BGR2GRAY);
  EXPECT_LT(cv::mean(strong.col(31))[0], cv::mean(grey.col(31))[0] - 10.0);
}

TEST(Post, EdgeDarkeningAtTheSilhouetteAndAtCreases) {
  const int n = 64;
  const cv::Mat in(n, n, CV_8UC3, cv::Scalar(220, 220, 220));
  // A square object (depth 2) on background (0); its normals fold by 90
  // degrees down the middle and by 10 degrees a quarter in.
  cv::Mat depth(n, n, CV_32F, cv::Scalar(0.0f));
  cv::Mat normal(n, n, CV_32FC3, cv::Scalar::all(0));
  const cv::Rect object(8, 8, 48, 48);
  depth(object).setTo(2.0f);
  const float s10 = std::sin(10.0f * 3.14159265f / 180.0f),
              c10 = std::cos(10.0f * 3.14159265f / 180.0f);
  normal(cv::Rect(8, 8, 12, 48)).setTo(cv::Scalar(0, 0, 1));
  normal(cv::Rect(20, 8, 12, 48)).setTo(cv::Scalar(s10, 0, c10));
  normal(cv::Rect(32, 8, 24, 48)).setTo(cv::Scalar(1, 0, 0));
  PostSettings p = test::postStepsOff();
  p.edgeDarkening = true;
  p.edgeStrength = 0.6f;

  auto luma = [](const cv::Mat& bgr, cv::Rect r) {
    cv::Mat g;
    cv::cvtColor(bgr(r), g, cv::COLOR_BGR2GRAY);
    return cv::mean(g)[0];
  };
  for (int variant = 0; variant < 3; ++variant) {
    const bool useDepth = variant != 1, useNormal = variant != 0;
    SCOPED_TRACE(useDepth ? (useNormal ? "depth + normal" : "depth") : "normal");
    const cv::Mat out =
        postProcess(in, useDepth ? depth : cv::Mat(), useNormal ? normal : cv::Mat(), p);
    // The silhouette, on the object's side and on the background's.
    EXPECT_LT(luma(out, cv::Rect(8, 20, 1, 24)), 180.0);
    EXPECT_LT(luma(out, cv::Rect(7, 20, 1, 24)), 180.0);
    // Far from it, on the background and inside the flat part: untouched.
    EXPECT_DOUBLE_EQ(luma(out, cv::Rect(0, 0, 4, n)), 220.0);
    EXPECT_DOUBLE_EQ(luma(out, cv::Rect(12, 14, 4, 36)), 220.0);
    // The 90 degree crease only where normals are used; 10 degrees is no edge.
    if (useNormal) {
      EXPECT_LT(luma(out, cv::Rect(31, 20, 2, 24)), 180.0);
    } else {
      EXPECT_DOUBLE_EQ(luma(out, cv::Rect(26, 14, 12, 36)), 220.0);
    }
    EXPECT_DOUBLE_EQ(luma(out, cv::Rect(17, 14, 6, 36)), 220.0);
  }
}

TEST(Post, EdgeDarkeningDoesNotDependOnThePixelsColumn) {
  // Normal edges are computed several pairs at a time with a scalar tail:
  // shifting the image by one column moves every pixel to another lane, and
  // the result must follow it (1 level for fused multiply-adds).
  const int w = 67, h = 24;
  cv::Mat normal(h, w, CV_32FC3);
  cv::randn(normal, cv::Scalar(0, 0, 1), cv::Scalar(0.35, 0.35, 0.1));
  normal(cv::Rect(30, 0, 9, h)).setTo(cv::Scalar::all(0));  // a background stripe
  const cv::Mat in(h, w, CV_8UC3, cv::Scalar(200, 200, 200));
  PostSettings p = test::postStepsOff();
  p.edgeDarkening = true;
  p.edgeStrength = 1.0f;
  const cv::Mat full = postProcess(in, {}, normal, p);
  const cv::Rect shifted(1, 0, w - 1, h);
  const cv::Mat part = postProcess(in(shifted), {}, normal(shifted), p);
  // Away from the left border, which moved (the outlier filter's median
  // and the blur replicate it), and up to the right one, where the scalar
  // tails are.
  const cv::Mat a = full(cv::Rect(7, 0, w - 7, h)), b = part(cv::Rect(6, 0, w - 7, h));
  EXPECT_LE(cv::norm(a, b, cv::NORM_INF), 1.0);
  EXPECT_LT(cv::mean(a)[0], 190.0);  // and there were edges to compare
}

TEST(Post, EdgeDarkeningNeedsAovsOfTheImagesSize) {
  const cv::Mat in(32, 32, CV_8UC3, cv::Scalar(100, 100, 100));
  PostSettings p = test::postStepsOff();
  p.edgeDarkening = true;
  // No AOVs: the step is skipped.
  EXPECT_TRUE(identical(postProcess(in, {}, {}, p), in));
  EXPECT_THROW(postProcess(in, cv::Mat(16, 16, CV_32F, cv::Scalar(1)), {}, p), UsageError);
  EXPECT_THROW(postProcess(in, {}, cv::Mat(32, 32, CV_32F, cv::Scalar(1)), p), UsageError);
  // Off, they are not even looked at.
  EXPECT_NO_THROW(postProcess(in, cv::Mat(16, 16, CV_32F), {}, test::postStepsOff()));
}

TEST(Post, GrainIsDeterministicPerSeedAndKeepsTheMean) {
  const cv::Mat in(128, 160, CV_8UC3, cv::Scalar(180, 170, 150));
  PostSettings p = test::postStepsOff();
  p.canvasGrain = true;
  p.grainStrength = 0.1f;
  const cv::Mat a = postProcess(in, {}, {}, p, 1);
  EXPECT_TRUE(identical(a, postProcess(in, {}, {}, p, 1)));
  const cv::Mat b = postProcess(in, {}, {}, p, 2);
  EXPECT_FALSE(identical(a, b));
  // Multiplicative, mean about 0, bounded by the strength.
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(cv::mean(a)[c], cv::mean(in)[c], 1.0);
  cv::Mat diff;
  cv::absdiff(a, in, diff);
  EXPECT_LE(cv::norm(diff, cv::NORM_INF), 0.1 * 180 + 1);
  cv::Scalar mean, sd;
  cv::meanStdDev(a, mean, sd);
  EXPECT_GT(sd[0], 2.0);  // visible
  // Stronger is rougher; another scale is another pattern.
  p.grainStrength = 0.2f;
  cv::Scalar mean2, sd2;
  cv::meanStdDev(postProcess(in, {}, {}, p, 1), mean2, sd2);
  EXPECT_GT(sd2[0], 1.7 * sd[0]);
  p.grainStrength = 0.1f;
  p.grainScale = 2.5f;
  EXPECT_FALSE(identical(a, postProcess(in, {}, {}, p, 1)));
  // A black image stays black (multiplicative), strength 0 changes nothing.
  const cv::Mat black(32, 32, CV_8UC3, cv::Scalar::all(0));
  EXPECT_TRUE(identical(postProcess(black, {}, {}, p, 1), black));
  p.grainStrength = 0.0f;
  EXPECT_TRUE(identical(postProcess(in, {}, {}, p, 1), in));
}

TEST(Post, GrainIsAPeriodicWeave) {
  // At scale 2 the weave repeats every 8 pixels: the grain's correlation
  // with itself shifted by 8 is much higher than by 4 (half a repeat).
  const cv::Mat in(256, 256, CV_8UC3, cv::Scalar(200, 200, 200));
  PostSettings p = test::postStepsOff();
  p.canvasGrain = true;
  p.grainStrength = 0.2f;
  p.grainScale = 2.0f;
  cv::Mat g;
  cv::cvtColor(postProcess(in, {}, {}, p, 7), g, cv::COLOR_BGR2GRAY);
  g.convertTo(g, CV_32F);
  g -= cv::mean(g)[0];
  auto corr = [&](int dx) {
    const cv::Mat a = g(cv::Rect(0, 0, 240, 256)), b = g(cv::Rect(dx, 0, 240, 256));
    return a.dot(b) / std::sqrt(a.dot(a) * b.dot(b));
  };
  EXPECT_GT(corr(8), 0.5);
  EXPECT_GT(corr(8), corr(4) + 0.3);
}

TEST(Post, OddSettingsNeverCrash) {
  const cv::Mat in = colourChart(40, 30);
  const cv::Mat depth(in.size(), CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  const cv::Mat normal(in.size(), CV_32FC3,
                       cv::Scalar::all(std::numeric_limits<float>::infinity()));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (float v : {nan, -1.0f, 0.0f, 1e9f, -1e9f}) {
    SCOPED_TRACE(v);
    PostSettings p;
    p.saturation = v;
    p.grainStrength = v;
    p.grainScale = v;
    p.edgeStrength = v;
    for (int levels : {-3, 1, 256, 100000}) {
      p.quantizeLevels = levels;
      const cv::Mat out = postProcess(in, depth, normal, p, 0xFFFFFFFFu);
      EXPECT_EQ(out.size(), in.size());
      EXPECT_EQ(out.type(), CV_8UC3);
    }
  }
  // Levels that mean "off" leave the image as it is.
  PostSettings p = test::postStepsOff();
  for (int levels : {-3, 0, 1, 256}) {
    p.quantizeLevels = levels;
    EXPECT_TRUE(identical(postProcess(in, {}, {}, p), in)) << levels;
  }
}

TEST(Post, WrongColourImageIsAUsageError) {
  EXPECT_THROW(postProcess(cv::Mat(), {}, {}, test::postStepsOff()), UsageError);
  EXPECT_THROW(postProcess(cv::Mat(8, 8, CV_8UC1), {}, {}, test::postStepsOff()), UsageError);
  EXPECT_THROW(postProcess(cv::Mat(8, 8, CV_32FC3), {}, {}, test::postStepsOff()), UsageError);
  // One pixel, every step on.
  EXPECT_NO_THROW(postProcess(cv::Mat(1, 1, CV_8UC3, cv::Scalar(9, 9, 9)),
                              cv::Mat(1, 1, CV_32F, cv::Scalar(1)),
                              cv::Mat(1, 1, CV_32FC3, cv::Scalar(0, 0, 1)), PostSettings{}));
}

TEST(Post, GoldenImageOfTheDefaults) {
  // A sphere with a box in front of it and a crease in the box, the default
  // settings (saturation, edge darkening, grain). CPU only and deterministic:
  // 2 levels for rounding differences of other CPUs' SIMD paths.
  const int n = 160;
  cv::Mat color(n, n, CV_8UC3, cv::Scalar(222, 237, 242));
  cv::Mat depth(n, n, CV_32F, cv::Scalar(0.0f)), normal(n, n, CV_32FC3, cv::Scalar::all(0));
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const float u = (x + 0.5f) / n * 2 - 1, v = (y + 0.5f) / n * 2 - 1;
      const float r2 = (u * u + v * v) / 0.6f;
      if (r2 < 1.0f) {
        const float z = std::sqrt(1.0f - r2);
        depth.at<float>(y, x) = 3.0f - z;
        normal.at<cv::Vec3f>(y, x) = cv::Vec3f(u / 0.775f, -v / 0.775f, z);
        color.at<cv::Vec3b>(y, x) =
            cv::Vec3b(cv::saturate_cast<uchar>(60 + 100 * z), cv::saturate_cast<uchar>(90 + 80 * z),
                      cv::saturate_cast<uchar>(180 + 60 * z));
      }
      if (u > 0.1f && u < 0.7f && v > 0.2f && v < 0.8f) {
        depth.at<float>(y, x) = 1.5f;
        const bool side = u > 0.4f;
        normal.at<cv::Vec3f>(y, x) = side ? cv::Vec3f(0.7071f, 0, 0.7071f) : cv::Vec3f(0, 0, 1);
        color.at<cv::Vec3b>(y, x) = side ? cv::Vec3b(30, 120, 70) : cv::Vec3b(40, 160, 90);
      }
    }
  }
  const cv::Mat out = postProcess(color, depth, normal, PostSettings{}, 1);
  cv::imwrite(outPath("post_defaults.png"), out);
  EXPECT_IMAGE_MATCHES(out, "post_defaults", (test::ImageTolerance{2, 0.0, 0.99}));
}

// postProcess at 512 x 512 with every step on, 20 frames: the same bytes
// every frame, although the grain is built by the first call and the
// scratch images are kept between calls. Its speed is measured by
// pbpr-bench and pbpr-microbench's BM_PostProcess, not here.
TEST(Post, At512EveryFrameIsTheSameBytes) {
  const int n = 512;
  cv::Mat color(n, n, CV_8UC3);
  cv::randu(color, 0, 256);
  cv::Mat depth(n, n, CV_32F, cv::Scalar(2.0f));
  cv::circle(depth, {n / 2, n / 2}, n / 3, cv::Scalar(1.5), cv::FILLED);
  depth(cv::Rect(0, 0, n / 4, n)).setTo(0.0f);
  cv::Mat normal(n, n, CV_32FC3, cv::Scalar(0, 0, 1));
  normal(cv::Rect(0, 0, n / 4, n)).setTo(cv::Scalar::all(0));
  PostSettings p;
  p.quantizeLevels = 6;
  const cv::Mat first = postProcess(color, depth, normal, p, 1);  // builds the grain
  ASSERT_EQ(first.size(), color.size());
  ASSERT_EQ(first.type(), CV_8UC3);
  EXPECT_FALSE(identical(first, color)) << "every step is on";
  const int frames = 20;
  std::vector<cv::Mat> out(frames);
  for (cv::Mat& frame : out) frame = postProcess(color, depth, normal, p, 1);
  const auto differing =
      std::count_if(out.begin(), out.end(), [&](const cv::Mat& m) { return !identical(m, first); });
  EXPECT_EQ(differing, 0) << "of " << frames << " frames";
}
