// The bad-input catalogue: broken files generated here, each given to
// `pbpr-batch info` in its own process. Every one must fail with exit code
// 1 and one error naming the file (and the line, for a .conf): no crash, no
// hang, nothing on stdout.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include "bad_input.h"
#include "image_compare.h"
#include "las_writer.h"
#include "run_process.h"
#include "sparse_cloud.h"

namespace fs = std::filesystem;
using pbpr::test::ProcessResult;
using pbpr::test::runProcess;

namespace {

fs::path dir() {
  return pbpr::test::scratchDir("bad_input");
}

std::string write(const std::string& name, const std::string& bytes) {
  return pbpr::test::writeScratchFile("bad_input", name, bytes);
}

std::string randomBytes(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng() & 0xff);
  return s;
}

const std::string kPlyAsciiHeader3 =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
    "z\nend_header\n";

using Case = pbpr::test::BadInput;
using pbpr::test::expectCleanFailure;

/// PLY files.
void addPlyCases(std::vector<Case>& c) {
  c.push_back({"truncated ASCII PLY",
               write("truncated_ascii.ply", kPlyAsciiHeader3 + "0 0 0\n1 0 0\n"), ""});
  c.push_back({"truncated binary PLY",
               write("truncated_binary.ply",
                     "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float "
                     "x\nproperty float y\n"
                     "property float z\nend_header\n" +
                         pbpr::test::floatBytes({0, 0, 0, 1, 0, 0, 0, 1})),
               ""});
  c.push_back(
      {"PLY header that lies about the count",
       write("lying_count.ply",
             "ply\nformat ascii 1.0\nelement vertex 1000000\nproperty float x\nproperty float y\n"
             "property float z\nend_header\n0 0 0\n1 1 1\n"),
       ""});
  c.push_back(
      {"PLY with a wrong property type",
       write("wrong_type.ply",
             "ply\nformat ascii 1.0\nelement vertex 2\nproperty quaternion x\nproperty float y\n"
             "property float z\nend_header\n0 0 0\n1 1 1\n"),
       ""});
  c.push_back({"PLY without x y z",
               write("no_xyz.ply",
                     "ply\nformat ascii 1.0\nelement vertex 2\nproperty float a\nproperty float b\n"
                     "property float c\nend_header\n0 0 0\n1 1 1\n"),
               ""});
  c.push_back({"PLY with NaN and Inf coordinates only",
               write("nan_inf.ply", kPlyAsciiHeader3 + "nan 0 0\ninf 1 1\n-inf nan 2\n"), ""});
  c.push_back({"PLY with no vertices",
               write("empty.ply",
                     "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                     "property float z\nend_header\n"),
               ""});
  c.push_back({"PLY whose points are all identical",
               write("identical.ply", kPlyAsciiHeader3 + "1 2 3\n1 2 3\n1 2 3\n"),
               "same position"});
  c.push_back({"0-byte PLY", write("zero.ply", ""), "empty"});
  // A range grid of 0 cells under a 2 x 3 obj_info: refused, not read as
  // 6 points for 4 vertices.
  const std::string gridVertices =
      "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n";
  c.push_back(
      {"range-grid PLY whose range_grid count disagrees with num_cols x num_rows",
       write("grid_count.ply", "ply\nformat ascii 1.0\nobj_info num_cols 2\nobj_info num_rows 3\n" +
                                   gridVertices +
                                   "element range_grid 0\nproperty list uchar int vertex_indices\n"
                                   "end_header\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n"),
       "range_grid has 0 cells, but obj_info gives a grid of 2 x 3 = 6"});
  c.push_back(
      {"range-grid PLY with num_cols but no num_rows",
       write("grid_half.ply", "ply\nformat ascii 1.0\nobj_info num_cols 2\n" + gridVertices +
                                  "end_header\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n"),
       "not both"});
}

/// PLY through the fast readers (binary, vertex-only ASCII).
void addFastPlyCases(std::vector<Case>& c) {
  const std::string binaryXyz =
      "element vertex 4\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  c.push_back({"truncated big-endian binary PLY",
               write("truncated_be.ply", "ply\nformat binary_big_endian 1.0\n" + binaryXyz +
                                             pbpr::test::floatBytes({0, 0, 0, 1, 0, 0, 0, 1})),
               "truncated"});
  // Values of 1e15 to 1e37 among normal ones (byte-swapped floats) would
  // trip a FLANN assertion (SIGABRT), and one far point would make the
  // default camera non-finite: refused, naming the file.
  std::string swapped;  // little-endian floats under a big-endian header
  for (int i = 0; i < 40; ++i)
    swapped += pbpr::test::floatBytes(
        {0.01f * static_cast<float>(i), 0.5f, 0.25f + 0.001f * static_cast<float>(i)});
  c.push_back({"binary PLY whose header says big-endian over little-endian data",
               write("swapped_endian.ply",
                     "ply\nformat binary_big_endian 1.0\nelement vertex 40\nproperty float x\n"
                     "property float y\nproperty float z\nend_header\n" +
                         swapped),
               "32-bit positions"});
  std::string farPoint;
  for (int i = 0; i < 199; ++i)
    farPoint += std::to_string(i % 7 / 7.0) + " " + std::to_string(i % 11 / 11.0) + " " +
                std::to_string(i % 13 / 13.0) + "\n";
  farPoint += "0.5 3.4e38 0.5\n";
  c.push_back({"text cloud with one point at 3.4e38", write("far_point.xyz", farPoint),
               "32-bit positions"});
  c.push_back({"ASCII PLY with huge values among normal ones",
               write("huge_values.ply", kPlyAsciiHeader3 + "0 0 0\n1e15 2e30 1e37\n1 1 1\n"),
               "32-bit positions"});
  c.push_back({"binary PLY whose vertex count no file could hold",
               write("huge_count.ply",
                     "ply\nformat binary_little_endian 1.0\nelement vertex 999999999999\n"
                     "property float x\nproperty float y\nproperty float z\nend_header\n" +
                         std::string(1024, '\0')),
               "truncated"});
  c.push_back({"binary PLY with a property type nobody knows",
               write("int128.ply",
                     "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float "
                     "x\nproperty float y\nproperty float z\nproperty int128 w\nend_header\n" +
                         pbpr::test::floatBytes({0, 0, 0, 0, 0, 0, 0})),
               "int128"});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  c.push_back({"binary PLY with NaN coordinates only",
               write("nan_binary.ply",
                     "ply\nformat binary_little_endian 1.0\n" + binaryXyz +
                         pbpr::test::floatBytes({nan, 0, 0, 0, nan, 0, 0, 0, nan, nan, nan, nan})),
               "NaN"});
  c.push_back({"ASCII vertex PLY with a word among the numbers",
               write("garbage.ply", kPlyAsciiHeader3 + "0 0 0\n0 garbage 1\n1 1 1\n"),
               "garbage.ply:9"});
  c.push_back({"ASCII vertex PLY with a short line",
               write("short_line.ply", kPlyAsciiHeader3 + "0 0 0\n1 1\n1 1 1\n"),
               "short_line.ply:9"});
  c.push_back({"ASCII vertex PLY with a line of too many values",
               write("long_line.ply", kPlyAsciiHeader3 + "0 0 0\n1 1 1\n1 1 1 1\n"),
               "long_line.ply:10"});
}

// A PCD header of 4 float points, up to its DATA line.
const std::string kPcdHeader4 =
    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH "
    "4\nHEIGHT 1\n"
    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\n";

/// PCD files.
void addPcdCases(std::vector<Case>& c) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  c.push_back({"truncated binary PCD",
               write("truncated.pcd",
                     kPcdHeader4 + "DATA binary\n" + pbpr::test::floatBytes({0, 0, 0, 1, 1})),
               "truncated"});
  c.push_back(
      {"truncated binary_compressed PCD",
       write("truncated_compressed.pcd", kPcdHeader4 + "DATA binary_compressed\n" +
                                             std::string("\x40\0\0\0\x30\0\0\0", 8) + "abc"),
       "truncated"});
  c.push_back({"PCD whose WIDTH x HEIGHT disagrees with POINTS",
               write("lying_count.pcd",
                     "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH "
                     "10\nHEIGHT 1\nPOINTS 1000\n"
                     "DATA ascii\n0 0 0\n"),
               "POINTS"});
  c.push_back({"PCD with a wrong TYPE",
               write("wrong_type.pcd",
                     "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F Q F\nCOUNT 1 1 1\nWIDTH "
                     "1\nHEIGHT 1\nPOINTS 1\n"
                     "DATA ascii\n0 0 0\n"),
               "TYPE"});
  c.push_back({"PCD with fewer ascii points than promised",
               write("short_ascii.pcd", kPcdHeader4 + "DATA ascii\n0 0 0\n1 1 1\n"), ""});
  c.push_back(
      {"PCD with NaN coordinates only",
       write("nan.pcd", kPcdHeader4 + "DATA ascii\nnan nan nan\nnan nan nan\nnan 0 0\n0 nan 0\n"),
       ""});
  c.push_back({"PCD with no points",
               write("empty.pcd",
                     "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH "
                     "0\nHEIGHT 1\nPOINTS 0\n"
                     "DATA ascii\n"),
               ""});
  c.push_back({"0-byte PCD", write("zero.pcd", ""), "empty"});
  c.push_back({"binary PCD whose POINTS no file could hold",
               write("huge_count.pcd",
                     "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH "
                     "100000000000\nHEIGHT 1\nPOINTS 100000000000\nDATA binary\n" +
                         std::string(1024, '\0')),
               "truncated"});
  c.push_back({"ascii PCD whose POINTS no file could hold",
               write("huge_count_ascii.pcd",
                     "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH "
                     "1000000000\nHEIGHT 1\nPOINTS 1000000000\nDATA ascii\n0 0 0\n1 1 1\n"),
               "truncated"});
  c.push_back({"truncated organized binary PCD",
               write("truncated_organized.pcd",
                     "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH "
                     "2\nHEIGHT 2\nPOINTS 4\nDATA binary\n" +
                         pbpr::test::floatBytes({0, 0, 0, 1, 1, 1, 2})),
               "truncated"});
  c.push_back({"binary PCD with NaN coordinates only",
               write("nan_binary.pcd",
                     "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH "
                     "2\nHEIGHT 1\nPOINTS 2\nDATA binary\n" +
                         pbpr::test::floatBytes({nan, 0, 0, 0, 0, nan})),
               "NaN"});
}

/// Text (XYZ) and .conf files.
void addTextAndConfCases(std::vector<Case>& c) {
  c.push_back({"text with a word among the numbers", write("word.xyz", "0 0 0\n1 one 1\n"), ":2"});
  c.push_back({"text with a short line", write("short.xyz", "0 0 0\n1 1\n"), ":2"});
  c.push_back({"text with Inf coordinates only", write("inf.xyz", "inf 0 0\n0 -inf 0\n"), ""});
  c.push_back({"text with comments only", write("comments.xyz", "# nothing\n# here\n"), ""});
  c.push_back({"text whose points are all identical", write("identical.xyz", "1 1 1\n1 1 1\n"),
               "same position"});
  // .conf
  write("one.ply", kPlyAsciiHeader3 + "0 0 0\n1 0 0\n0 1 0\n");
  c.push_back({".conf naming a missing file",
               write("missing.conf", "camera 0 0 0 0 0 0 1\nbmesh nothere.ply 0 0 0 0 0 0 1\n"),
               "missing.conf:2"});
  c.push_back(
      {"malformed .conf line",
       write("malformed.conf", "bmesh one.ply 0 0 0 0 0 0 1\nbmesh one.ply 0 zero 0 0 0 0 1\n"),
       "malformed.conf:2"});
  c.push_back({".conf with an unknown entry",
               write("unknown.conf", "camera 0 0 0 0 0 0 1\nscan one.ply\n"), "unknown.conf:2"});
  c.push_back({".conf with no scans", write("noscans.conf", "camera 0 0 0 0 0 0 1\n"), ""});
  c.push_back({".conf whose scan is broken",
               write("brokenscan.conf", "bmesh truncated_ascii.ply 0 0 0 0 0 0 1\n"),
               "brokenscan.conf:1"});
}

/// LAS files.
void addLasCases(std::vector<Case>& c) {
  std::vector<pbpr::test::LasPoint> lasPoints(20);
  for (std::size_t i = 0; i < lasPoints.size(); ++i) lasPoints[i].xyz = {double(i), 0.5 * i, 1.0};
  const std::string las = pbpr::test::lasBytes(pbpr::test::LasSpec{}, lasPoints);
  namespace at = pbpr::test::las_offsets;
  const auto patched = [&](std::size_t offset, auto value) {
    std::string b = las;
    std::memcpy(&b[offset], &value, sizeof value);
    return b;
  };
  c.push_back({"LAS with a truncated header", write("cut_header.las", las.substr(0, 150)),
               "truncated header"});
  c.push_back({"LAS with truncated records",
               write("cut_records.las", las.substr(0, las.size() - 7)), "truncated"});
  c.push_back({"LAS whose point count is larger than the file",
               write("lying_count.las", patched(at::kLegacyCount, std::uint32_t(4000000000u))),
               "promises 4000000000 points"});
  pbpr::test::LasSpec v14;
  v14.versionMinor = 4;
  v14.pointFormat = 6;
  std::string las14 = pbpr::test::lasBytes(v14, lasPoints);
  const std::uint64_t count64 = 1ull << 40;
  std::memcpy(&las14[at::kCount64], &count64, sizeof count64);
  c.push_back({"LAS 1.4 whose 64-bit point count is larger than the file",
               write("lying_count64.las", las14), "promises 1099511627776 points"});
  c.push_back({"LAS whose record length is too short for its format",
               write("short_record.las", patched(at::kRecordLength, std::uint16_t(28))),
               "shorter than point format 3 needs (34 bytes)"});
  c.push_back(
      {"LAS with a scale of 0", write("scale0.las", patched(at::kScale + 8, 0.0)), "y scale"});
  c.push_back({"LAS with an undefined point format",
               write("format11.las", patched(at::kPointFormat, std::uint8_t(11))), "format 11"});
  pbpr::test::LasSpec laz;
  laz.formatByteFlags = 0x80;
  c.push_back({"LAZ without its laszip VLR",
               write("compressed.laz", pbpr::test::lasBytes(laz, lasPoints)), "laszip VLR"});
  c.push_back({"LAZ bytes without a laszip VLR named .las",
               write("compressed_named.las", pbpr::test::lasBytes(laz, lasPoints)), "laszip VLR"});
}

/// PTX files.
void addPtxCases(std::vector<Case>& c) {
  const std::string ptxHeader =
      "2\n2\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";
  c.push_back({"PTX with fewer point lines than its counts",
               write("few_lines.ptx", ptxHeader + "1 1 1 0.5\n1 2 1 0.5\n1 1 2 0.5\n"),
               "truncated"});
  c.push_back({"PTX with more point lines than its counts",
               write("many_lines.ptx",
                     ptxHeader + "1 1 1 0.5\n1 2 1 0.5\n1 1 2 0.5\n2 2 2 0.5\n3 3 3 0.5\n"),
               "many_lines.ptx:15"});
  c.push_back({"PTX with a short point line",
               write("short_line.ptx", ptxHeader + "1 1 1 0.5\n1 2 1\n1 1 2 0.5\n2 2 2 0.5\n"),
               "short_line.ptx:12"});
  c.push_back({"PTX with a malformed matrix",
               write("bad_matrix.ptx",
                     "2\n2\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0\n0 0 1 0\n0 0 0 1\n"),
               "bad_matrix.ptx:8"});
  c.push_back(
      {"PTX whose matrix is not a rotation",
       write("scaled_matrix.ptx",
             "1\n1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n1 1 1 1\n"),
       "malformed registration matrix"});
  c.push_back({"PTX of missing returns only",
               write("all_missing.ptx", ptxHeader + "0 0 0 0.5\n0 0 0 0.5\n0 0 0 0.5\n0 0 0 0.5\n"),
               "no points"});
}

/// Files that are not files, random bytes, unknown types.
void addOtherCases(std::vector<Case>& c) {
  fs::create_directories(dir() / "folder.ply");
  c.push_back({"a folder instead of a file", (dir() / "folder.ply").string(), "folder"});
  c.push_back({"an unknown file type", write("points.dat", "not really\n"), ".dat"});
  for (const char* ext : {".ply", ".pcd", ".xyz", ".obj", ".las", ".ptx"}) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
      c.push_back({std::string("random bytes as ") + ext,
                   write("random" + std::to_string(seed) + ext, randomBytes(4096 * seed, seed)),
                   ""});
    }
  }
  c.push_back(
      {"random bytes after a PCD header",
       write("random_body.pcd", kPcdHeader4 + "DATA binary_compressed\n" + randomBytes(200, 9)),
       ""});
}

std::vector<Case> catalogue() {
  std::vector<Case> c;
  addPlyCases(c);
  addFastPlyCases(c);
  addPcdCases(c);
  addTextAndConfCases(c);
  addLasCases(c);
  addPtxCases(c);
  addOtherCases(c);
  return c;
}

}  // namespace

TEST(BadInput, EveryFileOfTheCatalogueFailsCleanly) {
  pbpr::test::expectEachRefusedByInfo(PBPR_BATCH_EXE, catalogue());
}

TEST(BadInput, RenderFailsCleanlyTooAndWritesNothing) {
  const std::string out = (dir() / "never.png").string();
  for (const Case& c : catalogue()) {
    if (c.what.find("random bytes as") != std::string::npos &&
        c.path.find("random1") == std::string::npos)
      continue;
    SCOPED_TRACE(c.what);
    expectCleanFailure(c, runProcess({PBPR_BATCH_EXE, "render", c.path, "-o", out}, {}, 60.0));
    EXPECT_FALSE(fs::exists(out)) << "a failed render left " << out;
  }
}

TEST(BadInput, ACloudTooBigForMemoryFailsBeforeAllocating) {
  // A sparse PLY whose header promises 4x the points memory holds: exit 1
  // with the sizes, never an out-of-memory kill.
  const pbpr::test::SparseCloud big =
      pbpr::test::writeCloudBeyondMemory("bad_input", "too_big.ply");
  if (big.path.empty()) GTEST_SKIP() << big.whyNot;
  const Case c{"a cloud too big for memory", big.path, std::to_string(big.points) + " points need"};
  expectCleanFailure(c, runProcess({PBPR_BATCH_EXE, "info", big.path}, {}, 60.0));
  const ProcessResult r = runProcess(
      {PBPR_BATCH_EXE, "render", big.path, "-o", (dir() / "never.png").string()}, {}, 60.0);
  expectCleanFailure(c, r);
  EXPECT_NE(r.err.find("available"), std::string::npos) << r.err;
  fs::remove(big.path);  // a file of twice the machine's memory, if only in name
}

TEST(BadInput, UnreadableFile) {
  const std::string path = write("unreadable.xyz", "0 0 0\n1 0 0\n0 1 0\n");
  fs::permissions(path, fs::perms::none);
  // Root reads anything: drop to 'nobody' in the child to see the refusal.
  const int uid = ::geteuid() == 0 ? 65534 : -1;
  const ProcessResult r = runProcess({PBPR_BATCH_EXE, "info", path}, {}, 60.0, uid);
  if (r.exitCode == 126 || r.exitCode == 127)
    GTEST_SKIP() << "cannot run pbpr-batch as an unprivileged user here";
  expectCleanFailure({"unreadable file", path, ""}, r);
  EXPECT_NE(r.err.find("ermission"), std::string::npos) << r.err;
}
