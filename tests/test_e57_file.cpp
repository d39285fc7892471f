// The E57 file layer (io/formats/e57/e57_file.h): the shared files of
// PBPR_DATA_DIR/e57 against their own XML (record counts, cartesianBounds,
// colorLimits), the damaged ones refused naming what is wrong, and damaged
// copies of bunnyDouble.e57 made here by byte surgery on its logical bytes
// (every page's CRC rewritten after, so that the damage is the one meant),
// each refused naming the file, the scan, the page or packet, the problem.
#include <gtest/gtest.h>
#include <pbpr/error.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "io/formats/e57/e57_file.h"
#include "io/formats/e57/e57_pages.h"

using namespace pbpr;
using namespace pbpr::io::e57;
namespace fs = std::filesystem;

namespace {

std::string sharedE57(const std::string& name) {
  const fs::path path = fs::path(PBPR_TEST_DATA_DIR) / "e57" / name;
  return fs::exists(path) ? path.string() : std::string();
}

#define REQUIRE_SHARED(var, name)          \
  const std::string var = sharedE57(name); \
  if (var.empty())                         \
  GTEST_SKIP() << "e57/" << name << " not found (PBPR_DATA_DIR=" PBPR_TEST_DATA_DIR << ")"

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string writeDamaged(const std::string& name, const std::string& bytes) {
  const fs::path dir = fs::path(PBPR_TEST_BINARY_DIR) / "e57_damaged";
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path.string();
}

// A file's logical bytes (1020 a page), edited, then paged again with
// fresh CRCs.
struct LogicalBytes {
  std::string bytes;

  explicit LogicalBytes(const std::string& physical) {
    for (std::size_t page = 0; page * kPageBytes < physical.size(); ++page)
      bytes += physical.substr(page * kPageBytes, kPagePayload);
  }
  std::uint64_t u64(std::size_t at) const {
    std::uint64_t v;
    std::memcpy(&v, bytes.data() + at, 8);
    return v;
  }
  std::size_t u16(std::size_t at) const {
    return static_cast<unsigned char>(bytes[at]) | (static_cast<unsigned char>(bytes[at + 1]) << 8);
  }
  void setU16(std::size_t at, std::size_t v) {
    bytes[at] = static_cast<char>(v & 0xFF);
    bytes[at + 1] = static_cast<char>(v >> 8);
  }
  void setU64(std::size_t at, std::uint64_t v) { std::memcpy(&bytes[at], &v, 8); }
  std::size_t xmlOffset() const {
    const std::uint64_t physical = u64(24);
    return static_cast<std::size_t>(physical / kPageBytes * kPagePayload + physical % kPageBytes);
  }
  std::string xml() const { return bytes.substr(xmlOffset(), static_cast<std::size_t>(u64(32))); }
  // Replaces the XML section (room permitting) and its length in the header.
  void setXml(const std::string& text) {
    EXPECT_LE(xmlOffset() + text.size(), bytes.size());
    bytes.replace(xmlOffset(), text.size(), text);
    setU64(32, text.size());
  }
  void replaceInXml(const std::string& from, const std::string& to) {
    std::string text = xml();
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    setXml(text.replace(at, from.size(), to));
  }
  std::string paged() const {
    std::string out;
    for (std::size_t at = 0; at < bytes.size(); at += kPagePayload) {
      const std::string payload = bytes.substr(at, kPagePayload);
      const std::uint32_t crc = crc32c(payload.data(), payload.size());
      out += payload;
      for (int shift = 24; shift >= 0; shift -= 8) out += static_cast<char>((crc >> shift) & 0xFF);
    }
    return out;
  }
};

// Every record of a scan, field by field, the blocks checked to run on.
std::vector<std::vector<double>> decodeAll(const File& file, std::size_t scan) {
  std::vector<std::vector<double>> values(file.scans()[scan].prototype.size());
  std::uint64_t next = 0;
  file.readRecords(scan, [&](const RecordBlock& block) {
    EXPECT_EQ(block.first, next);
    EXPECT_GT(block.count, 0u);
    EXPECT_EQ(block.values.size(), values.size());
    for (std::size_t k = 0; k < values.size(); ++k)
      values[k].insert(values[k].end(), block.values[k], block.values[k] + block.count);
    next += block.count;
  });
  return values;
}

// The error `body` throws; fails the test when it throws none.
template <class Body>
std::string errorOf(Body&& body) {
  try {
    body();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no pbpr::Error thrown";
  return {};
}

std::string decodeError(const std::string& path) {
  return errorOf([&] {
    const File file(path);
    for (std::size_t s = 0; s < file.scans().size(); ++s) decodeAll(file, s);
  });
}

}  // namespace

TEST(E57Crc, MatchesTheCheckValueAndTheTable) {
  const char* check = "123456789";  // CRC-32C's published check value
  EXPECT_EQ(crc32c(check, 9), 0xE3069283u);
  EXPECT_EQ(crc32cByTable(check, 9), 0xE3069283u);
  std::mt19937 random(57);
  std::vector<std::uint8_t> bytes(2048);
  for (auto& b : bytes) b = static_cast<std::uint8_t>(random());
  for (std::size_t n : {0, 1, 7, 8, 9, 1007, 1008, 1009, 1020, 1021, 2047})
    EXPECT_EQ(crc32c(bytes.data() + 1, n), crc32cByTable(bytes.data() + 1, n)) << n << " bytes";
}

TEST(E57File, BunnyMatchesItsXml) {
  REQUIRE_SHARED(path, "bunnyDouble.e57");
  const File file(path);
  EXPECT_EQ(file.header().major, 1u);
  EXPECT_EQ(file.header().pageSize, 1024u);
  EXPECT_EQ(file.header().physicalLength, fs::file_size(path));
  EXPECT_EQ(file.guid(), "{19AA90ED-145E-4B3B-922C-80BC00648844}");
  EXPECT_EQ(file.formatName(), "ASTM E57 3D Imaging Data File");
  EXPECT_EQ(file.creationDateTime(), "9.8736938080498075e+008");
  ASSERT_EQ(file.scans().size(), 1u);
  const Scan& scan = file.scans()[0];
  EXPECT_EQ(scan.name, "bunny");
  EXPECT_EQ(scan.recordCount, 30571u);
  ASSERT_EQ(scan.prototype.size(), 4u);
  EXPECT_EQ(scan.fieldIndex("cartesianZ"), 2);
  const Field* invalid = scan.field("cartesianInvalidState");
  ASSERT_NE(invalid, nullptr);
  EXPECT_EQ(invalid->type, FieldType::Integer);
  EXPECT_EQ(invalid->bits(), 1);
  EXPECT_EQ(scan.field("cartesianX")->bits(), 64);
  ASSERT_TRUE(scan.hasCartesianBounds);
  EXPECT_DOUBLE_EQ(scan.boundsMin.x, -9.4688999999999995e-002);
  EXPECT_DOUBLE_EQ(scan.boundsMax.y, 1.8732099999999999e-001);

  const auto values = decodeAll(file, 0);
  ASSERT_EQ(values[0].size(), scan.recordCount);
  // The decoded points span exactly the bounds the XML states.
  for (int axis = 0; axis < 3; ++axis) {
    const auto [lo, hi] = std::minmax_element(values[axis].begin(), values[axis].end());
    EXPECT_DOUBLE_EQ(*lo, scan.boundsMin[axis]) << "axis " << axis;
    EXPECT_DOUBLE_EQ(*hi, scan.boundsMax[axis]) << "axis " << axis;
  }
  for (double state : values[3]) ASSERT_EQ(state, 0.0);
}

TEST(E57File, ColouredCubesMatchTheirColourLimits) {
  REQUIRE_SHARED(doublePath, "ColouredCubeDouble.e57");
  REQUIRE_SHARED(floatPath, "ColouredCubeFloat.e57");
  const File doubles(doublePath);
  const File floats(floatPath);
  ASSERT_EQ(doubles.scans().size(), 1u);
  ASSERT_EQ(floats.scans().size(), 1u);
  EXPECT_FALSE(floats.scans()[0].field("cartesianX")->doublePrecision);
  const auto d = decodeAll(doubles, 0);
  const auto f = decodeAll(floats, 0);
  for (const auto* values : {&d, &f}) {
    ASSERT_EQ(values->size(), 6u);
    ASSERT_EQ((*values)[0].size(), 7680u);
  }
  const Scan& scan = doubles.scans()[0];
  const Limits* limits[3] = {&scan.colorRedLimits, &scan.colorGreenLimits, &scan.colorBlueLimits};
  for (int c = 0; c < 3; ++c) {
    ASSERT_TRUE(limits[c]->present);
    EXPECT_EQ(limits[c]->minimum, 0.0);
    EXPECT_EQ(limits[c]->maximum, 255.0);
    const auto [lo, hi] = std::minmax_element(d[3 + c].begin(), d[3 + c].end());
    EXPECT_EQ(*lo, limits[c]->minimum) << "channel " << c;
    EXPECT_EQ(*hi, limits[c]->maximum) << "channel " << c;
    EXPECT_EQ(d[3 + c], f[3 + c]) << "channel " << c;
  }
  // The same cube: the float file's coordinates are the double file's, rounded.
  for (int axis = 0; axis < 3; ++axis)
    for (std::size_t i = 0; i < 7680; ++i) {
      ASSERT_EQ(f[axis][i], static_cast<double>(static_cast<float>(d[axis][i])))
          << "axis " << axis << " record " << i;
      ASSERT_LE(std::abs(d[axis][i]), 0.5);
    }
}

TEST(E57File, ZeroPointsAndEmptyAreValid) {
  REQUIRE_SHARED(zero, "ZeroPoints.e57");
  REQUIRE_SHARED(empty, "empty.e57");
  const File zeroFile(zero);
  ASSERT_EQ(zeroFile.scans().size(), 1u);
  EXPECT_EQ(zeroFile.scans()[0].recordCount, 0u);
  int blocks = 0;
  zeroFile.readRecords(0, [&](const RecordBlock&) { ++blocks; });
  EXPECT_EQ(blocks, 0);
  const File emptyFile(empty);
  EXPECT_TRUE(emptyFile.scans().empty());
  EXPECT_EQ(emptyFile.guid(), "Empty File GUID");
}

TEST(E57File, InvalidCompressedVectorHeaderIsRefused) {
  REQUIRE_SHARED(path, "InvalidCVHeader.e57");
  const std::string message = decodeError(path);
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("scan 0"), std::string::npos) << message;
  EXPECT_NE(message.find("section id 182"), std::string::npos) << message;
}

TEST(E57File, BadCrcIsRefusedNamingThePage) {
  REQUIRE_SHARED(path, "bad-crc.e57");
  const std::string message = errorOf([&] { const File file(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("page 0 "), std::string::npos) << message;
  EXPECT_NE(message.find("CRC-32C"), std::string::npos) << message;
}

TEST(E57File, NoSuchScanIsAnError) {
  REQUIRE_SHARED(path, "bunnyDouble.e57");
  const File file(path);
  EXPECT_NE(errorOf([&] { file.readRecords(1, [](const RecordBlock&) {}); }).find("no scan 1"),
            std::string::npos);
}

// Damaged copies of the bunny: what each must be refused for.
class E57Damaged : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string path = sharedE57("bunnyDouble.e57");
    if (path.empty()) GTEST_SKIP() << "e57/bunnyDouble.e57 not found";
    bunny = readAll(path);
  }
  // The damaged file's error, which must name its path and `expected`.
  void expectRefused(const std::string& name, const std::string& bytes,
                     const std::vector<std::string>& expected) {
    const std::string path = writeDamaged(name, bytes);
    const std::string message = decodeError(path);
    EXPECT_NE(message.find(path), std::string::npos) << message;
    for (const std::string& e : expected) EXPECT_NE(message.find(e), std::string::npos) << message;
  }
  static constexpr std::size_t kFirstPacket =
      80;  // logical offset of the bunny's first data packet
  std::string bunny;
};

TEST_F(E57Damaged, AFlippedByteFailsItsPagesCrc) {
  std::string bytes = bunny;
  bytes[100 * 1024 + 17] ^= 0x40;
  expectRefused("flipped.e57", bytes, {"page 100 ", "fails its CRC-32C check"});
}

TEST_F(E57Damaged, TruncatedFile) {
  expectRefused("truncated.e57", bunny.substr(0, bunny.size() - 1024), {"truncated"});
}

TEST_F(E57Damaged, XmlThatDoesNotParse) {
  LogicalBytes l(bunny);
  l.replaceInXml("</points>", "</pointz>");
  expectRefused("xml.e57", l.paged(), {"the XML section does not parse", "at byte"});
}

TEST_F(E57Damaged, PrototypeFieldOfAnUnknownType) {
  LogicalBytes l(bunny);
  l.replaceInXml("<cartesianInvalidState type=\"Integer\"",
                 "<cartesianInvalidState type=\"String\"");
  expectRefused("string_field.e57", l.paged(),
                {"scan 0 (\"bunny\")", "'cartesianInvalidState'", "type 'String'"});
}

TEST_F(E57Damaged, RecordCountTheSectionCannotHold) {
  LogicalBytes l(bunny);
  l.replaceInXml("recordCount=\"30571\"", "recordCount=\"99999\"");
  expectRefused("count_too_big.e57", l.paged(), {"scan 0", "claims 99999 records"});
}

TEST_F(E57Damaged, RecordCountLongerThanTheStreams) {
  LogicalBytes l(bunny);
  l.replaceInXml("recordCount=\"30571\"", "recordCount=\"30580\"");
  expectRefused("count_short.e57", l.paged(),
                {"30571 of its 30580 records", "shorter than the record count needs"});
}

TEST_F(E57Damaged, SectionOffsetOnACrc) {
  LogicalBytes l(bunny);
  l.replaceInXml("fileOffset=\"48\"", "fileOffset=\"1022\"");
  expectRefused("offset_on_crc.e57", l.paged(), {"inside page 0's CRC"});
}

TEST_F(E57Damaged, SectionLongerThanTheFile) {
  LogicalBytes l(bunny);
  l.setU64(48 + 8, 1u << 30);
  expectRefused("section_length.e57", l.paged(), {"claims 1073741824 logical bytes"});
}

TEST_F(E57Damaged, DataOffsetOutsideTheSection) {
  LogicalBytes l(bunny);
  l.setU64(48 + 16, 740736);  // the XML's page
  expectRefused("data_offset.e57", l.paged(), {"its first data packet", "outside the section"});
}

TEST_F(E57Damaged, PacketOfAnUnknownType) {
  LogicalBytes l(bunny);
  l.bytes[kFirstPacket + 3 * 49472] = 7;
  expectRefused("packet_type.e57", l.paged(), {"packet 3 ", "has type 7"});
}

TEST_F(E57Damaged, PacketPastTheSectionsEnd) {
  LogicalBytes l(bunny);
  const std::size_t last = kFirstPacket + 14 * 49472;
  ASSERT_EQ(l.u16(last + 2) + 1, 45156u);
  l.setU16(last + 2, 0xFFFF);
  expectRefused("packet_past_end.e57", l.paged(), {"packet 14 ", "runs past its section's end"});
}

TEST_F(E57Damaged, PacketWithTooFewByteStreams) {
  LogicalBytes l(bunny);
  l.setU16(kFirstPacket + 4, 3);
  expectRefused("stream_count.e57", l.paged(),
                {"data packet 0 ", "has 3 byte streams; the prototype has 4 fields"});
}

TEST_F(E57Damaged, ByteStreamsOverrunTheirPacket) {
  LogicalBytes l(bunny);
  l.setU16(kFirstPacket + 6, 0xF000);
  expectRefused("stream_overrun.e57", l.paged(), {"data packet 0's header and byte streams"});
}

TEST(E57File, ReadLogicalSkipsTheCrcs) {
  REQUIRE_SHARED(path, "bunnyDouble.e57");
  const File file(path);
  // The XML section starts at byte 740736 and crosses into the next page.
  std::string xml(static_cast<std::size_t>(file.header().xmlLogicalLength), '\0');
  file.readLogical(file.header().xmlPhysicalOffset, xml.data(), xml.size());
  EXPECT_EQ(xml.rfind("<?xml", 0), 0u);
  EXPECT_NE(xml.find("recordCount=\"30571\""), std::string::npos);
  EXPECT_NE(xml.find("</e57Root>"), std::string::npos);
  EXPECT_NE(errorOf([&] { file.readLogical(1020, xml.data(), 4); }).find("inside page 0's CRC"),
            std::string::npos);
  EXPECT_NE(
      errorOf([&] { file.readLogical(743000, xml.data(), 4096); }).find("past the file's end"),
      std::string::npos);
}

TEST(E57File, ScansDecodeOnSeveralThreadsAtOnce) {
  REQUIRE_SHARED(path, "bunnyDouble.e57");
  const File file(path);
  const auto expected = decodeAll(file, 0);
  std::vector<std::vector<std::vector<double>>> decoded(4);
  std::vector<std::thread> threads;
  for (auto& d : decoded) threads.emplace_back([&] { d = decodeAll(file, 0); });
  for (auto& t : threads) t.join();
  for (const auto& d : decoded) EXPECT_EQ(d, expected);
}
