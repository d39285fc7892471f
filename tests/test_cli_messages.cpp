// pbpr-batch's messages for a user's common mistakes: each a clear
// line naming what was wrong, with the exit code of its kind (2 for a flag,
// 1 for the data), never a library's internals or a codec's own lines.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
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

ProcessResult batch(std::vector<std::string> args) {
  args.insert(args.begin(), PBPR_BATCH_EXE);
  return runProcess(args, {}, 300.0);
}

std::string scratch(const std::string& name) {
  return (fs::path(pbpr::test::scratchDir("cli_messages")) / name).string();
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The lines of stderr that are not progress: a load that takes over two
// seconds (a loaded machine, a sanitizer build) reports "preparing ..."
// lines before the error, which is still one line of its own.
std::vector<std::string> messageLinesOf(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line.rfind("pbpr-batch: preparing ", 0) != 0) lines.push_back(line);
  return lines;
}

}  // namespace

TEST(CliMessages, AVoxelSizeTooSmallForPclsGridNamesItAndTheExtent) {
  // It printed "vector::_M_range_check: __n (which is 0) >= this->size()".
  const ProcessResult r =
      batch({"info", "builtin:sphere", "--denoise", "voxel", "--voxel-size", "1e-12"});
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(contains(r.err, "--voxel-size 1e-12")) << r.err;
  EXPECT_TRUE(contains(r.err, "extent")) << r.err;
  EXPECT_FALSE(contains(r.err, "range_check")) << r.err;
  // The size it suggests is one that works.
  const std::size_t at = r.err.find("use --voxel-size ");
  ASSERT_NE(at, std::string::npos) << r.err;
  std::istringstream rest(r.err.substr(at + 17));
  std::string suggestion;
  rest >> suggestion;
  const ProcessResult ok =
      batch({"info", "builtin:sphere", "--denoise", "voxel", "--voxel-size", suggestion});
  EXPECT_EQ(ok.exitCode, 0) << suggestion << "\n" << ok.err;
}

TEST(CliMessages, AFarEyeSaysHowFarNotThatUpIsParallel) {
  const std::string png = scratch("far.png");
  const ProcessResult r = batch({"render", "builtin:sphere", "--eye=1e30,0,0", "-o", png});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "1e+30 from the target; at most 1e+09")) << r.err;
  EXPECT_FALSE(contains(r.err, "parallel")) << r.err;
  EXPECT_FALSE(fs::exists(png));
}

TEST(CliMessages, FpsIsCheckedBeforeAnyFrame) {
  // Unchecked, OpenCV's writer would refuse --fps 0 only after every frame,
  // in nine lines of its own.
  for (const char* fps : {"0", "-2", "nan", "inf", "1e6"}) {
    SCOPED_TRACE(fps);
    const std::string dir = scratch(std::string("fps_") + fps);
    const ProcessResult r = batch({"turntable", "builtin:sphere", "-o", dir, "--frames", "2",
                                   "--video", scratch("v.mp4"), "--fps", fps});
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_TRUE(contains(r.err, "--fps")) << r.err;
    EXPECT_FALSE(contains(r.err, "OpenCV")) << r.err;
    EXPECT_FALSE(fs::exists(dir)) << "no frame, no folder before the flags are good";
  }
}

TEST(CliMessages, ATruncatedBrushPngIsOneLineNamingIt) {
  // A PNG cut in its image data: one line of ours, without libpng's own
  // "libpng error" line before it.
  const std::string whole = scratch("brush.png");
  ASSERT_TRUE(cv::imwrite(whole, cv::Mat(64, 64, CV_8UC4, cv::Scalar(10, 20, 30, 200))));
  std::string bytes;
  {
    std::ifstream in(whole, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string cut = scratch("cut_brush.png");
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  const ProcessResult r = batch({"render", "builtin:sphere", "--set", "painterly.brush=" + cut,
                                 "-o", scratch("brushed.png")});
  EXPECT_EQ(r.exitCode, 1) << r.err;
  const std::vector<std::string> lines = messageLinesOf(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_TRUE(contains(lines[0], "cut_brush.png")) << lines[0];
  EXPECT_TRUE(contains(lines[0], "truncated")) << lines[0];
  EXPECT_FALSE(fs::exists(scratch("brushed.png")));
}
