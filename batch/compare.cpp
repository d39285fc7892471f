// pbpr-batch compare: the figures of two images and, on request, a diff
// image and pass/fail thresholds (for checking scaled-out turntables, golden
// images by hand, renders on two machines).

#include "compare.h"

#include <pbpr/error.h>
#include <pbpr/image_io.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/quality/qualityssim.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_util.h"
#include "common/main.h"

namespace pbpr::cli {
namespace {

constexpr double kMaxDiffLimit = 255.0;  ///< --max-diff is in 8-bit levels
constexpr double kLevels16Per8 = 257.0;  ///< 65535 / 255
constexpr double kDiffGain = 4.0;        ///< diff image: 8-bit levels x this ...
constexpr double kDiffFloor = 32.0;      ///< ... plus this, so a 1-level change shows

// What compare reads: 8- or 16-bit, 1, 3 or 4 channels.
void checkReadable(const std::string& path, const cv::Mat& m) {
  if (m.depth() != CV_8U && m.depth() != CV_16U) {
    throw Error(path + ": compare reads 8- and 16-bit images; this one has OpenCV depth " +
                std::to_string(m.depth()) + " (float or signed)");
  }
  const int c = m.channels();
  if (c != 1 && c != 3 && c != 4) {
    throw Error(path + ": compare reads 1-, 3- and 4-channel images; this one has " +
                std::to_string(c));
  }
}

std::string describe(const cv::Mat& m) {
  std::ostringstream s;
  s << m.cols << " x " << m.rows;
  return s.str();
}

cv::Mat toBgr(const cv::Mat& m) {
  if (m.channels() == 3) return m;
  cv::Mat out;
  cv::cvtColor(m, out, m.channels() == 1 ? cv::COLOR_GRAY2BGR : cv::COLOR_BGRA2BGR);
  return out;
}

cv::Mat to16Bit(const cv::Mat& m) {
  if (m.depth() == CV_16U) return m;
  cv::Mat out;
  m.convertTo(out, CV_16U, kLevels16Per8);  // 255 -> 65535: full scale stays full scale
  return out;
}

cv::Mat to8Bit(const cv::Mat& m) {
  if (m.depth() == CV_8U) return m;
  cv::Mat out;
  m.convertTo(out, CV_8U, 1.0 / kLevels16Per8);
  return out;
}

// Brings both images to one type, saying on stderr what it changed.
void toCommonType(const CompareArgs& args, cv::Mat& a, cv::Mat& b) {
  if (a.channels() != b.channels()) {
    std::cerr << "pbpr-batch: compare: " << args.a << " has " << a.channels() << " channel(s), "
              << args.b << " " << b.channels() << ": comparing both as 3-channel BGR"
              << (a.channels() == 4 || b.channels() == 4 ? " (alpha dropped)" : "") << "\n";
    a = toBgr(a);
    b = toBgr(b);
  }
  if (a.depth() != b.depth()) {
    std::cerr << "pbpr-batch: compare: " << args.a << " is " << (a.depth() == CV_8U ? 8 : 16)
              << "-bit, " << args.b << " " << (b.depth() == CV_8U ? 8 : 16)
              << "-bit: comparing at 16 bits (8-bit values x 257)\n";
    a = to16Bit(a);
    b = to16Bit(b);
  }
}

struct Figures {
  int width = 0;
  int height = 0;
  int channels = 0;
  int bits = 8;
  double fullScale = 255.0;  ///< the common units' largest value
  double psnr = 0.0;         ///< dB; +inf when identical
  double ssim = 1.0;         ///< mean over channels, on 8-bit versions
  double maxAbsDiff = 0.0;   ///< common units
  double meanAbsDiff = 0.0;  ///< common units, over all pixels and channels
  double maxAbsDiff8 = 0.0;  ///< in 8-bit levels (what --max-diff limits)
  long differingPixels = 0;  ///< pixels with any channel different
  double differingFraction = 0.0;
  cv::Mat perPixelMax;  ///< CV_32F, largest channel difference per pixel, common units
};

Figures measure(const cv::Mat& a, const cv::Mat& b) {
  Figures f;
  f.width = a.cols;
  f.height = a.rows;
  f.channels = a.channels();
  f.bits = a.depth() == CV_16U ? 16 : 8;
  f.fullScale = f.bits == 16 ? 65535.0 : 255.0;

  cv::Mat absDiff;
  cv::absdiff(a, b, absDiff);
  cv::Mat diffF;
  absDiff.convertTo(diffF, CV_32F);
  // One row per pixel, one column per channel: the row maximum is the pixel's.
  cv::reduce(diffF.reshape(1, static_cast<int>(diffF.total())), f.perPixelMax, 1, cv::REDUCE_MAX);
  f.perPixelMax = f.perPixelMax.reshape(1, a.rows);
  cv::minMaxLoc(f.perPixelMax, nullptr, &f.maxAbsDiff);
  const cv::Scalar meanPerChannel = cv::mean(absDiff);
  double sum = 0.0;
  for (int c = 0; c < f.channels; ++c) sum += meanPerChannel[c];
  f.meanAbsDiff = sum / f.channels;
  f.maxAbsDiff8 = f.bits == 16 ? f.maxAbsDiff / kLevels16Per8 : f.maxAbsDiff;
  f.differingPixels = cv::countNonZero(f.perPixelMax > 0.0f);
  f.differingFraction = static_cast<double>(f.differingPixels) / static_cast<double>(a.total());

  if (f.differingPixels == 0) {
    // By definition; cv::PSNR would return a large finite number.
    f.psnr = std::numeric_limits<double>::infinity();
    f.ssim = 1.0;
    return f;
  }
  f.psnr = cv::PSNR(a, b, f.fullScale);
  const cv::Mat a8 = to8Bit(a);
  const cv::Mat b8 = to8Bit(b);
  const cv::Scalar ssim = cv::quality::QualitySSIM::compute(a8, b8, cv::noArray());
  double ssimSum = 0.0;
  for (int c = 0; c < f.channels; ++c) ssimSum += ssim[c];
  f.ssim = ssimSum / f.channels;
  return f;
}

// 8-bit BGR heat map (inferno) of the largest channel difference: black
// where equal, else floor + gain x the difference in 8-bit levels, so that a
// single-level change is visible and 56 levels or more saturate.
cv::Mat diffImage(const Figures& f) {
  const double toLevels8 = f.bits == 16 ? 1.0 / kLevels16Per8 : 1.0;
  cv::Mat levels;
  f.perPixelMax.convertTo(levels, CV_32F, kDiffGain * toLevels8, kDiffFloor);
  levels.setTo(0.0f, f.perPixelMax <= 0.0f);
  cv::Mat gray;
  levels.convertTo(gray, CV_8U);  // rounds and saturates at 255
  cv::Mat heat;
  cv::applyColorMap(gray, heat, cv::COLORMAP_INFERNO);
  heat.setTo(cv::Scalar::all(0), gray == 0);  // inferno's 0 is near black; make it black
  return heat;
}

void validate(const CompareArgs& args) {
  // The heat map's levels are its message: a lossy format (JPEG) would
  // smear them, and the help says FILE.png.
  if (!args.diff.empty() && lowerExtension(args.diff) != ".png") {
    throw UsageError(args.diff +
                     ": --diff writes a PNG (lossless, so that equal pixels stay "
                     "black): give a .png name");
  }
  if (std::isnan(args.maxDiff) || args.maxDiff > kMaxDiffLimit) {
    throw UsageError("--max-diff " + std::to_string(args.maxDiff) +
                     ": give 0 to 255 (8-bit levels; 16-bit images count 257 units a level)");
  }
  if (std::isnan(args.minSsim) || args.minSsim > 1.0) {
    throw UsageError("--min-ssim " + std::to_string(args.minSsim) + ": give 0 to 1");
  }
}

std::string number(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

nlohmann::json thresholdJson(double v) {
  return v < 0.0 ? nlohmann::json() : nlohmann::json(v);
}

std::string thresholdText(double v) {
  return v < 0.0 ? "none" : number(v);
}

}  // namespace

void addCompareOptions(CLI::App& cmd, CompareArgs& args) {
  // A bad value is a usage error (exit 2) found while parsing; runCompare
  // checks again for callers that fill CompareArgs themselves.
  const auto range = [](double lo, double hi, const std::string& what) {
    return CLI::Validator(
        [lo, hi, what](std::string& s) -> std::string {
          char* end = nullptr;
          const double v = std::strtod(s.c_str(), &end);
          if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v) || v < lo || v > hi) {
            return "'" + s + "' is not " + what;
          }
          return {};
        },
        "");
  };
  cmd.add_option("A", args.a, "First image (PNG, TIFF, ...: 8- or 16-bit, 1, 3 or 4 channels)")
      ->required()
      ->type_name("FILE");
  cmd.add_option("B", args.b, "Second image, the same size as A")->required()->type_name("FILE");
  cmd.add_option(
         "--diff", args.diff,
         "Write an 8-bit heat map of the differences to FILE.png (PNG only): black where equal, "
         "else 32 + 4 x the largest channel difference in 8-bit levels (default: none)")
      ->type_name("FILE.png");
  cmd.add_flag("--json", args.json, "One JSON object on stdout instead of key: value lines");
  cmd.add_option("--max-diff", args.maxDiff,
                 "Exit 1 when the largest channel difference exceeds N 8-bit levels (0-255; "
                 "16-bit differences are divided by 257) (default: no limit)")
      ->type_name("N")
      ->check(range(0.0, kMaxDiffLimit, "a number of 8-bit levels from 0 to 255"));
  cmd.add_option("--min-ssim", args.minSsim,
                 "Exit 1 when SSIM (mean over channels, on 8-bit versions) is below S (0-1) "
                 "(default: no limit)")
      ->type_name("S")
      ->check(range(0.0, 1.0, "an SSIM from 0 to 1"));
}

int runCompare(const CompareArgs& args) {
  validate(args);
  if (!args.diff.empty()) checkImageOutputPath(args.diff);  // before reading anything

  cv::Mat a = readImage(args.a);
  cv::Mat b = readImage(args.b);
  checkReadable(args.a, a);
  checkReadable(args.b, b);
  if (a.size() != b.size()) {
    throw Error("cannot compare images of different sizes: " + args.a + " is " + describe(a) +
                ", " + args.b + " is " + describe(b));
  }
  toCommonType(args, a, b);
  const Figures f = measure(a, b);

  std::vector<std::string> missed;
  if (args.maxDiff >= 0.0 && f.maxAbsDiff8 > args.maxDiff) {
    missed.push_back("max abs difference " + number(f.maxAbsDiff8) + " (8-bit levels) exceeds " +
                     "--max-diff " + number(args.maxDiff) + " by " +
                     number(f.maxAbsDiff8 - args.maxDiff));
  }
  if (args.minSsim >= 0.0 && f.ssim < args.minSsim) {
    missed.push_back("SSIM " + number(f.ssim) + " is below --min-ssim " + number(args.minSsim) +
                     " by " + number(args.minSsim - f.ssim));
  }
  const bool passed = missed.empty();

  if (!args.diff.empty()) writeImage(args.diff, diffImage(f));

  const bool identical = f.differingPixels == 0;
  if (args.json) {
    const nlohmann::json j = {
        {"a", args.a},
        {"b", args.b},
        {"width", f.width},
        {"height", f.height},
        {"channels", f.channels},
        {"bits", f.bits},
        {"psnr", identical ? nlohmann::json() : nlohmann::json(f.psnr)},
        {"ssim", f.ssim},
        {"max_abs_diff", f.maxAbsDiff},
        {"max_abs_diff_normalised", f.maxAbsDiff / f.fullScale},
        {"max_abs_diff_8bit", f.maxAbsDiff8},
        {"mean_abs_diff", f.meanAbsDiff},
        {"mean_abs_diff_normalised", f.meanAbsDiff / f.fullScale},
        {"differing_pixels", f.differingPixels},
        {"differing_fraction", f.differingFraction},
        {"max_diff", thresholdJson(args.maxDiff)},
        {"min_ssim", thresholdJson(args.minSsim)},
        {"passed", passed},
        {"diff", args.diff.empty() ? nlohmann::json() : nlohmann::json(args.diff)}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "a: " << args.a << "\n"
              << "b: " << args.b << "\n"
              << "width: " << f.width << "\n"
              << "height: " << f.height << "\n"
              << "channels: " << f.channels << "\n"
              << "bits: " << f.bits << "\n"
              << "psnr: " << (identical ? std::string("inf") : number(f.psnr)) << "\n"
              << "ssim: " << number(f.ssim) << "\n"
              << "max_abs_diff: " << number(f.maxAbsDiff) << "\n"
              << "max_abs_diff_normalised: " << number(f.maxAbsDiff / f.fullScale) << "\n"
              << "max_abs_diff_8bit: " << number(f.maxAbsDiff8) << "\n"
              << "mean_abs_diff: " << number(f.meanAbsDiff) << "\n"
              << "mean_abs_diff_normalised: " << number(f.meanAbsDiff / f.fullScale) << "\n"
              << "differing_pixels: " << f.differingPixels << "\n"
              << "differing_fraction: " << number(f.differingFraction) << "\n"
              << "max_diff: " << thresholdText(args.maxDiff) << "\n"
              << "min_ssim: " << thresholdText(args.minSsim) << "\n"
              << "passed: " << (passed ? "true" : "false") << "\n";
    if (!args.diff.empty()) std::cout << "diff: " << args.diff << "\n";
  }
  std::cout.flush();
  for (const std::string& m : missed) std::cerr << "pbpr-batch: compare: " << m << "\n";
  return passed ? app::kExitOk : app::kExitRuntime;
}

}  // namespace pbpr::cli
