// pbpr-batch's output options (issue 15 item 4): --strokes, as a user runs
// them: the flag means what its style key means, bad values are usage errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "image_compare.h"
#include "run_process.h"

using pbpr::test::ProcessResult;
using pbpr::test::runProcess;
namespace fs = std::filesystem;

namespace {
const std::string kBatch = PBPR_BATCH_EXE;

ProcessResult batch(std::vector<std::string> args) {
  args.insert(args.begin(), kBatch);
  return runProcess(args, {});
}

std::string out(const std::string& name) {
  return (fs::path(pbpr::test::outputDir()) / name).string();
}

// A small painting of the built-in scene with `extra` options, read back.
cv::Mat paint(const std::string& name, std::vector<std::string> extra) {
  std::vector<std::string> args = {"render",  "builtin:scene", "-o",       out(name),
                                   "--width", "160",           "--height", "120"};
  args.insert(args.end(), extra.begin(), extra.end());
  const ProcessResult r = batch(args);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return cv::imread(out(name), cv::IMREAD_UNCHANGED);
}
}  // namespace

TEST(CliStrokes, TheFlagMeansTheStyleKey) {
  for (const std::string placement : {"pixels", "anchored"}) {
    const cv::Mat flag = paint("strokes_flag_" + placement + ".png", {"--strokes", placement});
    const cv::Mat key =
        paint("strokes_key_" + placement + ".png", {"--set", "painterly.placement=" + placement});
    ASSERT_FALSE(flag.empty());
    ASSERT_FALSE(key.empty());
    // One process each, same settings: the same image, to the bit.
    EXPECT_TRUE(pbpr::test::identical(flag, key)) << placement;
  }
  // And the flag changes the painting: pixels is not the default.
  const cv::Mat pixels = cv::imread(out("strokes_flag_pixels.png"), cv::IMREAD_UNCHANGED);
  const cv::Mat anchored = cv::imread(out("strokes_flag_anchored.png"), cv::IMREAD_UNCHANGED);
  EXPECT_FALSE(pbpr::test::identical(pixels, anchored));
}

TEST(CliStrokes, ABadValueIsAUsageErrorNamingTheFlag) {
  for (const std::string cmd : {"render", "turntable"}) {
    std::vector<std::string> args = {cmd,         "builtin:sphere", "-o", out("strokes_bad"),
                                     "--strokes", "brushed"};
    if (cmd == "render") args[3] = out("strokes_bad.png");
    if (cmd == "turntable") args.insert(args.end(), {"--frames", "2"});
    const ProcessResult r = batch(args);
    EXPECT_EQ(r.exitCode, 2) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find("--strokes"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("anchored"), std::string::npos) << "names the choices: " << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  // --set still validates the key after the flag: the flag's value is checked first.
  const ProcessResult set = batch({"render", "builtin:sphere", "-o", out("strokes_bad.png"),
                                   "--strokes", "pixels", "--set", "painterly.placement=brushed"});
  EXPECT_EQ(set.exitCode, 2) << set.err;
  EXPECT_NE(set.err.find("--set"), std::string::npos) << set.err;
}
