// Explicit cameras at geo-referenced coordinates: a cloud
// at x = 500,000, y = 4,000,000 (UTM-like metres) written in double. 32-bit
// floats hold such coordinates in steps of 3 cm (x) and 25 cm (y): a float
// anywhere between the command line and the view matrix makes eyes a few
// millimetres apart give the same image. Eyes 8 mm apart must give
// different images, and the image must match that of the same cloud and
// camera moved to the origin.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "image_compare.h"
#include "run_process.h"

namespace fs = std::filesystem;
using pbpr::test::ProcessResult;
using pbpr::test::runProcess;

namespace {

const std::string kBatch = PBPR_BATCH_EXE;
const double kGeo[3] = {500000.0, 4000000.0, 50.0};

// A unit sphere of 20,000 points (a Fibonacci lattice) centred on `c`, as an
// ASCII PLY with double coordinates.
std::string spherePly(const double c[3]) {
  constexpr int kPoints = 20000;
  std::ostringstream out;
  out << "ply\nformat ascii 1.0\nelement vertex " << kPoints
      << "\nproperty double x\nproperty double y\nproperty double z\nend_header\n";
  char line[128];
  for (int i = 0; i < kPoints; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / kPoints;
    const double r = std::sqrt(1.0 - z * z);
    const double phi = i * 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
    std::snprintf(line, sizeof line, "%.6f %.6f %.6f\n", c[0] + r * std::cos(phi),
                  c[1] + r * std::sin(phi), c[2] + z);
    out << line;
  }
  return out.str();
}

std::string vec(const double c[3], double dx, double dy, double dz) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.4f,%.4f,%.4f", c[0] + dx, c[1] + dy, c[2] + dz);
  return buf;
}

// The normal effect (pass one alone: no stroke randomness to hide a step)
// of `ply` from eye = centre + (2.5 + dx, 0.6, 0.8), looking at the centre.
cv::Mat render(const std::string& ply, const double centre[3], double dx, const std::string& name,
               const std::string& how = "--eye") {
  const std::string png = (fs::path(pbpr::test::scratchDir("geo_cameras")) / name).string();
  std::vector<std::string> args = {kBatch,   "render",  ply,   "-o",       png,  "--effect",
                                   "normal", "--width", "160", "--height", "160"};
  const std::string eye = vec(centre, 2.5 + dx, 0.6, 0.8);
  const std::string target = vec(centre, 0.0, 0.0, 0.0);
  if (how == "--eye") {
    args.insert(args.end(), {"--eye", eye, "--target", target});
  } else {  // a style camera, through --set
    args.insert(args.end(),
                {"--set", "camera.eye=[" + eye + "]", "--set", "camera.target=[" + target + "]"});
  }
  const ProcessResult r = runProcess(args);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return cv::imread(png, cv::IMREAD_COLOR);
}

}  // namespace

TEST(GeoCameras, EyesMillimetresApartGiveDifferentImagesAndMatchTheOrigin) {
  const double zero[3] = {0.0, 0.0, 0.0};
  const std::string geo = pbpr::test::writeScratchFile("geo_cameras", "geo.ply", spherePly(kGeo));
  const std::string near = pbpr::test::writeScratchFile("geo_cameras", "near.ply", spherePly(zero));

  std::vector<cv::Mat> steps;
  for (int mm : {0, 8, 16, 24}) {
    steps.push_back(render(geo, kGeo, mm / 1000.0, "geo_" + std::to_string(mm) + ".png"));
    ASSERT_FALSE(steps.back().empty());
  }
  for (std::size_t i = 1; i < steps.size(); ++i) {
    EXPECT_FALSE(pbpr::test::identical(steps[i - 1], steps[i]))
        << "eyes " << (i - 1) * 8 << " and " << i * 8 << " mm from x = 500,002.5 gave one image";
  }
  // A style camera takes the same path.
  const cv::Mat styled = render(geo, kGeo, 0.008, "geo_set_8.png", "--set");
  EXPECT_TRUE(pbpr::test::identical(styled, steps[1]));

  // The same cloud and camera at 0. The two clouds' points differ by the
  // float rounding of their offsets from their origins (~1e-7 m), so the
  // images agree but for a pixel's rasterization here and there.
  // Measured: identical.
  const cv::Mat atZero = render(near, zero, 0.008, "near_8.png");
  ASSERT_FALSE(atZero.empty());
  const pbpr::test::ImageDiff d = pbpr::test::diffImages(steps[1], atZero, 8);
  EXPECT_LE(d.failingFraction, 0.002) << "max " << d.maxAbsDiff << ", mean " << d.meanAbsDiff;
  EXPECT_LE(d.meanAbsDiff, 0.5);
}
