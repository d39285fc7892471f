// Clouds at the extremes of size and shape through pbpr-batch render and
// turntable: a cloud 1e-8 in radius or 8e8 across renders with its default
// camera as the same cloud at unit size does; a flat square and a line of
// points render what they are; a cloud of 1 or 2 points, which no surface
// fits, is refused naming the file (exit 1), and --effect points draws it.
// The clouds are made here and written with the library's PLY writer.
#include <gtest/gtest.h>

#include <pbpr/io.h>
#include <pbpr/point_cloud.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "image_compare.h"
#include "las_writer.h"
#include "run_process.h"

namespace fs = std::filesystem;
using pbpr::test::ProcessResult;
using pbpr::test::runProcess;

namespace {

constexpr int kSide = 96;

std::string scratch(const std::string& name) {
  return (fs::path(pbpr::test::scratchDir("degenerate_clouds")) / name).string();
}

ProcessResult batch(std::vector<std::string> args) {
  args.insert(args.begin(), PBPR_BATCH_EXE);
  return runProcess(args, {}, 300.0);
}

// A bumpy unit sphere (a Fibonacci spiral), in world coordinates.
std::vector<glm::dvec3> bumpySphere(int n = 6000) {
  std::vector<glm::dvec3> points;
  for (int i = 0; i < n; ++i) {
    const double phi = std::acos(1.0 - 2.0 * (i + 0.5) / n);
    const double theta = M_PI * (1.0 + std::sqrt(5.0)) * (i + 0.5);
    const double r = 1.0 + 0.08 * std::sin(5.0 * phi) * std::cos(3.0 * theta);
    points.push_back(r * glm::dvec3(std::cos(theta) * std::sin(phi),
                                    std::sin(theta) * std::sin(phi), std::cos(phi)));
  }
  return points;
}

// `points` x scale + offset as a PLY file (double coordinates where the
// offset is not 0); returns its path.
std::string writeCloud(const std::string& name, const std::vector<glm::dvec3>& points,
                       double scale = 1.0, glm::dvec3 offset = glm::dvec3(0.0)) {
  pbpr::PointCloud cloud;
  cloud.name = name;
  cloud.origin = offset;
  for (const glm::dvec3& p : points) cloud.positions.push_back(glm::vec3(p * scale));
  const std::string path = scratch(name);
  pbpr::writePointCloudPly(path, cloud);
  return path;
}

// The fraction of pixels unlike the top-left corner (the background).
double drawnFraction(const cv::Mat& image) {
  const cv::Vec3b corner = image.at<cv::Vec3b>(0, 0);
  int drawn = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      int d = 0;
      for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(p[c]) - int(corner[c])));
      drawn += d > 8 ? 1 : 0;
    }
  }
  return double(drawn) / double(image.total());
}

// Renders `input` at kSide x kSide with `effect`; expects exit 0.
cv::Mat render(const std::string& input, const std::string& effect, const std::string& png) {
  const std::string out = scratch(png);
  const ProcessResult r = batch({"render", input, "-o", out, "--effect", effect, "--width",
                                 std::to_string(kSide), "--height", std::to_string(kSide)});
  EXPECT_EQ(r.exitCode, 0) << input << ": " << r.err;
  return cv::imread(out);
}

void expectSameImage(const cv::Mat& actual, const cv::Mat& expected, const std::string& what) {
  ASSERT_FALSE(actual.empty()) << what;
  ASSERT_FALSE(expected.empty()) << what;
  // The same frame up to float rounding at the other scale (measured: a
  // few pixels 1 level apart under normal, under 1 % of the pixels 2 to
  // 17 levels under painterly, where a stroke's jitter rounds otherwise).
  const pbpr::test::ImageDiff d = pbpr::test::diffImages(actual, expected, 8);
  EXPECT_LT(d.meanAbsDiff, 0.5) << what;
  EXPECT_LT(d.failingFraction, 0.02) << what;
}

}  // namespace

TEST(DegenerateClouds, TinyAndHugeCloudsRenderAsTheUnitOne) {
  // Radius 1e-8 rendered the canvas alone (its camera stayed 3.2e-6 away),
  // beside (1, 2, 3) it was refused as 'all points at the same position'
  // and 8e8 across exited 2 ('the eye is 1.3e+09 from the target').
  const std::vector<glm::dvec3> sphere = bumpySphere();
  const std::string unit = writeCloud("unit.ply", sphere);
  const std::vector<std::string> scaled = {writeCloud("tiny.ply", sphere, 1e-8),
                                           writeCloud("tiny_off.ply", sphere, 1e-8, {1, 2, 3}),
                                           writeCloud("huge.ply", sphere, 4e8)};
  for (const std::string effect : {"normal", "painterly"}) {
    const cv::Mat expected = render(unit, effect, "unit_" + effect + ".png");
    ASSERT_FALSE(expected.empty());
    if (effect == "normal") {
      EXPECT_GT(drawnFraction(expected), 0.3);
    }
    for (const std::string& input : scaled) {
      const cv::Mat actual =
          render(input, effect, fs::path(input).stem().string() + "_" + effect + ".png");
      expectSameImage(actual, expected, input + " " + effect);
    }
  }
}

TEST(DegenerateClouds, AFlatSquareAndALineRenderWhatTheyAre) {
  std::vector<glm::dvec3> square, line;
  for (int i = 0; i < 60 * 60; ++i) square.push_back({i % 60 / 30.0 - 1, i / 60 / 30.0 - 1, 0.5});
  for (int i = 0; i < 300; ++i) line.push_back(glm::dvec3(1, 2, 3) * (i / 299.0));
  const std::string flat = writeCloud("flat.ply", square), lineFile = writeCloud("line.ply", line);
  EXPECT_GT(drawnFraction(render(flat, "normal", "flat.png")), 0.3);  // face on
  const double lineDrawn = drawnFraction(render(lineFile, "normal", "line.png"));
  EXPECT_GT(lineDrawn, 0.005);
  EXPECT_LT(lineDrawn, 0.3);
  EXPECT_FALSE(render(flat, "painterly", "flat_painted.png").empty());
  EXPECT_FALSE(render(lineFile, "painterly", "line_painted.png").empty());
}

TEST(DegenerateClouds, OneOrTwoPointsAreRefusedNamingTheFileAndDrawnAsPoints) {
  // They rendered a blank image with exit 0.
  const std::string one = writeCloud("one_point.ply", {{1, 2, 3}});
  const std::string two = writeCloud("two_points.ply", {{0, 0, 0}, {1, 1, 1}});
  for (const std::string& input : {one, two}) {
    for (const std::string effect : {"normal", "painterly"}) {
      const ProcessResult r = batch({"render", input, "-o", scratch("never.png"), "--effect",
                                     effect, "--width", "64", "--height", "64"});
      EXPECT_EQ(r.exitCode, 1) << r.err;
      EXPECT_NE(r.err.find(input), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("at least 3 points; the points effect draws fewer"), std::string::npos)
          << r.err;
    }
    EXPECT_GT(drawnFraction(render(input, "points", "dots.png")), 0.0) << input;
  }
  const ProcessResult r = batch({"turntable", one, "-o", scratch("one_turn"), "--frames", "2",
                                 "--width", "64", "--height", "64"});
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find(one), std::string::npos) << r.err;
}

TEST(DegenerateClouds, TurntablesOfTinyHugeFlatAndLineCloudsDrawEveryFrame) {
  const std::vector<glm::dvec3> sphere = bumpySphere(3000);
  std::vector<glm::dvec3> square, line;
  for (int i = 0; i < 40 * 40; ++i) square.push_back({i % 40 / 20.0 - 1, 0.5, i / 40 / 20.0 - 1});
  for (int i = 0; i < 200; ++i) line.push_back(glm::dvec3(1, 0.5, 0.2) * (i / 199.0));
  const std::vector<std::string> inputs = {
      writeCloud("turn_tiny.ply", sphere, 1e-8), writeCloud("turn_huge.ply", sphere, 4e8),
      writeCloud("turn_flat.ply", square), writeCloud("turn_line.ply", line)};
  for (const std::string& input : inputs) {
    const std::string folder = scratch(fs::path(input).stem().string());
    const ProcessResult r = batch({"turntable", input, "-o", folder, "--frames", "3", "--effect",
                                   "normal", "--width", "64", "--height", "64"});
    ASSERT_EQ(r.exitCode, 0) << input << ": " << r.err;
    for (const char* frame : {"frame_0000.png", "frame_0001.png", "frame_0002.png"}) {
      const cv::Mat image = cv::imread((fs::path(folder) / frame).string());
      ASSERT_FALSE(image.empty()) << input << " " << frame;
      EXPECT_GT(drawnFraction(image), 0.002) << input << " " << frame;
    }
  }
}

TEST(DegenerateClouds, ALasWhoseScalesAreMinusOneRenders) {
  // Integers of a sphere of radius 4e5 at scale 0.001, read at scale -1: a
  // sphere of radius 4e8, whose default camera render refused (exit 2).
  std::vector<pbpr::test::LasPoint> points;
  for (const glm::dvec3& p : bumpySphere(3000)) {
    pbpr::test::LasPoint q;
    q.xyz = p * 4e5;
    points.push_back(q);
  }
  pbpr::test::LasSpec spec;
  std::string bytes = pbpr::test::lasBytes(spec, points);
  const double minusOne[3] = {-1.0, -1.0, -1.0};
  std::memcpy(&bytes[pbpr::test::las_offsets::kScale], minusOne, sizeof minusOne);
  const std::string path =
      pbpr::test::writeScratchFile("degenerate_clouds", "minus_one.las", bytes);
  EXPECT_GT(drawnFraction(render(path, "normal", "minus_one.png")), 0.3);
}

TEST(DegenerateClouds, ATinyImageAndASparseCloudAreNotBlank) {
  // Their buffers (5 x 5, 2 x 2) are no larger than a stray island, and the
  // whole object was taken for one: the canvas alone with exit 0.
  const std::string sphere = writeCloud("small_image_sphere.ply", bumpySphere());
  const ProcessResult r = batch({"render", sphere, "-o", scratch("sphere_10.png"), "--effect",
                                 "normal", "--width", "10", "--height", "10"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_GT(drawnFraction(cv::imread(scratch("sphere_10.png"))), 0.2);
  std::vector<glm::dvec3> grid;
  for (int i = 0; i < 10; ++i) grid.push_back({i % 3, i / 3, 0.0});
  EXPECT_GT(drawnFraction(render(writeCloud("ten_points.ply", grid), "normal", "ten.png")), 0.2);
  // Three points, each alone in its buffer pixel however large s is: no
  // mesh joins them, and they are drawn as splats (the canvas alone before).
  const std::string three = writeCloud("three_points.ply", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  EXPECT_GT(drawnFraction(render(three, "normal", "three.png")), 0.2);
}

TEST(DegenerateClouds, ACloudTooFarFromZeroForACameraIsRefusedNamingTheFile) {
  // At 1e20, doubles are 16384 apart: an eye a few radii from a unit sphere
  // rounds by thousands of radii (the canvas alone, exit 0).
  const std::string far = scratch("far_sphere.ply");
  {
    const std::vector<glm::dvec3> sphere = bumpySphere(500);
    std::ofstream ply(far);  // ASCII, by hand: the library's writer refuses such a cloud too
    ply << "ply\nformat ascii 1.0\nelement vertex " << sphere.size()
        << "\nproperty double x\nproperty double y\nproperty double z\nend_header\n";
    ply.precision(17);
    for (const glm::dvec3& p : sphere) ply << p.x + 1e20 << " " << p.y << " " << p.z << "\n";
  }
  const ProcessResult r = batch({"render", far, "-o", scratch("far.png"), "--width", "32",
                                 "--height", "32"});
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find(far), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("too coarse for a camera"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(scratch("far.png")));
  // At 1e7 (geo-referenced coordinates) the same sphere renders.
  const std::string geo = writeCloud("geo_sphere.ply", bumpySphere(500), 1.0, {1e7, 0, 0});
  EXPECT_GT(drawnFraction(render(geo, "normal", "geo.png")), 0.05);
}
