#include "image_compare.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/quality/qualityssim.hpp>
#include <sstream>

namespace fs = std::filesystem;

namespace pbpr::test {
namespace {

bool updating() {
  const char* v = std::getenv("PBPR_UPDATE_BASELINES");
  return v != nullptr && *v != '\0' && std::string(v) != "0";
}

fs::path diffDir() {
  fs::path d = fs::path(PBPR_TEST_BINARY_DIR) / "image-diffs";
  fs::create_directories(d);
  return d;
}

cv::Mat to8Bit(const cv::Mat& m) {
  if (m.depth() == CV_8U) return m;
  cv::Mat out;
  const double scale = m.depth() == CV_16U ? 1.0 / 257.0 : 255.0;
  m.convertTo(out, CV_8U, scale);
  return out;
}

}  // namespace

std::string outputDir() {
  fs::path d = fs::path(PBPR_TEST_BINARY_DIR) / "output";
  fs::create_directories(d);
  return d.string();
}

std::string outputPath(const std::string& name) {
  return (fs::path(outputDir()) / name).string();
}

std::string scratchDir(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::string> made;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = made.find(name);
  if (it != made.end()) return it->second;
  const fs::path p = fs::path(outputDir()) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return made[name] = p.string();
}

std::string writeScratchFile(const std::string& folder, const std::string& name,
                             const std::string& bytes) {
  const fs::path p = fs::path(scratchDir(folder)) / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p.string();
}

std::string dataDir() {
  std::error_code ec;
  return fs::is_directory(PBPR_TEST_DATA_DIR, ec) ? std::string(PBPR_TEST_DATA_DIR) : std::string();
}

bool identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

ImageDiff diffImages(const cv::Mat& actual, const cv::Mat& expected, int pixelThreshold) {
  CV_Assert(actual.size() == expected.size() && actual.type() == expected.type());
  ImageDiff d;
  cv::Mat absDiff;
  cv::absdiff(actual, expected, absDiff);
  cv::Mat perPixelMax = absDiff.reshape(1, absDiff.rows * absDiff.cols);
  cv::reduce(perPixelMax, perPixelMax, 1, cv::REDUCE_MAX);
  double maxVal = 0.0;
  cv::minMaxLoc(perPixelMax, nullptr, &maxVal);
  d.maxAbsDiff = maxVal;
  const cv::Scalar meanPerChannel = cv::mean(absDiff);
  double sum = 0.0;
  for (int c = 0; c < absDiff.channels(); ++c) sum += meanPerChannel[c];
  d.meanAbsDiff = sum / absDiff.channels();
  cv::Mat failing = perPixelMax > pixelThreshold;
  d.failingFraction =
      static_cast<double>(cv::countNonZero(failing)) / static_cast<double>(actual.total());
  const cv::Mat a8 = to8Bit(actual);
  const cv::Mat e8 = to8Bit(expected);
  const cv::Scalar ssim = cv::quality::QualitySSIM::compute(a8, e8, cv::noArray());
  double ssimSum = 0.0;
  const int channels = std::min(a8.channels(), 4);
  for (int c = 0; c < channels; ++c) ssimSum += ssim[c];
  d.ssim = ssimSum / channels;
  d.psnr = cv::PSNR(a8, e8);
  return d;
}

::testing::AssertionResult compareWithBaseline(const cv::Mat& actual, const std::string& name,
                                               const ImageTolerance& tol, const char* file,
                                               int line) {
  const fs::path baseline = fs::path(PBPR_BASELINE_DIR) / (name + ".png");
  const std::string where = std::string(file) + ":" + std::to_string(line);
  if (actual.empty())
    return ::testing::AssertionFailure() << where << ": image '" << name << "' is empty";

  if (updating()) {
    fs::create_directories(baseline.parent_path());
    if (!cv::imwrite(baseline.string(), actual)) {
      return ::testing::AssertionFailure() << where << ": cannot write baseline " << baseline;
    }
    std::cout << "baseline written: " << baseline.string() << "\n";
    std::ofstream(fs::path(PBPR_TEST_BINARY_DIR) / "baselines-written.txt", std::ios::app)
        << baseline.string() << "\n";
    return ::testing::AssertionSuccess();
  }

  const fs::path dir = diffDir();
  const fs::path actualPath = dir / (name + ".actual.png");
  const cv::Mat expected = cv::imread(baseline.string(), cv::IMREAD_UNCHANGED);
  if (expected.empty()) {
    cv::imwrite(actualPath.string(), actual);
    return ::testing::AssertionFailure()
           << where << ": no baseline " << baseline << " (the image made is " << actualPath
           << "; look at it, then run scripts/update-baselines.sh)";
  }
  if (expected.size() != actual.size() || expected.type() != actual.type()) {
    cv::imwrite(actualPath.string(), actual);
    return ::testing::AssertionFailure()
           << where << ": '" << name << "' is " << actual.cols << " x " << actual.rows << " type "
           << actual.type() << ", baseline is " << expected.cols << " x " << expected.rows
           << " type " << expected.type() << " (actual written to " << actualPath << ")";
  }

  const ImageDiff d = diffImages(actual, expected, tol.maxAbsDiff);
  const bool tooMany = d.failingFraction > tol.maxFailingFraction;
  const bool lowSsim = tol.minSsim >= 0.0 && d.ssim < tol.minSsim;
  std::ostringstream figures;
  figures << "max abs diff " << d.maxAbsDiff << ", mean " << d.meanAbsDiff << ", "
          << d.failingFraction * 100.0 << "% of pixels over " << tol.maxAbsDiff << " (allowed "
          << tol.maxFailingFraction * 100.0 << "%), SSIM " << d.ssim;
  if (tol.minSsim >= 0.0) figures << " (min " << tol.minSsim << ")";
  figures << ", PSNR " << d.psnr << " dB";
  if (!tooMany && !lowSsim) return ::testing::AssertionSuccess() << figures.str();

  cv::imwrite(actualPath.string(), actual);
  cv::imwrite((dir / (name + ".expected.png")).string(), expected);
  cv::Mat absDiff;
  cv::absdiff(to8Bit(actual), to8Bit(expected), absDiff);
  cv::Mat amplified;
  absDiff.convertTo(amplified, CV_8U, 4.0);  // small differences made visible
  cv::imwrite((dir / (name + ".diff.png")).string(), amplified);
  return ::testing::AssertionFailure()
         << where << ": image '" << name << "' differs from its baseline: " << figures.str()
         << "; see " << dir.string() << "/" << name << ".{actual,expected,diff}.png";
}

}  // namespace pbpr::test
