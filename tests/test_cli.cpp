// pbpr-batch as a user runs it: exit codes, stdout vs stderr, outputs.
#include <gtest/gtest.h>
#include <pbpr/io.h>
#include <pbpr/version.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "image_compare.h"
#include "run_process.h"

using pbpr::test::ProcessResult;
using pbpr::test::runProcess;
namespace fs = std::filesystem;

namespace {
const std::string kBatch = PBPR_BATCH_EXE;

ProcessResult batch(std::vector<std::string> args, std::map<std::string, std::string> env = {}) {
  args.insert(args.begin(), kBatch);
  return runProcess(args, env);
}

std::string out(const std::string& name) {
  return (fs::path(pbpr::test::outputDir()) / name).string();
}
}  // namespace

TEST(Cli, VersionOnStdout) {
  const ProcessResult r = batch({"--version"});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find(pbpr::kVersionString), std::string::npos) << r.out;
}

TEST(Cli, HelpDocumentsTheExitCodes) {
  const ProcessResult r = batch({"render", "--help"});
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find("--backend"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--eye"), std::string::npos) << r.out;
}

TEST(Cli, GlInfoPlainAndJson) {
  for (const char* backend : {"osmesa", "egl"}) {
    const ProcessResult plain = batch({"gl-info", "--backend", backend});
    ASSERT_EQ(plain.exitCode, 0) << plain.err;
    EXPECT_NE(plain.out.find("GL_RENDERER: "), std::string::npos) << plain.out;
    EXPECT_NE(plain.out.find(std::string("backend: ") + backend), std::string::npos) << plain.out;

    const ProcessResult json = batch({"gl-info", "--backend", backend, "--json"});
    ASSERT_EQ(json.exitCode, 0) << json.err;
    const auto j = nlohmann::json::parse(json.out);  // stdout is one JSON object, nothing else
    EXPECT_EQ(j.at("backend"), backend);
    EXPECT_TRUE(j.at("core_profile").get<bool>());
    EXPECT_GE(j.at("major").get<int>() * 10 + j.at("minor").get<int>(), 33);
  }
}

TEST(Cli, UnknownBackendIsAUsageErrorNamingTheChoices) {
  const ProcessResult r = batch({"gl-info", "--backend", "vulkan"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("vulkan"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("osmesa"), std::string::npos) << r.err;
}

TEST(Cli, UnknownBackendInTheEnvironmentIsAUsageError) {
  const ProcessResult r = batch({"gl-info"}, {{"PBPR_BACKEND", "vulkan"}});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("PBPR_BACKEND"), std::string::npos) << r.err;
}

TEST(Cli, EnvironmentPicksTheBackend) {
  const ProcessResult r = batch({"gl-info", "--json"}, {{"PBPR_BACKEND", "osmesa"}});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).at("backend"), "osmesa");
}

TEST(Cli, UsageErrorsExit2) {
  const std::vector<std::vector<std::string>> cases = {
      {},                              // no subcommand
      {"frobnicate"},                  // unknown subcommand
      {"render", "builtin:sphere"},    // missing -o
      {"render", "-o", out("x.png")},  // missing INPUT
      {"render", "builtin:sphere", "-o", out("x.png"), "--width", "0"},
      {"render", "builtin:sphere", "-o", out("x.png"), "--width", "abc"},
      {"render", "builtin:sphere", "-o", out("x.png"), "--eye", "1,2"},
      {"render", "builtin:sphere", "-o", out("x.png"), "--fov", "200"},
      {"render", "builtin:sphere", "-o", out("x.png"), "--fov", "nan"},  // refused with the flags
      {"render", "builtin:sphere", "-o", out("x.png"), "--tau", "inf"},
      {"render", "builtin:sphere", "-o", out("x.png"), "--no-such-flag"},
      {"render", "builtin:sphere", "-o", out("x.notaformat")},
      {"render", "builtin:sphere", "-o", out("x.exr")},  // refused before rendering
      {"render", "builtin:teapot", "-o", out("x.png")},
      {"render", "builtin:sphere", "-o", out("x.png"), "--eye=0,0,0", "--target=0,0,0"},
  };
  for (const auto& args : cases) {
    const ProcessResult r = batch(args);
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    EXPECT_EQ(r.exitCode, 2) << joined << "\nstderr: " << r.err;
    EXPECT_FALSE(r.err.empty()) << joined;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
    EXPECT_TRUE(r.out.empty()) << joined << "\nstdout: " << r.out;
  }
}

TEST(Cli, AFlagsBadValueIsNotCalledASetError) {
  // -k 4 and --tau 5 name their flags, not "--set: ...", though the values
  // are checked as style keys; a bad --set says --set.
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"-k", "4"}, "neighbourhood k"},
      {{"--tau", "5"}, "tau"},
      {{"--set", "eibpr.edge_tau=5"}, "--set"},
  };
  for (const auto& [flags, mention] : cases) {
    std::vector<std::string> args = {"render", "builtin:sphere", "-o", out("x.png")};
    args.insert(args.end(), flags.begin(), flags.end());
    const ProcessResult r = batch(args);
    EXPECT_EQ(r.exitCode, 2) << flags[0] << ": " << r.err;
    EXPECT_NE(r.err.find(mention), std::string::npos) << r.err;
    if (flags[0] != "--set") {
      EXPECT_EQ(r.err.find("--set"), std::string::npos) << r.err;
    }
  }
}

TEST(Cli, RuntimeErrorsExit1AndNameTheFile) {
  const ProcessResult missing = batch({"render", "/no/such/scan.ply", "-o", out("x.png")});
  EXPECT_EQ(missing.exitCode, 1) << missing.err;
  EXPECT_NE(missing.err.find("/no/such/scan.ply"), std::string::npos) << missing.err;

  const ProcessResult badFolder = batch({"render", "builtin:sphere", "-o", "/no/such/dir/x.png"});
  EXPECT_EQ(badFolder.exitCode, 1) << badFolder.err;
  EXPECT_NE(badFolder.err.find("/no/such/dir"), std::string::npos) << badFolder.err;
}

TEST(Cli, RenderWritesThePng) {
  const std::string path = out("cli_render.png");
  fs::remove(path);
  const ProcessResult r = batch({"render", "builtin:sphere", "-o", path, "--width", "200",
                                 "--height", "100", "--eye=0,0,-4", "--backend", "osmesa"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << "stdout carries only requested output: " << r.out;
  const cv::Mat img = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 200);
  EXPECT_EQ(img.rows, 100);
  EXPECT_EQ(img.channels(), 3);
  // Something was drawn in the middle.
  EXPECT_NE(img.at<cv::Vec3b>(50, 100), cv::Vec3b(255, 255, 255));
}

TEST(CliInfo, JsonHasTheDocumentedKeys) {
  const ProcessResult r = batch({"info", "builtin:scene", "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j.at("points").get<long>(), 100000);
  EXPECT_EQ(j.at("scans").get<int>(), 6);
  EXPECT_EQ(j.at("bounds").at("min").size(), 3u);
  EXPECT_EQ(j.at("bounds").at("max").size(), 3u);
  EXPECT_GT(j.at("sampling_interval").get<double>(), 0.0);
  EXPECT_TRUE(j.at("has_color").get<bool>());
  EXPECT_TRUE(j.at("denoise").empty());
}

TEST(CliInfo, DenoisingIsReportedPerStep) {
  const ProcessResult r = batch({"info", "builtin:scene", "--json", "--denoise", "sor,ror"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("denoise").size(), 2u);
  EXPECT_EQ(j["denoise"][0]["step"], "sor");
  EXPECT_EQ(j["denoise"][1]["step"], "ror");
  EXPECT_GT(j["denoise"][0]["removed"].get<long>(), 0) << "the scene has outliers to remove";
  EXPECT_EQ(j.at("points").get<long>(), j["denoise"][1]["points_after"].get<long>());
  const ProcessResult bad = batch({"info", "builtin:scene", "--denoise", "blur"});
  EXPECT_EQ(bad.exitCode, 2) << bad.err;
}

TEST(CliInfo, SeveralInputsMerge) {
  const ProcessResult r = batch({"info", "builtin:sphere", "builtin:scene", "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).at("scans").get<int>(), 7);
}

TEST(CliInfo, JsonNamesTheReaderAndWarnsInsideTheJson) {
  // A .conf with a 'mesh' line (a warning) over a binary PLY: the fast
  // reader, the warning in the JSON, stdout nothing but the JSON (a load
  // this small prints no progress).
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty "
      "float y\nproperty float z\nend_header\n";
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f})
    ply.append(reinterpret_cast<const char*>(&v), 4);
  pbpr::test::writeScratchFile("cli", "three.ply", ply);
  const std::string path = pbpr::test::writeScratchFile(
      "cli", "warns.conf", "bmesh three.ply 0 0 0 0 0 0 1\nmesh lost.ply 0 0 0 0 0 0 1\n");
  const ProcessResult r = batch({"info", path, "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("points").get<int>(), 3);
  EXPECT_EQ(j["inputs"][0]["reader"], "fast binary PLY");
  ASSERT_EQ(j.at("warnings").size(), 1u);
  EXPECT_NE(j["warnings"][0].get<std::string>().find("warns.conf:2"), std::string::npos);
  EXPECT_EQ(r.err.find("loading"), std::string::npos) << r.err;
}

TEST(CliInfo, BunnyConf) {
  const std::string conf =
      pbpr::test::dataDir().empty() ? "" : pbpr::test::dataDir() + "/bunny_scans/bun.conf";
  if (conf.empty() || !fs::exists(conf)) GTEST_SKIP() << "real data not found (PBPR_DATA_DIR)";
  const ProcessResult r = batch({"info", conf, "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("points").get<long>(), 362272);
  EXPECT_EQ(j.at("scans").get<int>(), 10);
  EXPECT_FALSE(j.at("has_color").get<bool>());
  EXPECT_NEAR(j["bounds"]["min"][0].get<double>(), -0.1143, 1e-3);
  EXPECT_NEAR(j["bounds"]["max"][1].get<double>(), 0.1879, 1e-3);
}

TEST(Cli, RenderTheBuiltinScene) {
  const std::string path = out("cli_scene.png");
  const ProcessResult r =
      batch({"render", "builtin:scene", "-o", path, "--width", "128", "--height", "128"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const cv::Mat img = cv::imread(path);
  ASSERT_FALSE(img.empty());
  EXPECT_NE(img.at<cv::Vec3b>(64, 64), cv::Vec3b(255, 255, 255));
}

TEST(CliRender, AovsHaveTheirFormats) {
  const std::string normal = out("aov_normal.png"), depth = out("aov_depth.tiff"),
                    count = out("aov_count.png");
  ASSERT_EQ(batch({"render", "builtin:sphere", "--aov", "normal", "-o", normal, "--width", "64",
                   "--height", "48"})
                .exitCode,
            0);
  ASSERT_EQ(batch({"render", "builtin:sphere", "--aov", "depth", "-o", depth, "--width", "64",
                   "--height", "48"})
                .exitCode,
            0);
  ASSERT_EQ(batch({"render", "builtin:sphere", "--aov", "count", "-o", count, "--width", "64",
                   "--height", "48"})
                .exitCode,
            0);
  const cv::Mat n = cv::imread(normal, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(n.type(), CV_16UC3);
  EXPECT_EQ(n.cols, 64);
  EXPECT_EQ(n.at<cv::Vec3w>(0, 0), cv::Vec3w(0, 0, 0)) << "background 0";
  const cv::Vec3w centre =
      n.at<cv::Vec3w>(24, 32);  // facing the camera: n ~ (0, 0, 1) -> RGB ~ (0.5, 0.5, 1)
  EXPECT_GT(centre[0], 60000) << "B = z";
  EXPECT_NEAR(centre[2], 32768, 4000) << "R = x";
  const cv::Mat d = cv::imread(depth, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(d.type(), CV_32FC1);
  EXPECT_EQ(d.at<float>(0, 0), 0.0f);
  EXPECT_GT(d.at<float>(24, 32), 1.0f) << "linear eye depth in world units";
  EXPECT_EQ(cv::imread(count, cv::IMREAD_UNCHANGED).type(), CV_16UC1);
}

TEST(CliRender, AovExtensionMismatchAndBadModesAreUsageErrors) {
  EXPECT_EQ(batch({"render", "builtin:sphere", "--aov", "depth", "-o", out("d.png")}).exitCode, 2);
  EXPECT_EQ(batch({"render", "builtin:sphere", "--aov", "normal", "-o", out("n.tiff")}).exitCode,
            2);
  EXPECT_EQ(batch({"render", "builtin:sphere", "--aov", "albedo", "-o", out("n.png")}).exitCode, 2);
  EXPECT_EQ(batch({"render", "builtin:sphere", "--surface", "voxels", "-o", out("n.png")}).exitCode,
            2);
  EXPECT_EQ(batch({"render", "builtin:sphere", "--normals", "magic", "-o", out("n.png")}).exitCode,
            2);
  EXPECT_EQ(batch({"render", "builtin:sphere", "-k", "4", "-o", out("n.png")}).exitCode, 2);
  EXPECT_EQ(
      batch({"render", "builtin:sphere", "--point-path", "warp", "-o", out("n.png")}).exitCode, 2);
  EXPECT_EQ(batch({"render", "builtin:sphere", "--light", "sun", "-o", out("n.png")}).exitCode, 2);
  EXPECT_EQ(
      batch({"render", "builtin:sphere", "--set", "eibpr.key_light=[0,0,0]", "-o", out("n.png")})
          .exitCode,
      2);
  EXPECT_EQ(
      batch({"render", "builtin:sphere", "--set", "painterly.fade=2", "-o", out("n.png")}).exitCode,
      2);
}

TEST(CliRender, TheLightIsAKeyLightOrAHeadlight) {
  const std::string key = out("light_key.png"), head = out("light_head.png");
  ASSERT_EQ(batch({"render", "builtin:sphere", "--effect", "normal", "-o", key, "--width", "96",
                   "--height", "96"})
                .exitCode,
            0);
  ASSERT_EQ(batch({"render", "builtin:sphere", "--effect", "normal", "--light", "headlight", "-o",
                   head, "--width", "96", "--height", "96"})
                .exitCode,
            0);
  // The key light comes from the upper left: the sphere's upper left is
  // brighter than its lower right; under the headlight they match.
  const cv::Mat k = cv::imread(key, cv::IMREAD_GRAYSCALE),
                h = cv::imread(head, cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(k.empty() || h.empty());
  const auto at = [](const cv::Mat& m, double fx, double fy) {
    return static_cast<int>(
        m.at<uchar>(static_cast<int>(fy * m.rows), static_cast<int>(fx * m.cols)));
  };
  EXPECT_GT(at(k, 0.38, 0.38), at(k, 0.62, 0.62) + 40);
  EXPECT_NEAR(at(h, 0.38, 0.38), at(h, 0.62, 0.62), 12);
}

TEST(CliRender, SsaaTakesOneTwoOrFour) {
  const std::string path = out("ssaa2.png");
  const ProcessResult two = batch({"render", "builtin:sphere", "--effect", "normal", "--ssaa", "2",
                                   "-o", path, "--width", "64", "--height", "48"});
  ASSERT_EQ(two.exitCode, 0) << two.err;
  const cv::Mat img = cv::imread(path);
  EXPECT_EQ(img.size(), cv::Size(64, 48)) << "the output size, not the supersampled one";
  const ProcessResult three = batch({"render", "builtin:sphere", "--ssaa", "3", "-o", path});
  EXPECT_EQ(three.exitCode, 2) << three.err;
  EXPECT_NE(three.err.find("1, 2 or 4"), std::string::npos) << three.err;
  // The style key through --set, as every eibpr key.
  EXPECT_EQ(batch({"render", "builtin:sphere", "--set", "eibpr.ssaa=8", "-o", path}).exitCode, 2);
}

TEST(CliPainterly, DefaultEffectStylesSetsAndSeedsAreDeterministic) {
  const std::string a = out("paint_a.png"), b = out("paint_b.png"), c = out("paint_c.png");
  ASSERT_EQ(
      batch({"render", "builtin:scene", "-o", a, "--width", "160", "--height", "160"}).exitCode, 0);
  ASSERT_EQ(
      batch({"render", "builtin:scene", "-o", b, "--width", "160", "--height", "160"}).exitCode, 0);
  auto bytes = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  EXPECT_EQ(bytes(a), bytes(b)) << "two runs, identical PNG bytes";
  ASSERT_EQ(batch({"render", "builtin:scene", "-o", c, "--width", "160", "--height", "160",
                   "--seed", "7"})
                .exitCode,
            0);
  EXPECT_NE(bytes(a), bytes(c)) << "another seed, another painting";
  const ProcessResult styled =
      batch({"render", "builtin:scene", "-o", out("paint_d.png"), "--width", "96", "--height", "96",
             "--style", "impasto", "--set", "painterly.layers=1", "--set", "painterly.brush=dry"});
  EXPECT_EQ(styled.exitCode, 0) << styled.err;
}

TEST(CliPainterly, BadStylesAndOverridesAreUsageErrors) {
  EXPECT_EQ(batch({"render", "builtin:sphere", "-o", out("x.png"), "--style", "cubism"}).exitCode,
            2);
  const ProcessResult badKey =
      batch({"render", "builtin:sphere", "-o", out("x.png"), "--set", "painterly.nope=1"});
  EXPECT_EQ(badKey.exitCode, 2);
  EXPECT_NE(badKey.err.find("painterly.nope"), std::string::npos) << badKey.err;
  EXPECT_EQ(batch({"render", "builtin:sphere", "-o", out("x.png"), "--set", "painterly.layers=9"})
                .exitCode,
            2);
  EXPECT_EQ(batch({"render", "builtin:sphere", "-o", out("x.png"), "--effect", "cubist"}).exitCode,
            2);
  const std::string broken = out("broken_style.json");
  std::ofstream(broken) << "{ \"painterly\": { \"layers\": ";
  const ProcessResult r =
      batch({"render", "builtin:sphere", "-o", out("x.png"), "--style", broken});
  EXPECT_EQ(r.exitCode, 1) << r.err;  // a file that cannot be read as a style: an input error
  EXPECT_NE(r.err.find("broken_style.json"), std::string::npos) << r.err;
}

TEST(CliConvert, WritesABinaryPlyTheLoaderReadsBack) {
  const std::string path = out("convert_dense.ply");
  fs::remove(path);
  const ProcessResult r = batch({"convert", "builtin:dense:4000", "-o", path});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << "stdout carries only requested output: " << r.out;
  EXPECT_NE(r.err.find("4000 points"), std::string::npos) << r.err;
  const pbpr::PointCloud written = pbpr::loadInput("builtin:dense:4000");
  const pbpr::PointCloud back = pbpr::loadInput(path);
  ASSERT_EQ(back.size(), written.size());
  ASSERT_TRUE(back.hasColor());
  std::size_t different = 0;
  for (std::size_t i = 0; i < back.size(); ++i)
    different += back.positions[i] != written.positions[i] || back.colors[i] != written.colors[i];
  EXPECT_EQ(different, 0u) << "the same points, bit for bit";
}

TEST(CliConvert, MergesInputsAndDenoises) {
  const std::string path = out("convert_merged.ply");
  const ProcessResult r =
      batch({"convert", "builtin:sphere", "builtin:dense:20k", "--denoise", "sor", "-o", path});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("denoise sor"), std::string::npos) << r.err;
  const pbpr::PointCloud back = pbpr::loadInput(path);
  EXPECT_GT(back.size(), 100000u) << "both inputs (100,000 + 20,000 points, less what sor removed)";
  EXPECT_LE(back.size(), 120000u);
  EXPECT_TRUE(back.hasColor());
  EXPECT_EQ(back.scanCount(), 1u) << "one file, one scan";
}

TEST(CliConvert, ExitCodesFollowTheConventions) {
  const std::vector<std::vector<std::string>> usage = {
      {"convert", "builtin:sphere"},                      // no -o
      {"convert", "-o", out("c.ply")},                    // no INPUT
      {"convert", "builtin:sphere", "-o", out("c.png")},  // not a PLY
      {"convert", "builtin:dense:0", "-o", out("c.ply")},
      {"convert", "builtin:dense:12x", "-o", out("c.ply")},
      {"convert", "builtin:sphere", "--denoise", "blur", "-o", out("c.ply")},
  };
  for (const auto& args : usage) {
    const ProcessResult r = batch(args);
    EXPECT_EQ(r.exitCode, 2) << args.back() << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  const ProcessResult noFolder = batch({"convert", "builtin:sphere", "-o", "/no/such/dir/c.ply"});
  EXPECT_EQ(noFolder.exitCode, 1) << noFolder.err;
  EXPECT_NE(noFolder.err.find("/no/such/dir"), std::string::npos) << noFolder.err;
  const ProcessResult missing = batch({"convert", "/no/such/scan.ply", "-o", out("c.ply")});
  EXPECT_EQ(missing.exitCode, 1) << missing.err;
  EXPECT_NE(missing.err.find("/no/such/scan.ply"), std::string::npos) << missing.err;
}
