#pragma once
// The image-diff harness.
//
//   EXPECT_IMAGE_MATCHES(image, "points_sphere", tolerance);
//
// compares `image` with tests/baselines/points_sphere.png. A pixel fails when
// any channel differs by more than tolerance.maxAbsDiff (in the image's own
// units: 0-255 for 8-bit, 0-65535 for 16-bit); the comparison fails when
// more than tolerance.maxFailingFraction of the pixels fail, or when SSIM
// (OpenCV quality module, mean over channels) drops below tolerance.minSsim.
// On failure it records file and line and writes NAME.actual.png,
// NAME.expected.png and NAME.diff.png under <build>/tests/image-diffs/.
//
// Baselines change only when PBPR_UPDATE_BASELINES=1 is set (see
// scripts/update-baselines.sh): then the image is written as the new
// baseline, the path printed and appended to
// <build>/tests/baselines-written.txt, and the check passes.

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <string>

namespace pbpr::test {

struct ImageTolerance {
  int maxAbsDiff = 0;
  double maxFailingFraction = 0.0;
  double minSsim = -1.0;  ///< < 0: SSIM not checked
};

struct ImageDiff {
  double maxAbsDiff = 0.0;
  double meanAbsDiff = 0.0;
  double failingFraction = 0.0;
  double ssim = 1.0;
  double psnr = 0.0;  ///< dB; +inf for identical images
};

/// Whether two images are the same: size, type and every value.
bool identical(const cv::Mat& a, const cv::Mat& b);

/// The figures for two images of equal size and type (throws otherwise).
ImageDiff diffImages(const cv::Mat& actual, const cv::Mat& expected, int pixelThreshold);

::testing::AssertionResult compareWithBaseline(const cv::Mat& actual, const std::string& name,
                                               const ImageTolerance& tolerance, const char* file,
                                               int line);

/// Where tests write what they make: <build>/tests/output (created).
std::string outputDir();

/// The file NAME in outputDir().
std::string outputPath(const std::string& name);

/// An empty folder <build>/tests/output/NAME, made anew on first use in
/// this process (later calls return the same one).
std::string scratchDir(const std::string& name);

/// Writes `bytes` to scratchDir(folder)/name; returns the path.
std::string writeScratchFile(const std::string& folder, const std::string& name,
                             const std::string& bytes);

/// Folder of the real scans (PBPR_DATA_DIR); empty when absent.
std::string dataDir();

}  // namespace pbpr::test

#define EXPECT_IMAGE_MATCHES(image, name, tolerance) \
  EXPECT_TRUE(::pbpr::test::compareWithBaseline((image), (name), (tolerance), __FILE__, __LINE__))
#define ASSERT_IMAGE_MATCHES(image, name, tolerance) \
  ASSERT_TRUE(::pbpr::test::compareWithBaseline((image), (name), (tolerance), __FILE__, __LINE__))
