// pbpr-batch path and paths: a short path on builtin:scene (its first frame
// is `render` at the first key), the default grain (surface on a path,
// screen in a still), shards whose union is the single run byte
// for byte, sizes in first_frame units from frame 0 of the whole run,
// --resume refusing a changed path, the path's style in force, the paths
// templates and their style, errors with their exit codes, and SIGTERM while the run
// prepares.
#include <gtest/gtest.h>
#include <pbpr/camera_path.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "image_compare.h"
#include "run_process.h"

namespace fs = std::filesystem;
using pbpr::test::ProcessResult;
using pbpr::test::runProcess;

namespace {

const std::string kBatch = PBPR_BATCH_EXE;
constexpr int kFrames = 4;

fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(pbpr::test::outputDir()) / "path" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// Three keys round builtin:scene (radius about 1.2 about (0, 0.86, 0)).
const char* kPath = R"({"speed": "constant", "keys": [
  {"time": 0, "eye": [0.5, 1.6, 3.6], "target": [0, 0.85, 0], "fov": 40},
  {"time": 1, "eye": [2.4, 1.2, 2.2], "target": [0, 0.8, 0], "fov": 35},
  {"time": 2, "eye": [2.0, 1.0, 0.6], "target": [0, 0.9, 0], "up": [0, 1, 0.1], "fov": 45}]})";

std::vector<std::string> pathArgs(const fs::path& pathFile, const fs::path& dir,
                                  std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {kBatch,
                                "path",
                                "builtin:scene",
                                "--camera-path",
                                pathFile.string(),
                                "-o",
                                dir.string(),
                                "--frames",
                                std::to_string(kFrames),
                                "--width",
                                "64",
                                "--height",
                                "64",
                                "-q"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::string frame(int f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%04d.png", f);
  return buf;
}

// One single run of kPath, shared by the tests that compare against it.
const fs::path& singleRun() {
  static const fs::path d = [] {
    const fs::path dir = fresh("single");
    writeText(dir / "p.json", kPath);
    const ProcessResult r = runProcess(pathArgs(dir / "p.json", dir / "out"));
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return dir;
  }();
  return d;
}

TEST(PathCli, RendersEveryFrameWithThePathsHashInTheManifest) {
  const fs::path out = singleRun() / "out";
  for (int f = 0; f < kFrames; ++f) EXPECT_TRUE(fs::exists(out / frame(f))) << f;
  EXPECT_FALSE(fs::exists(out / frame(kFrames)));
  EXPECT_NE(bytes(out / frame(0)), bytes(out / frame(1)));  // the camera moves
  const nlohmann::json m = nlohmann::json::parse(bytes(out / "run.json"));
  EXPECT_EQ(m["status"], "complete");
  EXPECT_EQ(m["settings"]["frames"], kFrames);
  EXPECT_EQ(m["settings"]["camera_path"]["hash"].get<std::string>().rfind("fnv1a64:", 0), 0u);
}

// `render` at the first key, a still; `extra` after its options.
ProcessResult renderKey0(const fs::path& png, std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {
      kBatch,     "render",   "builtin:scene", "-o", png.string(), "--eye", "0.5,1.6,3.6",
      "--target", "0,0.85,0", "--fov",         "40", "--width",    "64",    "--height",
      "64"};
  a.insert(a.end(), extra.begin(), extra.end());
  return runProcess(a);
}

const char* kSurfaceGrain = "painterly.post.grain_space=surface";

// A path's frames take the grain of a sequence (the default grain space,
// auto, is surface there): its frames are `render` at the keys with the
// surface grain set.
TEST(PathCli, ItsFirstAndLastFramesAreRenderAtTheFirstAndLastKeys) {
  const fs::path dir = singleRun();
  const ProcessResult first = renderKey0(dir / "key0.png", {"--set", kSurfaceGrain});
  ASSERT_EQ(first.exitCode, 0) << first.err;
  EXPECT_EQ(bytes(dir / "key0.png"), bytes(dir / "out" / frame(0)));
  const ProcessResult last =
      runProcess({kBatch, "render", "builtin:scene", "-o", (dir / "key2.png").string(), "--eye",
                  "2,1,0.6", "--target", "0,0.9,0", "--up", "0,1,0.1", "--fov", "45", "--width",
                  "64", "--height", "64", "--set", kSurfaceGrain});
  ASSERT_EQ(last.exitCode, 0) << last.err;
  // --up is made unit by the path (a float rounding of the view at most).
  const cv::Mat a = cv::imread((dir / "key2.png").string());
  const cv::Mat b = cv::imread((dir / "out" / frame(kFrames - 1)).string());
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  EXPECT_LT(cv::norm(a, b, cv::NORM_L1) / static_cast<double>(a.total() * 3), 2.0);
}

// The default grain space (auto) resolves to surface on every frame of a
// path and to screen in a still; a grain space set explicitly is kept by
// both.
TEST(PathCli, TheDefaultGrainIsSurfaceOnAPathAndScreenInAStill) {
  const fs::path dir = fresh("grain");
  writeText(dir / "p.json", kPath);
  const auto pathFrame = [&](const std::string& name, std::vector<std::string> extra) {
    extra.insert(extra.end(), {"--frames-range", "1:2"});
    const ProcessResult r = runProcess(pathArgs(dir / "p.json", dir / name, extra));
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return bytes(dir / name / frame(1));
  };
  const std::string byDefault = bytes(singleRun() / "out" / frame(1));
  EXPECT_EQ(pathFrame("surface", {"--set", kSurfaceGrain}), byDefault);
  EXPECT_NE(pathFrame("screen", {"--set", "painterly.post.grain_space=screen"}), byDefault);
  const nlohmann::json m = nlohmann::json::parse(bytes(singleRun() / "out" / "run.json"));
  EXPECT_EQ(m["settings"]["style"]["painterly"]["post"]["grain_space"], "surface");

  for (const char* still : {"default", "screen", "surface"}) {
    std::vector<std::string> extra;
    if (std::string(still) != "default")
      extra = {"--set", std::string("painterly.post.grain_space=") + still};
    const ProcessResult r = renderKey0(dir / (std::string(still) + ".png"), extra);
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  EXPECT_EQ(bytes(dir / "default.png"), bytes(dir / "screen.png"));
  EXPECT_NE(bytes(dir / "default.png"), bytes(dir / "surface.png"));
}

// Sizes in first_frame units come from frame 0 of the whole run: frame 2
// alone (--frames-range 2:3, its camera nearer than frame 0's) is frame 2 of
// the whole run, and frame 0 is a still at the first key, which resolves
// the unit with its own camera; the last frame's strokes, fixed in the
// world, differ from a still's there.
TEST(PathCli, FirstFrameSizesComeFromFrameZeroOfTheWholeRun) {
  const fs::path dir = fresh("first_frame");
  writeText(dir / "p.json", kPath);
  const std::vector<std::string> film = {"--style", "film", "--set", kSurfaceGrain};
  const auto run = [&](const std::string& name, std::vector<std::string> extra) {
    extra.insert(extra.begin(), film.begin(), film.end());
    const ProcessResult r = runProcess(pathArgs(dir / "p.json", dir / name, extra));
    EXPECT_EQ(r.exitCode, 0) << r.err;
  };
  run("whole", {});
  run("alone", {"--frames-range", "2:3"});
  EXPECT_EQ(bytes(dir / "alone" / frame(2)), bytes(dir / "whole" / frame(2)));
  EXPECT_FALSE(fs::exists(dir / "alone" / frame(1)));
  const ProcessResult still = renderKey0(dir / "key0.png", film);
  ASSERT_EQ(still.exitCode, 0) << still.err;
  EXPECT_EQ(bytes(dir / "key0.png"), bytes(dir / "whole" / frame(0)));
  // Pixel sizes (the default style) give another frame 2.
  EXPECT_NE(bytes(dir / "whole" / frame(2)), bytes(singleRun() / "out" / frame(2)));

  // The last frame (the last key, nearer and wider than the first) keeps
  // the first key's world size, 14 px x 2 d tan(20 deg) / 64 at d = |eye -
  // target| of key 0: it is a still at the last key with that world size,
  // not a still there in first_frame units (its own camera's size).
  const double d = std::sqrt(0.5 * 0.5 + 0.75 * 0.75 + 3.6 * 3.6);
  char world[64];
  std::snprintf(world, sizeof world, "painterly.stroke_size=%.9g",
                14.0 * 2.0 * d * std::tan(20.0 * 3.14159265358979 / 180.0) / 64.0);
  const auto lastKey = [&](const std::string& name, const std::vector<std::string>& extra) {
    std::vector<std::string> a = {kBatch,
                                  "render",
                                  "builtin:scene",
                                  "-o",
                                  (dir / name).string(),
                                  "--eye",
                                  "2,1,0.6",
                                  "--target",
                                  "0,0.9,0",
                                  "--up",
                                  "0,1,0.1",
                                  "--fov",
                                  "45",
                                  "--width",
                                  "64",
                                  "--height",
                                  "64"};
    a.insert(a.end(), extra.begin(), extra.end());
    const ProcessResult r = runProcess(a);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return cv::imread((dir / name).string());
  };
  const cv::Mat last = cv::imread((dir / "whole" / frame(kFrames - 1)).string());
  const cv::Mat fixedInWorld = lastKey(
      "world.png", {"--set", kSurfaceGrain, "--set", "painterly.size_unit=world", "--set", world,
                    "--set", "painterly.layers=3", "--set", "painterly.post.edge_strength=0.2"});
  const cv::Mat ownCamera = lastKey("own.png", film);
  ASSERT_FALSE(last.empty() || fixedInWorld.empty() || ownCamera.empty());
  const auto meanDiff = [](const cv::Mat& a, const cv::Mat& b) {
    return cv::norm(a, b, cv::NORM_L1) / static_cast<double>(a.total() * 3);
  };
  // --up is made unit by the path (a float rounding of the view at most).
  EXPECT_LT(meanDiff(last, fixedInWorld), 2.0);
  EXPECT_GT(meanDiff(last, ownCamera), 2.0 * meanDiff(last, fixedInWorld) + 0.5);
}

TEST(PathCli, ShardsUnionIsTheSingleRunByteForByte) {
  const fs::path dir = fresh("shards");
  writeText(dir / "p.json", kPath);
  for (const char* shard : {"0/2", "1/2"}) {
    const ProcessResult r = runProcess(pathArgs(dir / "p.json", dir / "out", {"--shard", shard}));
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  for (int f = 0; f < kFrames; ++f) {
    EXPECT_EQ(bytes(dir / "out" / frame(f)), bytes(singleRun() / "out" / frame(f))) << f;
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "run-0-of-2.json"));
  EXPECT_TRUE(fs::exists(dir / "out" / "run-1-of-2.json"));
}

TEST(PathCli, ResumeRendersTheRestAndRefusesAChangedPath) {
  const fs::path dir = fresh("resume");
  writeText(dir / "p.json", kPath);
  ProcessResult r = runProcess(pathArgs(dir / "p.json", dir / "out", {"--frames-range", "0:2"}));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = runProcess(pathArgs(dir / "p.json", dir / "out", {"--resume"}));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (int f = 0; f < kFrames; ++f) {
    EXPECT_EQ(bytes(dir / "out" / frame(f)), bytes(singleRun() / "out" / frame(f))) << f;
  }
  // The same path with its middle key moved: other frames, refused.
  std::string moved = kPath;
  moved.replace(moved.find("[2.4, 1.2, 2.2]"), 15, "[2.4, 1.3, 2.2]");
  writeText(dir / "p.json", moved);
  r = runProcess(pathArgs(dir / "p.json", dir / "out", {"--resume"}));
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("rendered with other settings"), std::string::npos) << r.err;
}

TEST(PathCli, ThePathsStyleIsInForceUnlessStyleIsGiven) {
  const fs::path dir = fresh("style");
  std::string styled = kPath;
  styled.insert(1, R"("style": "sketch", )");
  writeText(dir / "p.json", styled);
  const auto styleOf = [&](const std::string& name, std::vector<std::string> extra) {
    extra.insert(extra.end(), {"--frames-range", "0:1"});
    const ProcessResult r = runProcess(pathArgs(dir / "p.json", dir / name, extra));
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return nlohmann::json::parse(bytes(dir / name / "run-frames-0-1.json"))["settings"]["style"];
  };
  const nlohmann::json fromPath = styleOf("path", {});
  EXPECT_EQ(fromPath, styleOf("flag", {"--style", "sketch"}));
  const nlohmann::json unstyled = nlohmann::json::parse(bytes(singleRun() / "out" / "run.json"));
  EXPECT_NE(fromPath, unstyled["settings"]["style"]);
}

TEST(PathCli, PathsWritesEachKindAsAPathThatLoads) {
  const fs::path dir = fresh("templates");
  for (const char* kind : {"turntable", "dolly", "crane", "flyover"}) {
    const fs::path file = dir / (std::string(kind) + ".json");
    const ProcessResult r = runProcess(
        {kBatch, "paths", kind, "builtin:scene", "-o", file.string(), "--duration", "3"});
    ASSERT_EQ(r.exitCode, 0) << kind << ": " << r.err;
    const pbpr::CameraPath path = pbpr::CameraPath::load(file.string());
    EXPECT_DOUBLE_EQ(path.duration(), 3.0) << kind;
    EXPECT_GE(path.keys.size(), 2u) << kind;
    // The paths that move into the scene name the film style (strokes fixed
    // in the world from the first frame); a turntable names none.
    EXPECT_EQ(path.styleName, std::string(kind) == "turntable" ? "" : "film") << kind;
  }
  const fs::path sketch = dir / "sketch.json";
  const ProcessResult given = runProcess(
      {kBatch, "paths", "dolly", "builtin:scene", "-o", sketch.string(), "--style", "sketch"});
  ASSERT_EQ(given.exitCode, 0) << given.err;
  EXPECT_EQ(pbpr::CameraPath::load(sketch.string()).styleName, "sketch");
  const ProcessResult unknown = runProcess({kBatch, "paths", "dolly", "builtin:scene", "-o",
                                            (dir / "oils.json").string(), "--style", "oils"});
  EXPECT_EQ(unknown.exitCode, 2);  // as render --style takes an unknown name
  EXPECT_NE(unknown.err.find("oils"), std::string::npos) << unknown.err;
  EXPECT_FALSE(fs::exists(dir / "oils.json"));
  // The turntable's keys lie on its circle: all at one distance from the target.
  const pbpr::CameraPath turn = pbpr::CameraPath::load((dir / "turntable.json").string());
  const double radius = glm::length(turn.keys[0].eye - turn.keys[0].target);
  for (const pbpr::CameraKey& k : turn.keys) {
    EXPECT_NEAR(glm::length(k.eye - k.target), radius, 1e-4 * radius);
  }
}

TEST(PathCli, ErrorsNameTheFileOrOptionWithTheirExitCodes) {
  const fs::path dir = fresh("errors");
  writeText(dir / "p.json", kPath);
  writeText(dir / "bad.json", R"({"keys": [{"time": 0, "eye": [0, 0, 5], "target": [0, 0, 0]},
                                            {"time": 0, "eye": [0, 0, 4], "target": [0, 0, 0]}]})");
  struct Case {
    std::vector<std::string> args;
    int exitCode;
    std::string message;
  };
  const std::string bad = (dir / "bad.json").string();
  const std::string missing = (dir / "missing.json").string();
  std::vector<Case> cases = {
      {pathArgs(bad, dir / "o1"), 1, bad + ": key 1: its time (0.000000 s) must be after key 0's"},
      {pathArgs(missing, dir / "o2"), 1, missing + ": cannot open the camera path file"},
      {pathArgs(dir / "p.json", dir / "o3", {"--duration", "2"}), 2,
       "--frames excludes --duration"},
      {pathArgs(dir / "p.json", dir / "o4", {"--fov", "30"}), 2, "path: --fov: the path's keys"},
      {pathArgs(dir / "p.json", dir / "o5", {"--frames-range", "7:9"}), 2,
       "--frames-range 7:9 holds no frame of 0..3"},
      {pathArgs(dir / "p.json", dir / "o6", {"--effect", "points"}), 2,
       "path --effect must be painterly or normal"},
      {{kBatch, "path", "builtin:scene", "--camera-path", (dir / "p.json").string(), "-o",
        (dir / "o7").string(), "--frames", "0"},
       2,
       "--frames must be at least 1"},
      {{kBatch, "path", "builtin:scene", "--camera-path", (dir / "p.json").string(), "-o",
        (dir / "o8").string(), "--duration", "0"},
       2,
       "--duration must be above 0 seconds"},
      {{kBatch, "paths", "spiral", "builtin:scene", "-o", (dir / "t.json").string()}, 2, "spiral"},
      {{kBatch, "paths", "crane", "builtin:scene", "-o", (dir / "t.json").string(), "--keys", "1"},
       2,
       "--keys must be at least 2"},
  };
  // Between its keys this path's eye passes through its target (frame 1 of 3).
  const std::string through = (dir / "through.json").string();
  writeText(through, R"({"interpolation": "linear", "keys": [
      {"time": 0, "eye": [0, 0.8, 5], "target": [0, 0.8, 0]},
      {"time": 2, "eye": [0, 0.8, -5], "target": [0, 0.8, 0]}]})");
  cases.push_back({{kBatch, "path", "builtin:scene", "--camera-path", through, "-o",
                    (dir / "o9").string(), "--frames", "3", "-q"},
                   1,
                   through + ": frame 1 (1.000000 s): camera: eye and target are the same point"});
  const std::string unknownStyle = (dir / "style.json").string();
  writeText(unknownStyle, std::string(kPath).insert(1, R"("style": "oils", )"));
  cases.push_back({pathArgs(unknownStyle, dir / "o10"), 1, unknownStyle + ": style: "});
  for (const Case& c : cases) {
    const ProcessResult r = runProcess(c.args);
    EXPECT_EQ(r.exitCode, c.exitCode) << c.message << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  }
}

// SIGTERM after the manifest's first "running" but before the first frame
// (while the cloud is prepared: its level of detail, its upload) stops the
// run as between frames: exit 143, the manifest "interrupted", no frame.
TEST(PathCli, SigtermWhileThePointsArePreparedLeavesTheManifestInterrupted) {
  const fs::path d = fresh("sigterm-preparing");
  writeText(d / "p.json", kPath);
  const fs::path out = d / "out";
  std::vector<std::string> args = pathArgs(d / "p.json", out);
  args[2] = "builtin:dense:300k";  // about a second of preparation on two busy cores
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execv(argv[0], argv.data());
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(out / "run.json") && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by SIGTERM instead of stopping cleanly";
  if (WEXITSTATUS(status) == 0) GTEST_SKIP() << "the run finished before SIGTERM arrived";
  EXPECT_EQ(WEXITSTATUS(status), 143);
  std::ifstream in(out / "run.json");
  const nlohmann::json manifest = nlohmann::json::parse(in);
  EXPECT_EQ(manifest.value("status", std::string()), "interrupted");
  EXPECT_FALSE(fs::exists(out / frame(kFrames - 1)));
}

}  // namespace
