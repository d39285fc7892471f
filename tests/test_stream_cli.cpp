// pbpr-batch on a COPC file (streamed): a turntable's frames byte for byte
// the same in a shard and a frame range of another run (a frame depends on its
// camera and the file alone); a damaged node and a bad --memory-limit.

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "run_process.h"

namespace fs = std::filesystem;
using pbpr::test::ProcessResult;
using pbpr::test::runProcess;

namespace {

const fs::path& workDir() {
  static const fs::path dir = [] {
    const fs::path d = fs::path(PBPR_TEST_BINARY_DIR) / "stream_cli";
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

// builtin:dense:300000 as COPC, nodes small enough for a few levels.
const fs::path& copcFile() {
  static const fs::path file = [] {
    const fs::path f = workDir() / "dense.copc.laz";
    const ProcessResult r =
        runProcess({PBPR_BATCH_EXE, "convert", "builtin:dense:300000", "-o", f.string()});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return f;
  }();
  return file;
}

std::string bytesOf(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

ProcessResult turntable(const fs::path& dir, std::vector<std::string> extra) {
  std::vector<std::string> args = {PBPR_BATCH_EXE,
                                   "turntable",
                                   copcFile().string(),
                                   "-o",
                                   dir.string(),
                                   "--frames",
                                   "4",
                                   "--width",
                                   "96",
                                   "--height",
                                   "72",
                                   "--memory-limit",
                                   "96M",
                                   "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  return runProcess(args);
}

}  // namespace

TEST(StreamCli, TurntableFramesAreTheSameAcrossRunsShardsAndRanges) {
  // Three runs: the whole turn, shard 1 of 2 (frames 1 and 3, after
  // frame 1 of its own) and frame 2 alone.
  const fs::path a = workDir() / "a", shard = workDir() / "shard", range = workDir() / "range";
  ProcessResult r = turntable(a, {});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = turntable(shard, {"--shard", "1/2"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = turntable(range, {"--frames-range", "2:3"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (int f = 0; f < 4; ++f) {
    const std::string name = "frame_000" + std::to_string(f) + ".png";
    const std::string frame = bytesOf(a / name);
    ASSERT_FALSE(frame.empty()) << name;
    if (f % 2 == 1) {
      EXPECT_EQ(frame, bytesOf(shard / name)) << name << ": shard 1/2";
    }
    if (f == 2) {
      EXPECT_EQ(frame, bytesOf(range / name)) << name << ": alone";
    }
  }
}

TEST(StreamCli, ADamagedNodeIsAnErrorNamingTheFileAndTheNode) {
  // The last entry of the root hierarchy page with points: its chunk moved
  // past the end of the file.
  std::string bytes = bytesOf(copcFile());
  ASSERT_GT(bytes.size(), 600u);
  const auto u16 = [&](std::size_t at) {
    return static_cast<std::size_t>(static_cast<unsigned char>(bytes[at])) |
           static_cast<std::size_t>(static_cast<unsigned char>(bytes[at + 1])) << 8;
  };
  const auto u64 = [&](std::size_t at) {
    std::uint64_t v = 0;
    for (int k = 7; k >= 0; --k) v = v << 8 | static_cast<unsigned char>(bytes[at + k]);
    return v;
  };
  const std::size_t info = u16(94) + 54;  // the header's size, then the copc VLR's header
  ASSERT_EQ(bytes.substr(u16(94) + 2, 4), "copc");
  const std::uint64_t page = u64(info + 40), pageSize = u64(info + 48);
  ASSERT_LE(page + pageSize, bytes.size());
  std::size_t entry = 0;
  for (std::uint64_t at = page + pageSize; at >= page + 32 && entry == 0; at -= 32) {
    const auto count = static_cast<std::int32_t>(u64(static_cast<std::size_t>(at) - 8) >> 32);
    if (count > 0) entry = static_cast<std::size_t>(at - 32);
  }
  ASSERT_GT(entry, 0u) << "no node with points in the root page";
  const std::uint64_t past = bytes.size() + 1000;
  for (int k = 0; k < 8; ++k) bytes[entry + 16 + k] = static_cast<char>((past >> (8 * k)) & 0xff);
  const fs::path damaged = workDir() / "damaged.copc.laz";
  std::ofstream(damaged, std::ios::binary) << bytes;
  const ProcessResult r =
      runProcess({PBPR_BATCH_EXE, "render", damaged.string(), "-o",
                  (workDir() / "damaged.png").string(), "--width", "64", "--height", "48"});
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("damaged.copc.laz: node "), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(workDir() / "damaged.png"));
}

TEST(StreamCli, ABadMemoryLimitIsAUsageError) {
  const ProcessResult r = runProcess({PBPR_BATCH_EXE, "render", copcFile().string(), "-o",
                                      (workDir() / "x.png").string(), "--memory-limit", "lots"});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("--memory-limit"), std::string::npos) << r.err;
}
