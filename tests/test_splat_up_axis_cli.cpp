// pbpr-batch on a Gaussian splat capture: --up-axis on render (auto takes
// the capture's -y), paths placing its keys about the up axis, and a bad
// axis refused.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "image_compare.h"
#include "run_process.h"
#include "splat_scene.h"

using namespace pbpr;

namespace {

const std::string kBatch = PBPR_BATCH_EXE;

std::string capture() {
  static const std::string path = [] {
    const std::string p = test::outputDir() + "/splat_cli_scene.ply";
    const std::string bytes = splatgen::write3dgsPly(splatgen::makeScene());
    std::ofstream(p, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
    return p;
  }();
  return path;
}

cv::Mat renderWith(const std::string& upAxis, const std::string& name) {
  const std::string out = test::outputDir() + "/" + name + ".png";
  std::vector<std::string> argv = {kBatch, "render",   capture(), "--effect", "normal", "--width",
                                   "96",   "--height", "96",      "-o",       out};
  if (!upAxis.empty()) argv.insert(argv.end(), {"--up-axis", upAxis});
  const test::ProcessResult r = test::runProcess(argv);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return cv::imread(out, cv::IMREAD_COLOR);
}

}  // namespace

TEST(SplatUpAxisCli, RenderTakesTheCapturesUpAxisOrTheOneGiven) {
  const cv::Mat automatic = renderWith("", "splat_cli_auto");
  const cv::Mat down = renderWith("-y", "splat_cli_minus_y");
  const cv::Mat up = renderWith("+y", "splat_cli_plus_y");
  ASSERT_FALSE(automatic.empty());
  ASSERT_EQ(automatic.size(), up.size());
  EXPECT_EQ(cv::norm(automatic, down, cv::NORM_INF), 0.0);  // auto is -y here
  EXPECT_GT(cv::norm(automatic, up, cv::NORM_L1), 1e5);     // +y: upside down

  const test::ProcessResult bad = test::runProcess(
      {kBatch, "render", capture(), "--up-axis", "up", "-o", test::outputDir() + "/x.png"});
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("--up-axis"), std::string::npos) << bad.err;
}

TEST(SplatUpAxisCli, PathsPlaceTheirKeysAboutTheUpAxis) {
  const std::string out = test::outputDir() + "/splat_cli_turntable.json";
  const test::ProcessResult r =
      test::runProcess({kBatch, "paths", "turntable", capture(), "-o", out, "--keys", "3"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json path = nlohmann::json::parse(std::ifstream(out));
  for (const nlohmann::json& key : path["keys"]) {
    EXPECT_NEAR(key["up"][1].get<double>(), -1.0, 1e-6) << key.dump();
    // The turn is about y: every eye as far below the centre's level (15
    // degrees up: -y) as the others.
    EXPECT_LT(key["eye"][1].get<double>(), key["target"][1].get<double>()) << key.dump();
  }
}
