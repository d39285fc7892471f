// The E57 writer of the tests (tools/e57_writer) against the standard's
// rules and against the library's reader: every page sealed with its
// CRC-32C, an XML section that parses and describes each scan as the
// shared files of libE57Format do, packets within 64 KiB whose streams add
// up, damaged files that have exactly the one thing wrong they are made
// for; and the reader (io/formats/e57/e57_file.h) reading back exactly
// the values written, for every field kind, and refusing every damage.
#include <gtest/gtest.h>
#include <pbpr/error.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <pugixml.hpp>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "e57_damage.h"
#include "e57_writer.h"
#include "io/formats/e57/e57_file.h"

using namespace pbpr::test;
namespace e57 = pbpr::io::e57;
namespace fs = std::filesystem;

namespace {

std::string writeTestFile(const std::string& name, const std::string& bytes) {
  const fs::path dir = fs::path(PBPR_TEST_BINARY_DIR) / "e57_writer";
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path.string();
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const E57Spec& everyKind() {
  static const E57Spec spec = e57EveryKindSpec(3000);
  return spec;
}

const std::string& everyKindBytes() {
  static const std::string bytes = e57Bytes(everyKind());
  return bytes;
}

// The decoded values of a scan, field by field, checking that the blocks
// come in record order and cover the scan.
std::vector<std::vector<double>> decodeAll(const e57::File& file, std::size_t scan) {
  const e57::Scan& s = file.scans()[scan];
  std::vector<std::vector<double>> values(s.prototype.size());
  std::uint64_t next = 0;
  file.readRecords(scan, [&](const e57::RecordBlock& block) {
    EXPECT_EQ(block.first, next);
    next += block.count;
    for (std::size_t k = 0; k < values.size(); ++k) {
      values[k].insert(values[k].end(), block.values[k], block.values[k] + block.count);
    }
  });
  EXPECT_EQ(next, s.recordCount);
  return values;
}

e57::FieldType readerType(E57FieldKind kind) {
  switch (kind) {
    case E57FieldKind::FloatDouble:
    case E57FieldKind::FloatSingle: return e57::FieldType::Float;
    case E57FieldKind::Integer: return e57::FieldType::Integer;
    case E57FieldKind::ScaledInteger: return e57::FieldType::ScaledInteger;
  }
  return e57::FieldType::Float;
}

// Every field's every value read back equal to the value written.
void expectReadsBack(const E57Spec& spec, const std::string& path) {
  const e57::File file(path);
  ASSERT_EQ(file.scans().size(), spec.scans.size());
  for (std::size_t s = 0; s < spec.scans.size(); ++s) {
    const E57Scan& written = spec.scans[s];
    const e57::Scan& read = file.scans()[s];
    ASSERT_EQ(read.recordCount, written.recordCount()) << "scan " << s;
    ASSERT_EQ(read.prototype.size(), written.fields.size()) << "scan " << s;
    const auto values = decodeAll(file, s);
    for (std::size_t k = 0; k < written.fields.size(); ++k) {
      const E57Field& f = written.fields[k];
      const e57::Field& r = read.prototype[k];
      EXPECT_EQ(r.name, f.name);
      EXPECT_EQ(r.type, readerType(f.kind)) << f.name;
      EXPECT_EQ(r.bits(), f.bits()) << f.name;
      EXPECT_EQ(r.doublePrecision, f.kind != E57FieldKind::FloatSingle) << f.name;
      ASSERT_EQ(values[k].size(), f.recordCount()) << f.name;
      for (std::size_t i = 0; i < f.recordCount(); ++i) {
        ASSERT_EQ(values[k][i], f.value(i)) << "scan " << s << " " << f.name << " record " << i;
      }
    }
  }
}

std::string errorOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const pbpr::Error& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST(E57Writer, CrcMatchesTheCheckValueAndTheReaders) {
  EXPECT_EQ(e57Crc32c("123456789", 9), 0xE3069283u);  // CRC-32C's published check value
  std::mt19937 random(2807);
  std::vector<unsigned char> bytes(1020);
  for (auto& b : bytes) b = static_cast<unsigned char>(random());
  EXPECT_EQ(e57Crc32c(bytes.data(), bytes.size()), e57::crc32c(bytes.data(), bytes.size()));
}

TEST(E57Writer, EveryPageCarriesItsCrc) {
  const std::string& bytes = everyKindBytes();
  ASSERT_EQ(bytes.size() % 1024, 0u);
  EXPECT_TRUE(e57BadCrcPages(bytes).empty());
  const E57HeaderFacts h = e57Header(bytes);
  EXPECT_EQ(h.major, 1u);
  EXPECT_EQ(h.minor, 0u);
  EXPECT_EQ(h.pageSize, 1024u);
  EXPECT_EQ(h.physicalLength, bytes.size());
  // The XML is the last section: it ends in the last page.
  const std::uint64_t xmlEnd =
      h.xmlPhysicalOffset / 1024 * 1020 + h.xmlPhysicalOffset % 1024 + h.xmlLogicalLength;
  EXPECT_EQ((xmlEnd - 1) / 1020, bytes.size() / 1024 - 1);
}

TEST(E57Writer, XmlParsesAndDescribesEveryScan) {
  const std::string& bytes = everyKindBytes();
  pugi::xml_document doc;
  const std::string xml = e57Xml(bytes);
  ASSERT_TRUE(doc.load_buffer(xml.data(), xml.size())) << xml;
  const pugi::xml_node root = doc.child("e57Root");
  EXPECT_STREQ(root.attribute("xmlns").value(), "http://www.astm.org/COMMIT/E57/2010-e57-v1.0");
  const std::vector<std::uint64_t> offsets = e57SectionOffsets(bytes);
  std::size_t s = 0;
  for (const pugi::xml_node scan : root.child("data3D").children("vectorChild")) {
    ASSERT_LT(s, everyKind().scans.size());
    const E57Scan& spec = everyKind().scans[s];
    const pugi::xml_node points = scan.child("points");
    EXPECT_STREQ(points.attribute("type").value(), "CompressedVector");
    EXPECT_EQ(points.attribute("recordCount").as_ullong(), spec.recordCount());
    EXPECT_EQ(points.attribute("fileOffset").as_ullong(), offsets[s]);
    EXPECT_EQ(bytes[offsets[s]], 1) << "scan " << s << ": a compressed-vector section header";
    std::vector<std::string> names;
    for (const pugi::xml_node f : points.child("prototype").children()) names.push_back(f.name());
    ASSERT_EQ(names.size(), spec.fields.size());
    for (std::size_t k = 0; k < names.size(); ++k) EXPECT_EQ(names[k], spec.fields[k].name);
    EXPECT_EQ(bool(scan.child("pose")), spec.rotation || spec.translation) << "scan " << s;
    EXPECT_EQ(bool(scan.child("intensityLimits")), bool(spec.intensityLimits)) << "scan " << s;
    EXPECT_EQ(bool(scan.child("colorLimits")), bool(spec.colorLimits)) << "scan " << s;
    ++s;
  }
  EXPECT_EQ(s, everyKind().scans.size());
  // Scan 1's grid: 60 rows of 50 columns.
  const pugi::xml_node grid = *std::next(root.child("data3D").children("vectorChild").begin());
  EXPECT_EQ(grid.child("indexBounds").child("rowMaximum").text().as_llong(), 59);
  EXPECT_EQ(grid.child("indexBounds").child("columnMaximum").text().as_llong(), 49);
}

// The elements libE57Format writes (ColouredCubeFloat.e57's root, scan and
// prototype) are there in ours with the same types.
TEST(E57Writer, XmlHasTheStructureOfLibE57FormatsFiles) {
  const fs::path shared = fs::path(PBPR_TEST_DATA_DIR) / "e57" / "ColouredCubeFloat.e57";
  if (!fs::exists(shared)) GTEST_SKIP() << shared << " not found";
  pugi::xml_document theirs, ours;
  const std::string theirXml = e57Xml(readAll(shared.string()));
  const std::string ourXml = e57Xml(everyKindBytes());
  ASSERT_TRUE(theirs.load_buffer(theirXml.data(), theirXml.size()));
  ASSERT_TRUE(ours.load_buffer(ourXml.data(), ourXml.size()));
  const auto expectSameTypes = [](pugi::xml_node a, pugi::xml_node b, const char* where) {
    for (const pugi::xml_node child : a.children()) {
      if (child.name() == std::string("description") ||
          child.name() == std::string("colorLimits")) {
        continue;  // only in some of our scans
      }
      const pugi::xml_node mine = b.child(child.name());
      ASSERT_TRUE(mine) << where << ": no " << child.name();
      EXPECT_STREQ(mine.attribute("type").value(), child.attribute("type").value())
          << where << "/" << child.name();
    }
  };
  const pugi::xml_node theirRoot = theirs.child("e57Root"), ourRoot = ours.child("e57Root");
  expectSameTypes(theirRoot, ourRoot, "e57Root");
  const pugi::xml_node theirScan = theirRoot.child("data3D").child("vectorChild");
  const pugi::xml_node ourScan = ourRoot.child("data3D").child("vectorChild");
  expectSameTypes(theirScan, ourScan, "vectorChild");
  expectSameTypes(theirScan.child("points"), ourScan.child("points"), "points");
  for (const char* a : {"fileOffset", "recordCount"})
    EXPECT_TRUE(ourScan.child("points").attribute(a));
  expectSameTypes(theirScan.child("points").child("prototype"),
                  ourScan.child("points").child("prototype"), "prototype");
}

namespace {

// A shared file's scans as a spec: the same prototype (kinds, ranges,
// scales), records, limits and pose, as the library's reader decodes them.
E57Spec specOf(const e57::File& file) {
  E57Spec spec;
  for (std::size_t s = 0; s < file.scans().size(); ++s) {
    const e57::Scan& scan = file.scans()[s];
    E57Scan out;
    out.guid = scan.guid;
    out.name = scan.name;
    for (const e57::Field& f : scan.prototype) {
      E57Field field;
      field.name = f.name;
      field.kind = f.type == e57::FieldType::Float
                       ? (f.doublePrecision ? E57FieldKind::FloatDouble : E57FieldKind::FloatSingle)
                   : f.type == e57::FieldType::Integer ? E57FieldKind::Integer
                                                       : E57FieldKind::ScaledInteger;
      field.minimum = f.minimum;
      field.maximum = f.maximum;
      field.scale = f.scale;
      field.offset = f.offset;
      out.fields.push_back(field);
    }
    file.readRecords(s, [&](const e57::RecordBlock& block) {
      for (std::size_t k = 0; k < out.fields.size(); ++k) {
        E57Field& f = out.fields[k];
        for (std::size_t i = 0; i < block.count; ++i) {
          const double v = block.values[k][i];
          if (f.kind == E57FieldKind::FloatDouble || f.kind == E57FieldKind::FloatSingle) {
            f.floats.push_back(v);
          } else {
            f.integers.push_back(std::llround((v - f.offset) / f.scale));
          }
        }
      }
    });
    if (scan.colorRedLimits.present) {
      out.colorLimits = E57Limits{scan.colorRedLimits.minimum, scan.colorRedLimits.maximum, true};
    }
    if (scan.hasPose) {
      out.rotation = scan.rotation;
      out.translation = scan.translation;
    }
    spec.scans.push_back(std::move(out));
  }
  return spec;
}

}  // namespace

// libE57Format's files written again: the same records, bounds and limits.
// (By hand, web-e57 prints the same points for both: scripts/e57-web-check.mjs.)
TEST(E57Writer, SharedFilesWrittenAgainReadBackTheSame) {
  for (const char* name :
       {"bunnyDouble.e57", "ColouredCubeDouble.e57", "ColouredCubeFloat.e57", "ZeroPoints.e57"}) {
    SCOPED_TRACE(name);
    const fs::path shared = fs::path(PBPR_TEST_DATA_DIR) / "e57" / name;
    if (!fs::exists(shared)) GTEST_SKIP() << shared << " not found";
    const e57::File original(shared.string());
    const E57Spec spec = specOf(original);
    const std::string path = writeTestFile(std::string("again_") + name, e57Bytes(spec));
    expectReadsBack(spec, path);
    const e57::File again(path);
    for (std::size_t s = 0; s < spec.scans.size(); ++s) {
      const e57::Scan &a = original.scans()[s], &b = again.scans()[s];
      if (a.hasCartesianBounds && a.recordCount > 0) {  // ZeroPoints.e57 states +-DBL_MAX
        ASSERT_TRUE(b.hasCartesianBounds);
        EXPECT_EQ(b.boundsMin, a.boundsMin);
        EXPECT_EQ(b.boundsMax, a.boundsMax);
      }
      EXPECT_EQ(b.colorBlueLimits.present, a.colorBlueLimits.present);
      EXPECT_EQ(b.colorBlueLimits.maximum, a.colorBlueLimits.maximum);
    }
  }
}

TEST(E57Writer, PacketsStayWithinTheirLimitsAndHoldEveryRecord) {
  const std::string& bytes = everyKindBytes();
  const std::vector<std::uint64_t> offsets = e57SectionOffsets(bytes);
  for (std::size_t s = 0; s < offsets.size(); ++s) {
    const E57Scan& spec = everyKind().scans[s];
    std::vector<std::size_t> streamBytes(spec.fields.size(), 0);
    std::vector<E57IndexEntry> dataPackets;
    std::size_t floatField = 0;
    while (spec.fields[floatField].bits() % 8 != 0 || spec.fields[floatField].bits() < 32)
      ++floatField;
    int indexPackets = 0;
    for (const E57Packet& p : e57Packets(bytes, offsets[s])) {
      EXPECT_LE(p.length, 65536u);
      EXPECT_EQ(p.length % 4, 0u);
      if (p.type == 0) {
        ++indexPackets;
        // One entry a data packet here (fewer than 2048): its first record and offset.
        const std::vector<E57IndexEntry> entries = e57IndexEntries(bytes, p.logical);
        ASSERT_EQ(entries.size(), dataPackets.size()) << "scan " << s;
        for (std::size_t k = 0; k < entries.size(); ++k) {
          EXPECT_EQ(entries[k].physical, dataPackets[k].physical) << "scan " << s << " entry " << k;
          EXPECT_EQ(entries[k].record, dataPackets[k].record) << "scan " << s << " entry " << k;
        }
        continue;
      }
      // The packet's first record: the records of a Float field (whole
      // bytes a value) in the packets before it.
      const std::uint64_t physical = p.logical / 1020 * 1024 + p.logical % 1020;
      dataPackets.push_back(
          {streamBytes[floatField] * 8 / spec.fields[floatField].bits(), physical});
      ASSERT_EQ(p.type, 1);
      EXPECT_EQ(indexPackets, 0) << "scan " << s << ": a data packet after the index packet";
      ASSERT_EQ(p.streams.size(), spec.fields.size());
      std::size_t used = 6 + 2 * p.streams.size();
      for (std::size_t k = 0; k < p.streams.size(); ++k) {
        used += p.streams[k];
        streamBytes[k] += p.streams[k];
      }
      EXPECT_LE(used, p.length);
      EXPECT_GT(used + 4, p.length) << "scan " << s << ": more padding than alignment needs";
    }
    EXPECT_EQ(indexPackets, spec.indexPacket ? 1 : 0) << "scan " << s;
    for (std::size_t k = 0; k < spec.fields.size(); ++k) {
      const std::uint64_t bits =
          static_cast<std::uint64_t>(spec.fields[k].bits()) * spec.recordCount();
      EXPECT_EQ(streamBytes[k], (bits + 7) / 8) << "scan " << s << " " << spec.fields[k].name;
    }
  }
}

TEST(E57Writer, RefusesWhatItCannotWrite) {
  E57Spec spec;
  spec.scans.emplace_back();
  spec.scans[0].fields = e57CartesianFields({{1.0, 2.0, 3.0}});
  spec.scans[0].fields[2].floats.push_back(4.0);  // z longer than x and y
  EXPECT_THROW(e57Bytes(spec), std::invalid_argument);
  spec.scans[0].fields = {e57Integer("rowIndex", {0, 5}, 0, 4)};  // 5 outside 0..4
  EXPECT_THROW(e57Bytes(spec), std::invalid_argument);
  EXPECT_THROW(e57Scaled("intensity", {2.0}, 0.5, 0.0, 0, 3), std::invalid_argument);
  spec.scans[0].fields = {e57Double("cartesianX", {1.0})};
  spec.scans[0].maxPacketBytes = 12;  // not even the packet's header and one value
  EXPECT_THROW(e57Bytes(spec), std::invalid_argument);
  spec.scans[0].maxPacketBytes = 65536;
  EXPECT_THROW(writeE57("/nonexistent-folder/x.e57", spec), std::runtime_error);
  // A file it cannot finish is not left behind.
  const std::string path =
      (fs::path(PBPR_TEST_BINARY_DIR) / "e57_writer" / "unfinished.e57").string();
  fs::create_directories(fs::path(path).parent_path());
  spec.scans[0].fields = {e57Integer("rowIndex", {0, 5}, 0, 4)};
  EXPECT_THROW(writeE57(path, spec), std::invalid_argument);
  EXPECT_FALSE(fs::exists(path));
}

TEST(E57Writer, DamagedFilesHaveOneThingWrong) {
  const std::string& good = everyKindBytes();
  for (const E57Damage damage : kAllE57Damages) {
    SCOPED_TRACE(e57DamageName(damage));
    const std::string bad = e57Damaged(good, damage);
    ASSERT_NE(bad, good);
    const std::vector<std::uint64_t> badPages = e57BadCrcPages(bad);
    EXPECT_EQ(badPages.size(), damage == E57Damage::BadPageCrc ? 1u : 0u);
    pugi::xml_document doc;
    const std::string xml = e57Xml(bad);
    const bool parses = bool(doc.load_buffer(xml.data(), xml.size()));
    EXPECT_EQ(parses, damage != E57Damage::XmlUnparseable);
    const bool xmlDamage = damage == E57Damage::XmlUnparseable ||
                           damage == E57Damage::UnknownFieldType ||
                           damage == E57Damage::RecordCountHuge;
    EXPECT_EQ(xmlDamage, xml != e57Xml(good));
  }
  EXPECT_NE(e57Xml(e57Damaged(good, E57Damage::UnknownFieldType)).find("type=\"Complex\""),
            std::string::npos);
}

TEST(E57Writer, ReaderReadsBackEveryFieldKind) {
  expectReadsBack(everyKind(), writeTestFile("every_kind.e57", everyKindBytes()));
}

// Small packets (records and zero-bit fields cut across many), integers of
// the widest ranges, negative minimums, scales and offsets.
TEST(E57Writer, ReaderReadsBackIntegersOfEveryWidth) {
  E57Spec spec;
  E57Scan scan;
  const std::size_t n = 1000;
  std::vector<double> scaled;
  std::vector<std::int64_t> wide, negative, constant, oneBit;
  std::mt19937_64 random(57);
  for (std::size_t i = 0; i < n; ++i) {
    wide.push_back(static_cast<std::int64_t>(random()));
    negative.push_back(-static_cast<std::int64_t>(random() % 1000001));
    constant.push_back(-7);
    oneBit.push_back(static_cast<std::int64_t>(i % 2));
    scaled.push_back(-12.5 + 0.25 * static_cast<double>(i % 333));
  }
  scan.fields.push_back(e57Integer("wide", wide, INT64_MIN, INT64_MAX));
  scan.fields.push_back(e57Integer("negative", negative, -1000000, 0));
  scan.fields.push_back(e57Integer("constant", constant, -7, -7));
  scan.fields.push_back(e57Integer("oneBit", oneBit, 0, 1));
  scan.fields.push_back(e57Scaled("scaled", scaled, 0.25, -12.5, 0, 400));
  scan.recordsPerPacket = 7;
  spec.scans.push_back(scan);
  ASSERT_EQ(spec.scans[0].fields[0].bits(), 64);
  ASSERT_EQ(spec.scans[0].fields[1].bits(), 20);
  ASSERT_EQ(spec.scans[0].fields[2].bits(), 0);
  expectReadsBack(spec, writeTestFile("integers.e57", e57Bytes(spec)));
}

TEST(E57Writer, LargeFileWrittenPacketByPacketReadsBack) {
  const std::string path = (fs::path(PBPR_TEST_BINARY_DIR) / "e57_writer" / "large.e57").string();
  fs::create_directories(fs::path(path).parent_path());
  const std::uint64_t n = 100000;
  const auto point = [](std::uint64_t i) {
    return glm::dvec3(0.001 * static_cast<double>(i), std::sin(0.01 * static_cast<double>(i)),
                      -1.0);
  };
  const std::uint64_t written = writeE57Cartesian(path, n, point);
  EXPECT_EQ(written, fs::file_size(path));
  EXPECT_TRUE(e57BadCrcPages(readAll(path)).empty());
  const e57::File file(path);
  ASSERT_EQ(file.scans().size(), 1u);
  const e57::Scan& scan = file.scans()[0];
  EXPECT_TRUE(scan.hasCartesianBounds);
  EXPECT_EQ(scan.boundsMax.x, point(n - 1).x);
  const auto values = decodeAll(file, 0);
  for (std::uint64_t i = 0; i < n; ++i) {
    const glm::dvec3 p = point(i);
    ASSERT_EQ(values[0][i], p.x);
    ASSERT_EQ(values[1][i], p.y);
    ASSERT_EQ(values[2][i], p.z);
  }
}

TEST(E57Writer, ReaderRefusesEveryDamageNamingTheFile) {
  const std::string good = e57Bytes(e57EveryKindSpec(500));
  int n = 0;
  for (const E57Damage damage : kAllE57Damages) {
    SCOPED_TRACE(e57DamageName(damage));
    const std::string path =
        writeTestFile("damage_" + std::to_string(n++) + ".e57", e57Damaged(good, damage));
    const std::string message = errorOf([&] {
      const e57::File file(path);
      for (std::size_t s = 0; s < file.scans().size(); ++s) {
        file.readRecords(s, [](const e57::RecordBlock&) {});
      }
    });
    ASSERT_FALSE(message.empty()) << "read without an error";
    EXPECT_NE(message.find(path), std::string::npos) << message;
  }
}
