// Colour by attribute and normals from the file as a user runs them:
// pbpr-batch render/turntable with --color, --colormap, --color-range,
// --color-values, --elevation-axis and --normals file; the exit codes of a
// missing attribute (1) and of bad values (2); laspy's LAS files (when
// PBPR_DATA_DIR has them) by intensity and by class: not blank, several
// colours.
#include <gtest/gtest.h>
#include <pbpr/coloring.h>
#include <pbpr/error.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <string>
#include <vector>

#include "image_compare.h"
#include "las_writer.h"
#include "run_process.h"

using pbpr::test::ProcessResult;
namespace fs = std::filesystem;

namespace {

ProcessResult batch(std::vector<std::string> args) {
  args.insert(args.begin(), PBPR_BATCH_EXE);
  return pbpr::test::runProcess(args, {}, 300.0);
}

std::string out(const std::string& name) {
  const fs::path dir = fs::path(pbpr::test::outputDir()) / "color_cli";
  fs::create_directories(dir);
  return (dir / name).string();
}

// Colours of the image that are not the background (white) or the canvas,
// quantised to 32 levels a channel.
std::set<int> coloursOf(const cv::Mat& bgr, const cv::Vec3b& background) {
  std::set<int> colours;
  for (int y = 0; y < bgr.rows; ++y) {
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b c = bgr.at<cv::Vec3b>(y, x);
      if (cv::norm(cv::Vec3i(c) - cv::Vec3i(background), cv::NORM_INF) < 12) continue;
      colours.insert((c[2] / 32) * 64 + (c[1] / 32) * 8 + c[0] / 32);
    }
  }
  return colours;
}

// How many pixels lie within `tolerance` of `rgb` in every channel.
int pixelsNear(const cv::Mat& bgr, const glm::u8vec3& rgb, int tolerance) {
  int n = 0;
  for (int y = 0; y < bgr.rows; ++y) {
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b c = bgr.at<cv::Vec3b>(y, x);
      n += std::abs(c[2] - rgb.r) <= tolerance && std::abs(c[1] - rgb.g) <= tolerance &&
           std::abs(c[0] - rgb.b) <= tolerance;
    }
  }
  return n;
}

std::string lasDir() {
  const std::string d = pbpr::test::dataDir();
  return d.empty() ? std::string() : (fs::path(d) / "las").string();
}

}  // namespace

TEST(ColorCli, AMissingAttributeIsExit1NamingTheCloudAndTheAttribute) {
  const ProcessResult r = batch({"render", "builtin:sphere", "--color", "intensity", "-o",
                                 out("missing.png"), "--width", "64", "--height", "64"});
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("builtin:sphere has no intensity (it has: rgb, scan"), std::string::npos)
      << r.err;
  const ProcessResult n = batch({"render", "builtin:sphere", "--normals", "file", "-o",
                                 out("missing_normals.png"), "--width", "64", "--height", "64"});
  EXPECT_EQ(n.exitCode, 1) << n.err;
  EXPECT_NE(n.err.find("builtin:sphere has no normals"), std::string::npos) << n.err;
}

TEST(ColorCli, BadNamesAndRangesAreUsageErrors) {
  const std::vector<std::vector<std::string>> cases = {
      {"--colormap", "nope"},    {"--color", "height"},          {"--color-range", "50,10"},
      {"--color-range", "2"},    {"--color-range", "a,b"},       {"--color-values", "5,1"},
      {"--elevation-axis", "w"}, {"--set", "eibpr.colormap=no"}, {"--normals", "files"}};
  for (const auto& c : cases) {
    std::vector<std::string> args = {"render", "builtin:sphere", "-o", out("bad.png")};
    args.insert(args.end(), c.begin(), c.end());
    const ProcessResult r = batch(args);
    EXPECT_EQ(r.exitCode, 2) << c[0] << " " << c[1] << ": " << r.err;
  }
  const ProcessResult r =
      batch({"render", "builtin:sphere", "--colormap", "nope", "-o", out("x.png")});
  EXPECT_NE(r.err.find("turbo, viridis, inferno, magma"), std::string::npos) << r.err;
}

TEST(ColorCli, EqualColorValuesAreRefusedNamingTheOption) {
  // 5,5 fell back to the percentiles silently (exit 0), though the message
  // for 5,1 says MIN < MAX; 0,0 is the percentiles.
  const ProcessResult flag = batch({"render", "builtin:sphere", "--color", "elevation",
                                    "--color-values", "5,5", "-o", out("never.png")});
  EXPECT_EQ(flag.exitCode, 2) << flag.err;
  EXPECT_NE(flag.err.find("--color-values: the colour values must be MIN,MAX with MIN < MAX"),
            std::string::npos)
      << flag.err;
  EXPECT_NE(flag.err.find("got 5,5"), std::string::npos) << flag.err;  // as typed
  const ProcessResult key = batch({"render", "builtin:sphere", "--color", "elevation", "--set",
                                   "eibpr.color_values=5,5", "-o", out("never.png")});
  EXPECT_EQ(key.exitCode, 2) << key.err;
  EXPECT_NE(key.err.find("eibpr.color_values: the colour values must be MIN,MAX"),
            std::string::npos)
      << key.err;
  pbpr::ColorSettings percentiles;
  EXPECT_NO_THROW(percentiles.validate()) << "0,0: the percentiles";
  pbpr::ColorSettings equal;
  equal.values = {5.0f, 5.0f};
  EXPECT_THROW(equal.validate(), pbpr::UsageError);
}

// A generated LAS "terrain" of ground (class 2) and a building (class 6),
// both on the command line and in a turntable's frames.
TEST(ColorCli, ClassesOfAGeneratedLasGiveTheirColoursInRenderAndTurntable) {
  std::vector<pbpr::test::LasPoint> points;
  for (int j = 0; j < 150; ++j) {
    for (int i = 0; i < 150; ++i) {
      pbpr::test::LasPoint p;
      const bool building = i > 60 && i < 100 && j > 50 && j < 90;
      p.xyz = glm::dvec3(500000.0 + i * 0.5, 4100000.0 + j * 0.5, building ? 212.0 : 200.0);
      p.classification = building ? 6 : 2;
      p.intensity = static_cast<std::uint16_t>(building ? 4000 : 1000);
      points.push_back(p);
    }
  }
  pbpr::test::LasSpec spec;
  spec.pointFormat = 1;
  spec.offset = glm::dvec3(500000.0, 4100000.0, 0.0);
  const std::string las =
      pbpr::test::writeScratchFile("color_cli", "terrain.las", pbpr::test::lasBytes(spec, points));
  const ProcessResult r =
      batch({"render", las, "--color", "classification", "--effect", "normal", "--set",
             "eibpr.diffuse=0", "--set", "eibpr.specular=0", "--set", "eibpr.ambient=1", "-o",
             out("terrain_classes.png"), "--width", "128", "--height", "128"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const cv::Mat img = cv::imread(out("terrain_classes.png"));
  EXPECT_GT(pixelsNear(img, pbpr::classificationColor(2), 3), 1000) << "ground";
  EXPECT_GT(pixelsNear(img, pbpr::classificationColor(6), 3), 200) << "the building";

  const fs::path dir = out("turntable_elevation");
  fs::remove_all(dir);
  const ProcessResult t =
      batch({"turntable", las, "-o", dir.string(), "--frames", "2", "--width", "96", "--height",
             "96", "--color", "elevation", "--colormap", "viridis"});
  ASSERT_EQ(t.exitCode, 0) << t.err;
  std::size_t frames = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".png" || e.path().filename().string().find("frame") != 0) continue;
    ++frames;
    EXPECT_GE(coloursOf(cv::imread(e.path().string()), cv::Vec3b(222, 237, 242)).size(), 4u)
        << e.path() << ": the ground and the roof in two viridis colours, and strokes between";
  }
  EXPECT_EQ(frames, 2u);
}

TEST(ColorCli, LaspysFilesByIntensityAndByClassAreNotBlank) {
  const std::string dir = lasDir();
  if (dir.empty() || !fs::is_directory(dir))
    GTEST_SKIP() << "real data not found (PBPR_DATA_DIR=" PBPR_TEST_DATA_DIR ")";
  for (const char* name : {"simple.las", "autzen.las"}) {
    SCOPED_TRACE(name);
    const std::string las = (fs::path(dir) / name).string();
    for (const char* mode : {"intensity", "classification"}) {
      SCOPED_TRACE(mode);
      const std::string png = out(std::string(name) + "_" + mode + ".png");
      const ProcessResult r = batch({"render", las, "--color", mode, "--effect", "normal", "-o",
                                     png, "--width", "160", "--height", "160"});
      ASSERT_EQ(r.exitCode, 0) << r.err;
      const std::size_t colours = coloursOf(cv::imread(png), cv::Vec3b(255, 255, 255)).size();
      EXPECT_GE(colours, std::string(mode) == "intensity" ? 4u : 2u);
    }
  }
}
