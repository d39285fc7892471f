// pbpr-batch compare, run as a user runs it: figures, thresholds, the diff
// image, exit codes. The images are made here with OpenCV, so every expected
// figure follows from the change the test makes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "image_compare.h"
#include "run_process.h"

using pbpr::test::ProcessResult;
using pbpr::test::runProcess;
namespace fs = std::filesystem;

namespace {
const std::string kBatch = PBPR_BATCH_EXE;
constexpr int kWidth = 64;
constexpr int kHeight = 48;
constexpr double kPixels = kWidth * kHeight;

ProcessResult compare(std::vector<std::string> args) {
  args.insert(args.begin(), {kBatch, "compare"});
  return runProcess(args);
}

std::string out(const std::string& name) {
  return (fs::path(pbpr::test::outputDir()) / ("compare_" + name)).string();
}

// Gradients and a block: structure for SSIM, no channel at 0 or 255 where
// the tests change values.
cv::Mat pattern8() {
  cv::Mat m(kHeight, kWidth, CV_8UC3);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      m.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(20 + 3 * x),
                                        static_cast<uchar>(30 + 4 * y), static_cast<uchar>(60));
    }
  }
  m(cv::Rect(10, 10, 20, 12)).setTo(cv::Scalar(120, 200, 180));
  return m;
}

std::string write(const std::string& name, const cv::Mat& image) {
  const std::string path = out(name);
  EXPECT_TRUE(cv::imwrite(path, image)) << path;
  return path;
}

// The key: value lines of the plain output.
std::map<std::string, std::string> parseLines(const std::string& text) {
  std::map<std::string, std::string> values;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t colon = line.find(": ");
    if (colon != std::string::npos) values[line.substr(0, colon)] = line.substr(colon + 2);
  }
  return values;
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}
}  // namespace

TEST(Compare, IdenticalImagesHaveInfinitePsnrAndSsimOne) {
  const std::string a = write("same.png", pattern8());
  const ProcessResult r = compare({a, a});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto v = parseLines(r.out);
  EXPECT_EQ(v.at("psnr"), "inf");
  EXPECT_EQ(v.at("ssim"), "1");
  EXPECT_EQ(v.at("max_abs_diff"), "0");
  EXPECT_EQ(v.at("differing_pixels"), "0");
  EXPECT_EQ(v.at("width"), std::to_string(kWidth));
  EXPECT_EQ(v.at("height"), std::to_string(kHeight));
  EXPECT_EQ(v.at("passed"), "true");
  EXPECT_TRUE(r.err.empty()) << r.err;

  const ProcessResult j = compare({a, a, "--json"});
  ASSERT_EQ(j.exitCode, 0) << j.err;
  const auto json = nlohmann::json::parse(j.out);  // stdout is one JSON object, nothing else
  EXPECT_TRUE(json.at("psnr").is_null());
  EXPECT_DOUBLE_EQ(json.at("ssim").get<double>(), 1.0);
  EXPECT_EQ(json.at("differing_pixels").get<long>(), 0);
}

TEST(Compare, OnePixelChangedBy40) {
  const cv::Mat a = pattern8();
  cv::Mat b = a.clone();
  b.at<cv::Vec3b>(5, 7)[1] += 40;  // one channel of one pixel
  const std::string pa = write("one_a.png", a);
  const std::string pb = write("one_b.png", b);
  const ProcessResult r = compare({pa, pb, "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;  // no threshold given: it ran, whatever the figures
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j.at("max_abs_diff").get<double>(), 40.0);
  EXPECT_NEAR(j.at("max_abs_diff_normalised").get<double>(), 40.0 / 255.0, 1e-12);
  EXPECT_DOUBLE_EQ(j.at("max_abs_diff_8bit").get<double>(), 40.0);
  EXPECT_NEAR(j.at("mean_abs_diff").get<double>(), 40.0 / (3.0 * kPixels), 1e-9);
  EXPECT_EQ(j.at("differing_pixels").get<long>(), 1);
  EXPECT_NEAR(j.at("differing_fraction").get<double>(), 1.0 / kPixels, 1e-12);
  // MSE over all channel values: 40^2 / (3 N).
  const double psnr = 10.0 * std::log10(255.0 * 255.0 / (1600.0 / (3.0 * kPixels)));
  EXPECT_NEAR(j.at("psnr").get<double>(), psnr, 1e-6);
  const double ssim = j.at("ssim").get<double>();
  EXPECT_LT(ssim, 1.0);
  EXPECT_GT(ssim, 0.99);
  EXPECT_TRUE(j.at("passed").get<bool>());
  EXPECT_TRUE(j.at("max_diff").is_null());
  EXPECT_TRUE(j.at("min_ssim").is_null());
}

TEST(Compare, JsonHasEveryKey) {
  const std::string a = write("keys.png", pattern8());
  const ProcessResult r = compare({a, a, "--json", "--max-diff", "2", "--min-ssim", "0.5"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"a", "b", "psnr", "ssim", "max_abs_diff", "max_abs_diff_normalised", "max_abs_diff_8bit",
        "mean_abs_diff", "mean_abs_diff_normalised", "differing_pixels", "differing_fraction",
        "width", "height", "channels", "bits", "passed", "max_diff", "min_ssim"}) {
    EXPECT_TRUE(j.contains(key)) << key << " missing in " << r.out;
  }
  EXPECT_DOUBLE_EQ(j.at("max_diff").get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j.at("min_ssim").get<double>(), 0.5);
  EXPECT_EQ(j.at("width").get<int>(), kWidth);
  EXPECT_EQ(j.at("height").get<int>(), kHeight);
}

TEST(Compare, MaxDiffMissedExits1AndSaysByHowMuch) {
  const cv::Mat a = pattern8();
  cv::Mat b = a.clone();
  b.at<cv::Vec3b>(20, 40)[0] += 40;
  const std::string pa = write("maxdiff_a.png", a);
  const std::string pb = write("maxdiff_b.png", b);

  const ProcessResult missed = compare({pa, pb, "--max-diff", "4"});
  EXPECT_EQ(missed.exitCode, 1);
  EXPECT_TRUE(contains(missed.err, "--max-diff")) << missed.err;
  EXPECT_TRUE(contains(missed.err, "by 36")) << missed.err;  // 40 - 4
  EXPECT_EQ(parseLines(missed.out).at("passed"), "false");   // the figures still come

  const ProcessResult met = compare({pa, pb, "--max-diff", "40"});
  EXPECT_EQ(met.exitCode, 0) << met.err;
  EXPECT_EQ(parseLines(met.out).at("passed"), "true");
}

TEST(Compare, AFolderIsNotAnImage) {
  // `compare A FOLDER` says what FOLDER is, not "no such file".
  const std::string pa = write("folder_a.png", pattern8());
  const ProcessResult r = compare({pa, pbpr::test::outputDir()});
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "is a folder, not an image")) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(Compare, MinSsimMissedExits1) {
  const cv::Mat a = pattern8();
  cv::Mat b = a.clone();
  cv::Mat noise(b.size(), CV_8UC3);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 60);
  b += noise;  // saturating
  const std::string pa = write("ssim_a.png", a);
  const std::string pb = write("ssim_b.png", b);

  const ProcessResult missed = compare({pa, pb, "--min-ssim", "0.99"});
  EXPECT_EQ(missed.exitCode, 1);
  EXPECT_TRUE(contains(missed.err, "--min-ssim")) << missed.err;
  EXPECT_TRUE(contains(missed.err, "below")) << missed.err;

  const ProcessResult met = compare({pa, pb, "--min-ssim", "0"});
  EXPECT_EQ(met.exitCode, 0) << met.err;
}

TEST(Compare, DiffImageHasTheSizeAndShowsTheChange) {
  const cv::Mat a = pattern8();
  cv::Mat b = a.clone();
  b.at<cv::Vec3b>(5, 7)[2] += 1;  // the smallest change must still be visible
  const std::string pa = write("diff_a.png", a);
  const std::string pb = write("diff_b.png", b);
  const std::string diff = out("diff_out.png");
  fs::remove(diff);

  const ProcessResult r = compare({pa, pb, "--diff", diff});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const cv::Mat d = cv::imread(diff, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(d.empty()) << diff;
  EXPECT_EQ(d.cols, kWidth);
  EXPECT_EQ(d.rows, kHeight);
  EXPECT_EQ(d.depth(), CV_8U);
  cv::Mat gray;
  cv::extractChannel(d, gray, 0);
  cv::Mat anyChannel = gray.clone();
  for (int c = 1; c < d.channels(); ++c) {
    cv::extractChannel(d, gray, c);
    anyChannel = cv::max(anyChannel, gray);
  }
  EXPECT_EQ(cv::countNonZero(anyChannel), 1);  // black where equal
  EXPECT_GT(anyChannel.at<uchar>(5, 7), 0);
}

TEST(Compare, SixteenBitImages) {
  cv::Mat a;
  pattern8().convertTo(a, CV_16U, 257.0);
  cv::Mat b = a.clone();
  b.at<cv::Vec3w>(30, 50)[1] += 1000;  // 1000 / 257 = 3.89 8-bit levels
  const std::string pa = write("w16_a.png", a);
  const std::string pb = write("w16_b.png", b);

  const ProcessResult r = compare({pa, pb, "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("bits").get<int>(), 16);
  EXPECT_DOUBLE_EQ(j.at("max_abs_diff").get<double>(), 1000.0);
  EXPECT_NEAR(j.at("max_abs_diff_normalised").get<double>(), 1000.0 / 65535.0, 1e-12);
  EXPECT_NEAR(j.at("max_abs_diff_8bit").get<double>(), 1000.0 / 257.0, 1e-9);
  EXPECT_EQ(j.at("differing_pixels").get<long>(), 1);
  const double psnr = 10.0 * std::log10(65535.0 * 65535.0 / (1e6 / (3.0 * kPixels)));
  EXPECT_NEAR(j.at("psnr").get<double>(), psnr, 1e-6);

  EXPECT_EQ(compare({pa, pb, "--max-diff", "3"}).exitCode, 1);
  EXPECT_EQ(compare({pa, pb, "--max-diff", "4"}).exitCode, 0);
}

TEST(Compare, MixedDepthsAndChannelsMeetInOneType) {
  const cv::Mat a8 = pattern8();
  cv::Mat a16;
  a8.convertTo(a16, CV_16U, 257.0);
  const std::string p8 = write("mixed_8.png", a8);
  const std::string p16 = write("mixed_16.png", a16);
  const ProcessResult depth = compare({p8, p16, "--json"});
  ASSERT_EQ(depth.exitCode, 0) << depth.err;
  const auto jd = nlohmann::json::parse(depth.out);
  EXPECT_EQ(jd.at("bits").get<int>(), 16);
  EXPECT_TRUE(jd.at("psnr").is_null()) << depth.out;  // 8-bit x 257 is the 16-bit image
  EXPECT_TRUE(contains(depth.err, "16 bits")) << depth.err;

  cv::Mat gray(kHeight, kWidth, CV_8UC1);
  cv::randu(gray, 0, 256);
  cv::Mat bgr, bgra;
  cv::merge(std::vector<cv::Mat>{gray, gray, gray}, bgr);
  cv::merge(std::vector<cv::Mat>{gray, gray, gray, cv::Mat(gray.size(), CV_8UC1, 255)}, bgra);
  const std::string pg = write("mixed_gray.png", gray);
  const std::string pc = write("mixed_bgra.png", bgra);
  const ProcessResult channels = compare({pg, pc, "--json"});
  ASSERT_EQ(channels.exitCode, 0) << channels.err;
  const auto jc = nlohmann::json::parse(channels.out);
  EXPECT_EQ(jc.at("channels").get<int>(), 3);
  EXPECT_EQ(jc.at("differing_pixels").get<long>(), 0) << channels.out;
}

TEST(Compare, DifferentSizesExit1NamingBoth) {
  const cv::Mat a = pattern8();
  const std::string pa = write("size_a.png", a);
  const std::string pb = write("size_b.png", a(cv::Rect(0, 0, 40, 30)).clone());
  const ProcessResult r = compare({pa, pb});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(contains(r.err, "64 x 48")) << r.err;
  EXPECT_TRUE(contains(r.err, "40 x 30")) << r.err;
}

TEST(Compare, MissingOrUnreadableFileExits1NamingIt) {
  const std::string a = write("present.png", pattern8());
  const std::string missing = out("no_such_image.png");
  fs::remove(missing);
  const ProcessResult r = compare({a, missing});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(contains(r.err, missing)) << r.err;

  const std::string notImage = out("not_an_image.png");
  { std::ofstream(notImage) << "not a PNG"; }
  const ProcessResult bad = compare({notImage, a});
  EXPECT_EQ(bad.exitCode, 1);
  EXPECT_TRUE(contains(bad.err, notImage)) << bad.err;
}

TEST(Compare, UsageErrorsExit2) {
  const std::string a = write("usage.png", pattern8());
  const std::vector<std::vector<std::string>> cases = {
      {a},                                // B missing
      {},                                 // both missing
      {a, a, "--max-diff", "-1"},         // negative
      {a, a, "--max-diff", "300"},        // beyond 8-bit levels
      {a, a, "--max-diff", "many"},       // not a number
      {a, a, "--min-ssim", "1.5"},        // SSIM never exceeds 1
      {a, a, "--min-ssim=-0.5"},          // negative
      {a, a, "--min-ssim", "nan"},        // not a number
      {a, a, "--diff", out("diff.xyz")},  // OpenCV cannot write it
      {a, a, "--diff", out("diff.jpg")},  // lossy: the help says FILE.png
  };
  for (const auto& args : cases) {
    const ProcessResult r = compare(args);
    std::string joined;
    for (const std::string& s : args) joined += " " + s;
    EXPECT_EQ(r.exitCode, 2) << "compare" << joined << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << "compare" << joined << "\n" << r.out;
    EXPECT_FALSE(r.err.empty()) << "compare" << joined;
  }
}

TEST(Compare, ATruncatedPngIsOneErrorLineNamingIt) {
  // One line of ours, without libpng's own "libpng error" line before it.
  const std::string a = write("whole.png", pattern8());
  std::string bytes;
  {
    std::ifstream in(a, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string cut = out("cut.png");
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() - 20);  // into IDAT or IEND
  std::string damaged = bytes;
  damaged[damaged.size() / 2] ^= 0x55;  // a flipped byte: a chunk's CRC is wrong
  const std::string flipped = out("flipped.png");
  std::ofstream(flipped, std::ios::binary) << damaged;
  for (const std::string& bad : {cut, flipped}) {
    const ProcessResult r = compare({a, bad});
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    const std::string name = fs::path(bad).filename().string();
    EXPECT_TRUE(contains(r.err, name)) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(contains(r.err, "libpng")) << r.err;
  }
}

TEST(Compare, HelpDocumentsTheDefaults) {
  const ProcessResult r = compare({"--help"});
  EXPECT_EQ(r.exitCode, 0);
  for (const char* option : {"--diff", "--json", "--max-diff", "--min-ssim"})
    EXPECT_TRUE(contains(r.out, option)) << option << "\n" << r.out;
  EXPECT_TRUE(contains(r.out, "default")) << r.out;
}
