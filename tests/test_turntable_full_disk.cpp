// pbpr-batch turntable on a full disk: the manifest's
// write fails with its reason and leaves no temporary file, a run that
// cannot record its end exits 1 and says so, and --resume clears what an
// earlier run left behind. A full disk is simulated with a file size limit
// (RLIMIT_FSIZE, `ulimit -f`, which binds root too): a write beyond it fails
// with EFBIG, SIGXFSZ being ignored.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "image_compare.h"
#include "run_process.h"

namespace fs = std::filesystem;
using pbpr::test::ProcessResult;
using pbpr::test::runProcess;

namespace {

const std::string kBatch = PBPR_BATCH_EXE;

std::vector<std::string> tinyTurntable(const fs::path& dir, int frames,
                                       std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {kBatch,
                                "turntable",
                                "builtin:sphere",
                                "-o",
                                dir.string(),
                                "--frames",
                                std::to_string(frames),
                                "--width",
                                "16",
                                "--height",
                                "16",
                                "--quiet"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// `argv` under a file size limit of `kib` KiB (bash's ulimit -f unit).
std::vector<std::string> withFileSizeLimit(int kib, const std::vector<std::string>& argv) {
  std::vector<std::string> a = {"/bin/bash", "-c",
                                "trap '' XFSZ; ulimit -f " + std::to_string(kib) + "; exec \"$@\"",
                                "bash"};
  a.insert(a.end(), argv.begin(), argv.end());
  return a;
}

// The TSan runtime itself faults (SIGBUS in its own mappings) under a file
// size limit of 64 KiB (at 1 MiB it starts), before main: the simulation cannot run in
// the TSan tree (make tsan). The normal and ASan trees run these tests.
#if defined(__SANITIZE_THREAD__)
#define SKIP_UNDER_TSAN() \
  GTEST_SKIP() << "the TSan runtime faults (SIGBUS) under ulimit -f; run in the other trees"
#else
#define SKIP_UNDER_TSAN() (void)0
#endif

fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(pbpr::test::outputDir()) / "turntable_full_disk" / name;
  fs::remove_all(d);
  return d;
}

std::vector<std::string> temporaries(const fs::path& d) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(d)) {
    const std::string n = e.path().filename().string();
    if (n.find(".tmp") != std::string::npos) names.push_back(n);
  }
  return names;
}

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

void touch(const fs::path& p) {
  std::ofstream(p) << "";
}

}  // namespace

TEST(TurntableFullDisk, ManifestThatCannotBeWrittenSaysWhyAndLeavesNoTemporaryFile) {
  SKIP_UNDER_TSAN();
  // 1 KiB: the 16 x 16 frames would fit, the first manifest (its settings
  // and style, about 3 KB) does not.
  const fs::path d = fresh("first_write");
  const ProcessResult r = runProcess(withFileSizeLimit(1, tinyTurntable(d, 4)));
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find((d / "run.json").string() + ": cannot write the manifest"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << "the reason: " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(fs::exists(d / "run.json"));
  EXPECT_TRUE(temporaries(d).empty()) << "left " << temporaries(d).front();
}

TEST(TurntableFullDisk, RunThatCannotRecordItsEndExitsOneAndResumeFinishesIt) {
  SKIP_UNDER_TSAN();
  // The whole run's manifest, then a limit that lets the first one through
  // but not the manifest of the finished run: the disk fills mid-run.
  constexpr int kFrames = 64;  // each frame's time adds ~30 bytes to the manifest
  const fs::path whole = fresh("whole");
  const ProcessResult full = runProcess(tinyTurntable(whole, kFrames));
  ASSERT_EQ(full.exitCode, 0) << full.err;
  nlohmann::json first = readJson(whole / "run.json");
  const std::size_t finalBytes = fs::file_size(whole / "run.json");
  first["frame_ms"] = nlohmann::json::object();
  first.erase("complete");
  first["status"] = "running";
  const std::size_t firstBytes = first.dump(2).size() + 1;
  const int kib = static_cast<int>(firstBytes / 1024) + 1;
  ASSERT_LT(kib * 1024 + 200, static_cast<int>(finalBytes))
      << "the manifest grows too little for the test: " << firstBytes << " -> " << finalBytes;

  const fs::path d = fresh("mid_run");
  const ProcessResult r = runProcess(withFileSizeLimit(kib, tinyTurntable(d, kFrames)));
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find((d / "run.json").string() + ": cannot write the manifest"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("could not record that the run failed"), std::string::npos)
      << "stderr says the status is stale: " << r.err;
  EXPECT_TRUE(temporaries(d).empty()) << "left " << temporaries(d).front();
  EXPECT_EQ(readJson(d / "run.json").at("status"), "running")
      << "the last manifest that fitted is whole";

  // What an older run (or a killed one) leaves: its temporary files. --resume
  // removes this run's own (the manifest's, its frames'), not another
  // shard's, and finishes the sequence.
  touch(d / ".run.json.tmp-123-456");
  touch(d / ".frame_0003.png.tmp-123-456.png");
  touch(d / ".run-1-of-3.json.tmp-123-456");
  const ProcessResult resumed = runProcess(tinyTurntable(d, kFrames, {"--resume"}));
  ASSERT_EQ(resumed.exitCode, 0) << resumed.err;
  EXPECT_EQ(temporaries(d), std::vector<std::string>{".run-1-of-3.json.tmp-123-456"});
  const nlohmann::json done = readJson(d / "run.json");
  EXPECT_EQ(done.at("status"), "complete");
  EXPECT_FALSE(done.contains("error"));
  EXPECT_EQ(done.at("complete").get<int>(), kFrames);
}

TEST(TurntableFullDisk, FailedRunRecordsItsError) {
  SKIP_UNDER_TSAN();
  // Room for the manifest but not for a 64 x 64 frame: the frame's write
  // fails, the manifest says "failed" and why, and nothing half-written stays.
  const fs::path d = fresh("frame_write");
  const ProcessResult r = runProcess(
      withFileSizeLimit(5, {kBatch, "turntable", "builtin:sphere", "-o", d.string(), "--frames",
                            "3", "--width", "200", "--height", "200", "--quiet"}));
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("frame_0000.png"), std::string::npos) << r.err;
  EXPECT_TRUE(temporaries(d).empty()) << "left " << temporaries(d).front();
  const nlohmann::json j = readJson(d / "run.json");
  EXPECT_EQ(j.at("status"), "failed");
  EXPECT_NE(j.at("error").get<std::string>().find("frame_0000.png"), std::string::npos)
      << j.at("error");
  EXPECT_FALSE(fs::exists(d / "frame_0000.png"));
}
