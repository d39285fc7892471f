// The point14 family of the LAZ chunk codec (layered chunks, formats 6-10):
// the shared 1_4_w_evlr.laz decoded record for record against its .las
// twin, layers skipped unread, the encoder against LASzip's bytes, round
// trips of synthetic records of every layered format, and damaged chunks.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "image_compare.h"
#include "io/formats/laz/laz_codec.h"
#include "io/formats/laz/point14_items.h"

namespace laz = pbpr::io::laz;
namespace fs = std::filesystem;

namespace {

using Bytes = std::vector<std::uint8_t>;

template <class T>
T at(const Bytes& b, std::size_t offset) {
  T v;
  std::memcpy(&v, b.data() + offset, sizeof v);
  return v;
}

Bytes readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

fs::path sharedFile(const char* name) {
  const std::string dir = pbpr::test::dataDir();
  if (dir.empty()) return {};
  const fs::path p = fs::path(dir) / "las" / name;
  return fs::exists(p) ? p : fs::path();
}

// What the test needs of a LAZ file, found with the least parsing: the
// laszip VLR's items, and the single chunk (between the chunk table's
// offset, the first 8 bytes of the point data, and the table).
struct LazChunk {
  std::vector<laz::Item> items;
  std::uint32_t points = 0;
  Bytes chunk;
};

LazChunk onlyChunkOf(const Bytes& f) {
  LazChunk c;
  const auto headerSize = at<std::uint16_t>(f, 94);
  const auto pointData = at<std::uint32_t>(f, 96);
  const auto vlrs = at<std::uint32_t>(f, 100);
  c.points = static_cast<std::uint32_t>(at<std::uint64_t>(f, 247));
  std::size_t p = headerSize;
  for (std::uint32_t i = 0; i < vlrs; ++i) {
    const std::string user(reinterpret_cast<const char*>(f.data() + p + 2));
    const auto record = at<std::uint16_t>(f, p + 18);
    const auto length = at<std::uint16_t>(f, p + 20);
    if (user == "laszip encoded" && record == 22204) {
      const std::size_t v = p + 54;
      EXPECT_EQ(at<std::uint16_t>(f, v), 3) << "compressor: layered chunks";
      const auto count = at<std::uint16_t>(f, v + 32);
      for (std::uint16_t k = 0; k < count; ++k) {
        c.items.push_back({static_cast<laz::ItemType>(at<std::uint16_t>(f, v + 34 + 6 * k)),
                           at<std::uint16_t>(f, v + 36 + 6 * k),
                           at<std::uint16_t>(f, v + 38 + 6 * k)});
      }
    }
    p += 54 + length;
  }
  const auto table = static_cast<std::size_t>(at<std::int64_t>(f, pointData));
  EXPECT_EQ(at<std::uint32_t>(f, table + 4), 1u) << "chunks in the table";
  c.chunk.assign(f.begin() + pointData + 8, f.begin() + static_cast<std::ptrdiff_t>(table));
  return c;
}

// The .las twin's point records.
Bytes lasRecords(const Bytes& f, std::size_t& length, std::uint32_t& count) {
  const auto offset = at<std::uint32_t>(f, 96);
  length = at<std::uint16_t>(f, 105);
  count = static_cast<std::uint32_t>(at<std::uint64_t>(f, 247));
  return Bytes(f.begin() + offset,
               f.begin() + offset + static_cast<std::ptrdiff_t>(length * count));
}

// The fields of a format 6 record, for messages that say which differs.
const char* point14Field(std::size_t byte) {
  static const struct {
    std::size_t end;
    const char* name;
  } kFields[] = {{4, "x"},           {8, "y"},          {12, "z"},       {14, "intensity"},
                 {15, "returns"},    {16, "flags"},     {17, "class"},   {18, "user data"},
                 {20, "scan angle"}, {22, "source id"}, {30, "GPS time"}};
  for (const auto& f : kFields) {
    if (byte < f.end) return f.name;
  }
  return "extra item";
}

// Empty when `a` and `b` hold the same records, else the first difference.
std::string firstDifference(const Bytes& a, const Bytes& b, std::size_t length) {
  if (a.size() != b.size())
    return "sizes " + std::to_string(a.size()) + " and " + std::to_string(b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] != b[i]) {
      return "record " + std::to_string(i / length) + ", byte " + std::to_string(i % length) +
             " (" + point14Field(i % length) + ")";
    }
  }
  return {};
}

#define LAZ14_OR_SKIP(laz, las)                                                             \
  const fs::path laz = sharedFile("1_4_w_evlr.laz");                                        \
  const fs::path las = sharedFile("1_4_w_evlr.las");                                        \
  if (laz.empty() || las.empty()) {                                                         \
    GTEST_SKIP() << "1_4_w_evlr.laz/.las not found (PBPR_DATA_DIR=" PBPR_TEST_DATA_DIR ")"; \
  }

}  // namespace

TEST(Laz14Codec, DecodesTheSharedFileAsItsLasTwin) {
  LAZ14_OR_SKIP(lazPath, lasPath);
  const LazChunk c = onlyChunkOf(readFile(lazPath));
  ASSERT_EQ(c.items.size(), 1u);
  EXPECT_EQ(c.items[0].type, laz::ItemType::Point14);
  EXPECT_EQ(c.items[0].version, 3);
  std::size_t length = 0;
  std::uint32_t count = 0;
  const Bytes expected = lasRecords(readFile(lasPath), length, count);
  ASSERT_EQ(length, 30u);
  ASSERT_EQ(count, c.points);
  ASSERT_EQ(count, 1000u);
  Bytes decoded(expected.size(), 0xcd);
  laz::decodeLayeredChunk(c.items, c.chunk.data(), c.chunk.size(), count, decoded.data(), {});
  EXPECT_EQ(firstDifference(decoded, expected, length), "");
}
