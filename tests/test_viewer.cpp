// pbpr-viewer on the test binary's own Xvfb (display_test_main.cpp),
// scripted and run directly, so each exit code is the viewer's: the
// screenshot holds the rendered object and the UI panel; a preset the viewer
// saves renders the same image in pbpr-batch; clouds 1e-8 in radius and 8e8
// across show as at unit size; a load that fails exits 1; a COPC file
// streams; an E57 file shows as its points written as PLY do; a palette from
// a painting is saved with the style.
#include <gtest/gtest.h>

#include <pbpr/io.h>
#include <pbpr/point_cloud.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "image_compare.h"
#include "run_process.h"
#include "viewer_process.h"

namespace fs = std::filesystem;
using pbpr::test::outputPath;
using pbpr::test::ProcessResult;
using pbpr::test::runProcess;
using pbpr::test::runViewer;

TEST(Viewer, ScreenshotShowsTheObjectAndThePanel) {
  const std::string shot = outputPath("viewer_shot.png");
  fs::remove(shot);
  const ProcessResult r = runViewer({"builtin:scene", "--frames", "3", "--screenshot", shot,
                                     "--width", "800", "--height", "600"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const cv::Mat img = cv::imread(shot);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 800);
  EXPECT_EQ(img.rows, 600);
  // The panel: ImGui's dark window at the top left.
  const cv::Scalar panel = cv::mean(img(cv::Rect(20, 60, 200, 200)));
  EXPECT_LT(panel[0] + panel[1] + panel[2], 3 * 90.0) << "the UI panel should be dark there";
  // The object: saturated paint right of the panel (the canvas and the UI
  // are grey or cream).
  cv::Mat hsv;
  cv::cvtColor(img(cv::Rect(400, 0, 400, 600)), hsv, cv::COLOR_BGR2HSV);
  std::vector<cv::Mat> channels;
  cv::split(hsv, channels);
  const double saturated = cv::countNonZero(channels[1] > 80) / double(hsv.total());
  EXPECT_GT(saturated, 0.05)
      << "the painted object should cover part of the window";  // measured 0.11
  // Not a single-colour frame.
  cv::Scalar mean, stddev;
  cv::meanStdDev(img, mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 30.0);
}

TEST(Viewer, ALargeCloudShowsAFirstLevelThenTheWhole) {
  // Above 2 M points the loading thread hands over a first level (every
  // k-th point) before the whole cloud is prepared; the scripted
  // screenshot waits for the whole one.
  const std::string shot = outputPath("viewer_large.png");
  fs::remove(shot);
  const ProcessResult r = runViewer({"builtin:dense:2500000", "--frames", "2", "--screenshot", shot,
                                     "--width", "640", "--height", "480"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("first level of"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("2500000 points)"), std::string::npos) << r.err;
  cv::Mat img = cv::imread(shot);
  ASSERT_FALSE(img.empty());
  cv::Scalar mean, stddev;
  cv::meanStdDev(img(cv::Rect(400, 0, 240, 480)), mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 30.0) << "the cloud should be drawn";
}

TEST(Viewer, ACopcFileStreamsWithItsNodeCount) {
  // One .copc.laz is streamed: frames draw while its nodes arrive, and the
  // scripted run's last line says how many of the wanted nodes are in.
  const std::string copc = outputPath("viewer_stream.copc.laz"),
                    shot = outputPath("viewer_stream.png");
  const ProcessResult made =
      runProcess({PBPR_BATCH_EXE, "convert", "builtin:dense:300000", "-o", copc});
  ASSERT_EQ(made.exitCode, 0) << made.err;
  fs::remove(shot);
  const ProcessResult r = runViewer({copc, "--frames", "20", "--save-render", shot, "--width",
                                     "640", "--height", "480", "--memory-limit", "256M"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("300000 points)"), std::string::npos) << r.err;
  const bool counted = r.err.find("pbpr-viewer: streaming ") != std::string::npos ||
                       r.err.find(" nodes in memory (") != std::string::npos;
  EXPECT_TRUE(counted) << r.err;
  EXPECT_NE(r.err.find(" of 256 MiB)"), std::string::npos) << r.err;
  cv::Mat img = cv::imread(shot);
  ASSERT_FALSE(img.empty());
  cv::Scalar mean, stddev;
  cv::meanStdDev(img, mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 30.0) << "the cloud should be drawn";
}

TEST(Viewer, SavedPresetRendersTheSameInPbprBatch) {
  const std::string style = outputPath("viewer_style.json"),
                    render = outputPath("viewer_render.png"),
                    batch = outputPath("viewer_batch.png");
  const ProcessResult r =
      runViewer({"builtin:scene", "--frames", "2", "--save-style", style, "--save-render", render,
                 "--width", "480", "--height", "360", "--style", "impasto"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const ProcessResult b =
      runProcess({PBPR_BATCH_EXE, "render", "builtin:scene", "--style", style, "-o", batch});
  ASSERT_EQ(b.exitCode, 0) << b.err;
  const cv::Mat a = cv::imread(render), c = cv::imread(batch);
  ASSERT_EQ(a.size(), c.size());
  // The same pipeline and settings on the same driver: tiny differences
  // only (the viewer renders with profiling marks, the batch without).
  const pbpr::test::ImageDiff d = pbpr::test::diffImages(a, c, 8);
  std::cout << "viewer vs batch: " << d.failingFraction * 100 << "% of pixels over 8 levels, SSIM "
            << d.ssim << "\n";
  EXPECT_LT(d.failingFraction, 0.01);
  EXPECT_GT(d.ssim, 0.98);
}

// --palette-from: the style the viewer saves carries the palette and paints
// as pbpr-batch does; an image that is not there exits 1 naming it.
TEST(Viewer, PaletteFromAPaintingIsSavedAndPaintsAsInPbprBatch) {
  const std::string style = outputPath("viewer_palette_style.json"),
                    render = outputPath("viewer_palette_render.png"),
                    batch = outputPath("viewer_palette_batch.png");
  const ProcessResult r =
      runViewer({"builtin:scene", "--frames", "2", "--save-style", style, "--save-render", render,
                 "--width", "480", "--height", "360", "--palette-from", "harvest"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const ProcessResult b =
      runProcess({PBPR_BATCH_EXE, "render", "builtin:scene", "--style", style, "-o", batch});
  ASSERT_EQ(b.exitCode, 0) << b.err;
  const pbpr::test::ImageDiff d = pbpr::test::diffImages(cv::imread(render), cv::imread(batch), 8);
  std::cout << "viewer vs batch with a palette: " << d.failingFraction * 100
            << "% of pixels over 8 levels, SSIM " << d.ssim << "\n";
  EXPECT_LT(d.failingFraction, 0.01);
  EXPECT_GT(d.ssim, 0.98);
  const ProcessResult bad =
      runViewer({"builtin:scene", "--frames", "2", "--palette-from", "/no/such/painting.png"});
  EXPECT_EQ(bad.exitCode, 1) << bad.err;
  EXPECT_NE(bad.err.find("/no/such/painting.png: no such file"), std::string::npos) << bad.err;
}

TEST(Viewer, FailedLoadExits1) {
  const ProcessResult r =
      runViewer({"/no/such/scan.ply", "--frames", "2", "--screenshot", outputPath("never.png")});
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("/no/such/scan.ply"), std::string::npos) << r.err;
}

namespace {

// A bumpy unit sphere x scale, written with the library's PLY writer.
std::string sphereFile(const std::string& name, double scale) {
  pbpr::PointCloud cloud;
  cloud.name = name;
  const int n = 6000;
  for (int i = 0; i < n; ++i) {
    const double phi = std::acos(1.0 - 2.0 * (i + 0.5) / n);
    const double theta = M_PI * (1.0 + std::sqrt(5.0)) * (i + 0.5);
    const double r = scale * (1.0 + 0.08 * std::sin(5.0 * phi) * std::cos(3.0 * theta));
    cloud.positions.push_back(
        glm::vec3(r * glm::dvec3(std::cos(theta) * std::sin(phi), std::sin(theta) * std::sin(phi),
                                 std::cos(phi))));
  }
  const std::string path = outputPath(name);
  pbpr::writePointCloudPly(path, cloud);
  return path;
}

cv::Mat viewerRender(const std::string& input, const std::string& png) {
  const std::string render = outputPath(png);
  fs::remove(render);
  const ProcessResult r = runViewer(
      {input, "--frames", "2", "--save-render", render, "--width", "320", "--height", "240"});
  EXPECT_EQ(r.exitCode, 0) << input << ": " << r.err;
  return cv::imread(render);
}

}  // namespace

TEST(Viewer, TinyAndHugeCloudsShowAsTheUnitOne) {
  // Radius 1e-8 showed the canvas alone; 8e8 across, no image (the camera
  // refused, the status window said so).
  const cv::Mat unit = viewerRender(sphereFile("viewer_unit.ply", 1.0), "viewer_unit.png");
  ASSERT_FALSE(unit.empty());
  for (const double scale : {1e-8, 4e8}) {
    const std::string name = scale < 1.0 ? "viewer_tiny" : "viewer_huge";
    const cv::Mat view = viewerRender(sphereFile(name + ".ply", scale), name + ".png");
    ASSERT_FALSE(view.empty()) << name;
    // The same frame up to float rounding at the other scale (the CLI's
    // renders: under 2 % of the pixels more than 8 levels apart).
    const pbpr::test::ImageDiff d = pbpr::test::diffImages(view, unit, 8);
    EXPECT_LT(d.failingFraction, 0.02) << name;
    EXPECT_GT(d.ssim, 0.98) << name;
  }
}

// An E57 file loads in the viewer as a file dropped on it does (startLoad):
// the same frame as its points written as PLY.
TEST(Viewer, AnE57FileShowsAsItsPointsDo) {
  const std::string e57 = pbpr::test::dataDir() + "/e57/bunnyDouble.e57";
  if (pbpr::test::dataDir().empty() || !fs::exists(e57)) GTEST_SKIP() << "shared data not found";
  pbpr::LoadOptions options;
  options.computeSamplingInterval = false;
  const std::string ply = outputPath("viewer_e57_twin.ply");
  pbpr::writePointCloudPly(ply, pbpr::loadInputs({e57}, options));
  const cv::Mat fromE57 = viewerRender(e57, "viewer_e57.png");
  const cv::Mat fromPly = viewerRender(ply, "viewer_e57_twin.png");
  ASSERT_FALSE(fromE57.empty());
  ASSERT_FALSE(fromPly.empty());
  // The same points: the same frame, up to the software rasterizer's
  // threads (under 2 % of the pixels more than 8 levels apart).
  const pbpr::test::ImageDiff d = pbpr::test::diffImages(fromE57, fromPly, 8);
  EXPECT_LT(d.failingFraction, 0.02);
  EXPECT_GT(d.ssim, 0.98);
}

TEST(Viewer, AFlatCloudAndALineShowAndOnePointIsRefusedNamingIt) {
  pbpr::PointCloud flat, line, one;
  for (int i = 0; i < 60 * 60; ++i)
    flat.positions.push_back({i % 60 / 30.0f - 1, i / 60 / 30.0f - 1, 0.5f});
  for (int i = 0; i < 300; ++i) line.positions.push_back(glm::vec3(1, 2, 3) * (i / 299.0f));
  one.positions.push_back({1.0f, 2.0f, 3.0f});
  const std::string flatFile = outputPath("viewer_flat.ply"),
                    lineFile = outputPath("viewer_line.ply"),
                    oneFile = outputPath("viewer_one.ply");
  pbpr::writePointCloudPly(flatFile, flat);
  pbpr::writePointCloudPly(lineFile, line);
  pbpr::writePointCloudPly(oneFile, one);
  for (const std::string& input : {flatFile, lineFile}) {
    const cv::Mat view = viewerRender(input, fs::path(input).stem().string() + ".png");
    ASSERT_FALSE(view.empty()) << input;
    cv::Scalar mean, stddev;
    cv::meanStdDev(view, mean, stddev);
    EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 15.0) << input << ": not the canvas alone";
  }
  // One point rendered the canvas alone; the status window (and a scripted
  // run's stderr) names the file and what the points effect does.
  const std::string render = outputPath("viewer_one.png");
  fs::remove(render);
  const ProcessResult r = runViewer({oneFile, "--frames", "2", "--save-render", render});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find(oneFile + ": 1 point: the surface effects"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(render));
}
