// Damaged LAZ files, made from the shared .laz files by byte surgery: each
// must fail, through the library and through `pbpr-batch info` (exit 1,
// nothing on stdout), with an error naming the file, the chunk where one is
// at fault, and the problem. Never a crash, never points from garbage.
#include <gtest/gtest.h>
#include <pbpr/error.h>
#include <pbpr/io.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "image_compare.h"
#include "laz_bytes.h"
#include "run_process.h"

using namespace pbpr;
namespace fs = std::filesystem;

namespace {

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <typename T>
std::string patched(std::string bytes, std::size_t at, T value) {
  std::memcpy(&bytes[at], &value, sizeof value);
  return bytes;
}

template <typename T>
T get(const std::string& bytes, std::size_t at) {
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof v);
  return v;
}

struct Damage {
  std::string what;
  std::string file;  ///< its name in the scratch folder
  std::string bytes;
  std::vector<std::string> says;  ///< in the error, besides the file's path
  bool cli = false;               ///< also through `pbpr-batch info` (a process each: 0.7 s)
};

// The first chunk cut short by `cut` bytes, the chunk table saying so.
std::string truncatedChunk(const std::string& laz, std::size_t cut) {
  const test::LazPlaces p = test::lazPlaces(laz);
  std::vector<std::uint64_t> bytes, points;
  test::readChunkTable(laz, bytes, points);
  const std::size_t chunkEnd = p.pointData + 8 + bytes[0];
  std::string out = laz.substr(0, chunkEnd - cut) + laz.substr(chunkEnd);
  out = patched<std::int64_t>(out, p.pointData, static_cast<std::int64_t>(p.chunkTable - cut));
  if (get<std::uint32_t>(out, 243) != 0 && out[25] >= 4)
    out = patched<std::uint64_t>(out, 235, get<std::uint64_t>(out, 235) - cut);
  bytes[0] -= cut;
  return test::withChunkTable(out, bytes, points);
}

void addPoint10Cases(const std::string& laz, std::vector<Damage>& c) {
  const test::LazPlaces p = test::lazPlaces(laz);
  std::vector<std::uint64_t> bytes, points;
  test::readChunkTable(laz, bytes, points);
  c.push_back({"a chunk cut short (the table agreeing)",
               "truncated_chunk.laz",
               truncatedChunk(laz, 2000),
               {"chunk 1 of 1"},
               true});
  c.push_back({"the file cut in the middle of its chunk",
               "cut_file.laz",
               laz.substr(0, laz.size() / 2),
               {"chunk table's offset", "past the end"}});
  c.push_back({"the chunk table's offset past the end",
               "table_past_end.laz",
               patched<std::int64_t>(laz, p.pointData, static_cast<std::int64_t>(laz.size()) + 999),
               {"chunk table's offset", "past the end of the file"},
               true});
  c.push_back({"a chunk the table puts past the end",
               "chunk_past_end.laz",
               test::withChunkTable(laz, {laz.size() * 2}, {}),
               {"chunk 1 of 1", "runs past the chunk table's start"}});
  c.push_back({"a point count larger than the chunk holds",
               "more_points.laz",
               patched<std::uint32_t>(laz, 107, get<std::uint32_t>(laz, 107) + 40),
               {"chunk 1 of 1"}});
  c.push_back({"an unknown item version",
               "item_version.laz",
               patched<std::uint16_t>(laz, p.laszipVlr + 34 + 4, 7),
               {"laszip VLR", "point10 v7"},
               true});
  c.push_back({"the laszip VLR counting an item it does not hold",
               "vlr_items.laz",
               patched<std::uint16_t>(laz, p.laszipVlr + 32, 4),
               {"laszip VLR", "4 items"},
               true});
  c.push_back({"an item size that is not the record's",
               "item_size.laz",
               patched<std::uint16_t>(laz, p.laszipVlr + 34 + 2 * 6 + 2, 8),
               {"laszip VLR"}});
  c.push_back({"items that are not the point format's",
               "item_format.laz",
               patched<std::uint8_t>(laz, 104, 0x81),
               {"not those of point format 1"}});
  c.push_back({"the layered compressor for point10 items",
               "compressor.laz",
               patched<std::uint16_t>(laz, p.laszipVlr, 3),
               {"compressor 3"}});
  c.push_back({"no laszip VLR",
               "no_vlr.laz",
               patched<char>(laz, p.laszipVlr - 54 + 2, 'X'),
               {"laszip VLR"}});
  c.push_back({"a chunk table of an unknown version",
               "table_version.laz",
               patched<std::uint32_t>(laz, p.chunkTable, 1),
               {"version 1"}});
  c.push_back({"a chunk table listing more chunks than the points make",
               "table_count.laz",
               patched<std::uint32_t>(laz, p.chunkTable + 4, 2),
               {"lists 2 chunks"}});
}

void addPoint14Cases(const std::string& laz, std::vector<Damage>& c) {
  const test::LazPlaces p = test::lazPlaces(laz);
  c.push_back({"a layered chunk cut short",
               "truncated_layers.laz",
               truncatedChunk(laz, 1500),
               {"chunk 1 of 1"}});
  // LAS 1.4: the 64-bit count (the legacy one is 0).
  c.push_back({"a point count the layered chunk disagrees with",
               "fewer_points.laz",
               patched<std::uint64_t>(laz, 247, get<std::uint64_t>(laz, 247) - 1),
               {"chunk 1 of 1"},
               true});
  c.push_back({"an unknown point14 version",
               "point14_version.laz",
               patched<std::uint16_t>(laz, p.laszipVlr + 34 + 4, 9),
               {"laszip VLR", "v9"}});
}

std::vector<Damage> damagedFiles() {
  std::vector<Damage> c;
  const std::string dir = test::dataDir();
  if (dir.empty() || !fs::exists(dir + "/las/simple.laz")) return c;
  addPoint10Cases(readAll(dir + "/las/simple.laz"), c);
  addPoint14Cases(readAll(dir + "/las/1_4_w_evlr.laz"), c);
  return c;
}

}  // namespace

TEST(LazDamaged, EachFailsNamingTheFileAndTheChunk) {
  const std::vector<Damage> cases = damagedFiles();
  if (cases.empty())
    GTEST_SKIP() << "shared LAZ files not found (PBPR_DATA_DIR=" PBPR_TEST_DATA_DIR ")";
  for (const Damage& d : cases) {
    SCOPED_TRACE(d.what);
    const std::string path = test::writeScratchFile("laz_damaged", d.file, d.bytes);
    std::string error = "(no error)";
    try {
      LoadOptions options;
      options.computeSamplingInterval = false;
      loadInputs({path}, options, nullptr);
    } catch (const Error& e) {
      error = e.what();
    }
    EXPECT_NE(error.find(path), std::string::npos) << error;
    for (const std::string& s : d.says) EXPECT_NE(error.find(s), std::string::npos) << error;
  }
}

// One of each kind of damage: the chunk's bytes, the chunk table, the
// laszip VLR, the points.
TEST(LazDamaged, EachKindIsExitOneFromTheCli) {
  const std::vector<Damage> cases = damagedFiles();
  if (cases.empty())
    GTEST_SKIP() << "shared LAZ files not found (PBPR_DATA_DIR=" PBPR_TEST_DATA_DIR ")";
  for (const Damage& d : cases) {
    if (!d.cli) continue;
    SCOPED_TRACE(d.what);
    const std::string path = test::writeScratchFile("laz_damaged_cli", d.file, d.bytes);
    const test::ProcessResult r = test::runProcess({PBPR_BATCH_EXE, "info", path}, {}, 60.0);
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
    for (const std::string& s : d.says) EXPECT_NE(r.err.find(s), std::string::npos) << r.err;
  }
}
