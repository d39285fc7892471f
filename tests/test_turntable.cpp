// pbpr-batch turntable: frames and names, the manifest, shards whose union
// is the single run byte for byte, SIGINT then --resume, usage errors.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "image_compare.h"
#include "run_process.h"

namespace fs = std::filesystem;
using pbpr::test::ProcessResult;
using pbpr::test::runProcess;

namespace {

const std::string kBatch = PBPR_BATCH_EXE;
constexpr int kFrames = 9;

std::vector<std::string> turntableArgs(const fs::path& dir, std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {kBatch,
                                "turntable",
                                "builtin:scene",
                                "-o",
                                dir.string(),
                                "--frames",
                                std::to_string(kFrames),
                                "--width",
                                "96",
                                "--height",
                                "96"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(pbpr::test::outputDir()) / "turntable" / name;
  fs::remove_all(d);
  return d;
}

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string frame(int f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%04d.png", f);
  return buf;
}

std::vector<std::string> pngsIn(const fs::path& d) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(d)) {
    const std::string n = e.path().filename().string();
    if (n.size() > 4 && n.substr(n.size() - 4) == ".png") names.push_back(n);
  }
  std::sort(names.begin(), names.end());
  return names;
}

const fs::path& singleRun() {
  static const fs::path d = [] {
    const fs::path dir = fresh("single");
    const ProcessResult r =
        runProcess(turntableArgs(dir, {"--contact-sheet", (dir / "sheet.png").string()}));
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return dir;
  }();
  return d;
}

}  // namespace

TEST(Turntable, FramesManifestAndSheet) {
  const fs::path& d = singleRun();
  std::vector<std::string> expected;
  for (int f = 0; f < kFrames; ++f) expected.push_back(frame(f));
  expected.push_back("sheet.png");
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(pngsIn(d), expected);
  std::ifstream in(d / "run.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("status"), "complete");
  EXPECT_EQ(j.at("complete").get<int>(), kFrames);
  EXPECT_EQ(j.at("frame_ms").size(), static_cast<std::size_t>(kFrames));
  EXPECT_EQ(j.at("settings").at("inputs").at(0).at("input"), "builtin:scene");
  EXPECT_EQ(j.at("settings").at("inputs").at(0).at("hash").get<std::string>().rfind("fnv1a64:", 0),
            0u);
  EXPECT_TRUE(j.at("settings").at("style").contains("painterly"));
  EXPECT_EQ(j.at("seed").get<int>(), 1);
  EXPECT_FALSE(j.at("renderer").at("renderer").get<std::string>().empty());
  for (const auto& e : fs::directory_iterator(d)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos)
        << "left a temporary file: " << e.path();
  }
}

TEST(Turntable, UnionOfThreeShardsIsTheSingleRunByteForByte) {
  const fs::path shared = fresh("shards");
  for (int i = 0; i < 3; ++i) {
    const ProcessResult r =
        runProcess(turntableArgs(shared, {"--shard", std::to_string(i) + "/3", "--quiet"}));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(fs::exists(shared / ("run-" + std::to_string(i) + "-of-3.json")));
  }
  // auto/N from a Kubernetes Indexed Job's index renders the same shard.
  const fs::path k8s = fresh("shard_auto");
  const ProcessResult r = runProcess(turntableArgs(k8s, {"--shard", "auto/3", "--quiet"}),
                                     {{"JOB_COMPLETION_INDEX", "1"}});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(fs::exists(k8s / frame(1)));
  EXPECT_FALSE(fs::exists(k8s / frame(0)));
  EXPECT_EQ(bytes(k8s / frame(4)), bytes(singleRun() / frame(4)));
  for (int f = 0; f < kFrames; ++f) {
    ASSERT_TRUE(fs::exists(shared / frame(f))) << frame(f);
    EXPECT_EQ(bytes(shared / frame(f)), bytes(singleRun() / frame(f))) << frame(f);
  }
}

TEST(Turntable, InterruptedThenResumedEndsIdenticalAndRendersOnlyWhatIsMissing) {
  const fs::path d = fresh("resume");
  std::vector<std::string> args = turntableArgs(d, {"--quiet"});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execv(argv[0], argv.data());
    _exit(127);
  }
  // Wait for the first frames, then SIGINT.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(d / frame(2)) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal instead of stopping cleanly";
  const int code = WEXITSTATUS(status);
  const std::vector<std::string> partial = pngsIn(d);
  if (code == 0) GTEST_SKIP() << "the run finished before SIGINT arrived";
  EXPECT_EQ(code, 130);
  ASSERT_LT(partial.size(), static_cast<std::size_t>(kFrames));
  for (const auto& e : fs::directory_iterator(d)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos)
        << "a partial file: " << e.path();
  }
  for (const std::string& name : partial) {
    EXPECT_EQ(bytes(d / name), bytes(singleRun() / name))
        << "an interrupted run's frame is whole: " << name;
  }
  const ProcessResult resumed = runProcess(turntableArgs(d, {"--resume"}));
  ASSERT_EQ(resumed.exitCode, 0) << resumed.err;
  const std::string rendered = "(" + std::to_string(kFrames - partial.size()) + " rendered)";
  EXPECT_NE(resumed.err.find(rendered), std::string::npos)
      << "expected " << rendered << " in: " << resumed.err;
  for (int f = 0; f < kFrames; ++f)
    EXPECT_EQ(bytes(d / frame(f)), bytes(singleRun() / frame(f))) << frame(f);
  // Resuming with other settings is refused.
  const ProcessResult other = runProcess(turntableArgs(d, {"--resume", "--seed", "5"}));
  EXPECT_EQ(other.exitCode, 1);
  EXPECT_NE(other.err.find("other settings"), std::string::npos) << other.err;
}

TEST(Turntable, UsageAndRuntimeErrors) {
  const fs::path d = fresh("errors");
  const std::vector<std::vector<std::string>> usage = {
      {"--frames", "0"},    {"--axis", "w"},           {"--shard", "3/3"},
      {"--shard", "x/2"},   {"--frames-range", "5:2"}, {"--video", (d / "a.gif").string()},
      {"--distance", "-1"}, {"--no-such-flag"},        {"--elevation", "95"},
  };
  for (const auto& extra : usage) {
    const ProcessResult r = runProcess(
        turntableArgs(d, extra), {{"-SLURM_ARRAY_TASK_ID", ""}, {"-JOB_COMPLETION_INDEX", ""}});
    EXPECT_EQ(r.exitCode, 2) << extra[0] << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one clear line: " << r.err;
  }
  // A bad --video is refused before the output folder is made.
  const fs::path untouched = d / "never-made";
  const ProcessResult mkv =
      runProcess({kBatch, "turntable", "builtin:sphere", "-o", untouched.string(), "--frames", "2",
                  "--video", (d / "v.mkv").string()});
  EXPECT_EQ(mkv.exitCode, 2) << mkv.err;
  EXPECT_FALSE(fs::exists(untouched)) << "a usage error made the output folder";
  const ProcessResult noEnv =
      runProcess(turntableArgs(d, {"--shard", "auto/4"}),
                 {{"-SLURM_ARRAY_TASK_ID", ""}, {"-JOB_COMPLETION_INDEX", ""}});
  EXPECT_EQ(noEnv.exitCode, 2);
  EXPECT_NE(noEnv.err.find("SLURM_ARRAY_TASK_ID"), std::string::npos) << noEnv.err;
  const ProcessResult unwritable =
      runProcess({kBatch, "turntable", "builtin:sphere", "-o", "/proc/pbpr-out", "--frames", "2"});
  EXPECT_EQ(unwritable.exitCode, 1) << unwritable.err;
  EXPECT_NE(unwritable.err.find("/proc/pbpr-out"), std::string::npos) << unwritable.err;
}
