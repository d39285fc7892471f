// The E57 file layer on files written by tools/e57_writer, an independent
// writer (its own CRC, bit packing and XML): every field kind decoded to
// the values written (Float double and single, Integer and ScaledInteger
// of 0 to 64 bits, negative minimums), the same records whatever the data
// packets' size (byte streams that break mid-value between packets), the
// XML's facts of several scans (poses, sensors, limits, index bounds).
#include <gtest/gtest.h>
#include <pbpr/error.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "e57_damage.h"
#include "e57_writer.h"
#include "io/formats/e57/e57_file.h"

using namespace pbpr;
using namespace pbpr::io::e57;
using namespace pbpr::test;
namespace fs = std::filesystem;

namespace {

std::string writtenPath(const std::string& name) {
  const fs::path dir = fs::path(PBPR_TEST_BINARY_DIR) / "e57_written";
  fs::create_directories(dir);
  return (dir / name).string();
}

std::vector<std::int64_t> randomIntegers(std::mt19937_64& random, std::size_t n,
                                         std::int64_t minimum, std::int64_t maximum) {
  std::uniform_int_distribution<std::int64_t> pick(minimum, maximum);
  std::vector<std::int64_t> v(n);
  for (auto& x : v) x = pick(random);
  return v;
}

std::vector<double> randomReals(std::mt19937_64& random, std::size_t n, double lo, double hi) {
  std::uniform_real_distribution<double> pick(lo, hi);
  std::vector<double> v(n);
  for (auto& x : v) x = pick(random);
  return v;
}

// A scan with a field of every kind and width that matters.
E57Scan everyKind(std::size_t n) {
  std::mt19937_64 random(57);
  constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  E57Scan scan;
  scan.name = "every kind";
  scan.fields = {
      e57Double("cartesianX", randomReals(random, n, -1e3, 1e3)),
      e57Single("cartesianY", randomReals(random, n, -10.0, 10.0)),
      e57Scaled("cartesianZ", randomReals(random, n, -50.0, 50.0), 0.001, 2.5, -60000, 60000),
      e57Integer("cartesianInvalidState", randomIntegers(random, n, 0, 1), 0, 1),
      e57Integer("colorRed", randomIntegers(random, n, 0, 255), 0, 255),
      e57Integer("intensity", randomIntegers(random, n, 0, 4095), 0, 4095),
      e57Integer("rowIndex", randomIntegers(random, n, -3, 1000), -3, 1000),
      e57Integer("returnIndex", std::vector<std::int64_t>(n, 7), 7, 7),  // constant: 0 bits
      e57Integer("timeStamp", randomIntegers(random, n, -(std::int64_t{1} << 60), kMax / 2),
                 -(std::int64_t{1} << 60), kMax / 2),                              // 63 bits
      e57Integer("pbpr:wide", randomIntegers(random, n, kMin, kMax), kMin, kMax),  // 64 bits
  };
  return scan;
}

// Every record of a scan, field by field.
std::vector<std::vector<double>> decodeAll(const File& file, std::size_t scan,
                                           std::size_t* blocks = nullptr) {
  std::vector<std::vector<double>> values(file.scans()[scan].prototype.size());
  std::uint64_t next = 0;
  file.readRecords(scan, [&](const RecordBlock& block) {
    EXPECT_EQ(block.first, next);
    for (std::size_t k = 0; k < values.size(); ++k)
      values[k].insert(values[k].end(), block.values[k], block.values[k] + block.count);
    next += block.count;
    if (blocks) ++*blocks;
  });
  return values;
}

void expectValuesWritten(const E57Scan& written, const std::vector<std::vector<double>>& read) {
  ASSERT_EQ(read.size(), written.fields.size());
  for (std::size_t k = 0; k < read.size(); ++k) {
    const E57Field& f = written.fields[k];
    ASSERT_EQ(read[k].size(), f.recordCount()) << f.name;
    for (std::size_t i = 0; i < read[k].size(); ++i)
      ASSERT_EQ(read[k][i], f.value(i)) << f.name << " record " << i;
  }
}

}  // namespace

TEST(E57Written, EveryFieldKindDecodesToTheValuesWritten) {
  E57Spec spec;
  spec.scans.push_back(everyKind(5000));
  const std::string path = writtenPath("every_kind.e57");
  writeE57(path, spec);
  const File file(path);
  ASSERT_EQ(file.scans().size(), 1u);
  const Scan& scan = file.scans()[0];
  ASSERT_EQ(scan.prototype.size(), spec.scans[0].fields.size());
  for (std::size_t k = 0; k < scan.prototype.size(); ++k)
    EXPECT_EQ(scan.prototype[k].bits(), spec.scans[0].fields[k].bits()) << scan.prototype[k].name;
  EXPECT_EQ(scan.field("cartesianZ")->type, FieldType::ScaledInteger);
  EXPECT_EQ(scan.field("cartesianZ")->scale, 0.001);
  EXPECT_EQ(scan.field("cartesianZ")->offset, 2.5);
  EXPECT_FALSE(scan.field("cartesianY")->doublePrecision);
  EXPECT_EQ(scan.field("returnIndex")->bits(), 0);
  EXPECT_EQ(scan.field("pbpr:wide")->bits(), 64);
  expectValuesWritten(spec.scans[0], decodeAll(file, 0));
}

TEST(E57Written, SmallPacketsGiveTheSameRecords) {
  // Packets of a few hundred bytes: the byte streams break inside doubles,
  // floats and packed integers, and the streams run unevenly.
  for (std::size_t packetBytes : {std::size_t{256}, std::size_t{1000}, std::size_t{4096}}) {
    E57Spec spec;
    spec.scans.push_back(everyKind(3001));
    spec.scans[0].maxPacketBytes = packetBytes;
    const std::string path = writtenPath("packets_" + std::to_string(packetBytes) + ".e57");
    writeE57(path, spec);
    const File file(path);
    std::size_t blocks = 0;
    const auto values = decodeAll(file, 0, &blocks);
    expectValuesWritten(spec.scans[0], values);
    EXPECT_GE(blocks, 1u);
  }
}

TEST(E57Written, BlocksOfALargeScanRunOn) {
  // More records than one block holds: several blocks, in order, none lost.
  const std::size_t n = 200000;
  std::vector<glm::dvec3> points(n);
  for (std::size_t i = 0; i < n; ++i)
    points[i] = {static_cast<double>(i), 0.5 * static_cast<double>(i), -1.0};
  E57Spec spec;
  E57Scan scan;
  scan.fields = e57CartesianFields(points);
  spec.scans.push_back(scan);
  const std::string path = writtenPath("large.e57");
  writeE57(path, spec);
  const File file(path);
  std::size_t blocks = 0;
  const auto values = decodeAll(file, 0, &blocks);
  EXPECT_GT(blocks, 1u);
  expectValuesWritten(spec.scans[0], values);
}

TEST(E57Written, TheXmlFactsOfSeveralScans) {
  E57Spec spec;
  spec.guid = "{file-guid}";
  for (int s = 0; s < 3; ++s) {
    E57Scan scan;
    scan.name = "station " + std::to_string(s);
    scan.guid = "{scan-" + std::to_string(s) + "}";
    scan.sensorVendor = "Vendor";
    scan.sensorModel = "Model " + std::to_string(s);
    scan.sensorSerialNumber = "SN" + std::to_string(100 + s);
    scan.rotation = glm::normalize(glm::dquat(1.0, 0.1 * s, 0.2, -0.3));
    scan.translation = glm::dvec3(10.0 * s, -2.0, 0.25);
    scan.intensityLimits = E57Limits{0.0, 4095.0, true};
    scan.colorLimits = E57Limits{0.0, 65535.0, true};
    std::vector<glm::dvec3> points = {{0, 0, 0}, {1, 2, 3}, {-1, 0.5, 2}};
    scan.fields = e57CartesianFields(points);
    scan.fields.push_back(e57Integer("rowIndex", {0, 1, 4}, 0, 4));
    scan.fields.push_back(e57Integer("columnIndex", {0, 2, 1}, 0, 2));
    spec.scans.push_back(scan);
  }
  const std::string path = writtenPath("three_scans.e57");
  writeE57(path, spec);
  const File file(path);
  EXPECT_EQ(file.guid(), "{file-guid}");
  ASSERT_EQ(file.scans().size(), 3u);
  for (int s = 0; s < 3; ++s) {
    const Scan& scan = file.scans()[s];
    const E57Scan& w = spec.scans[s];
    EXPECT_EQ(scan.name, w.name);
    EXPECT_EQ(scan.guid, w.guid);
    EXPECT_EQ(scan.sensorModel, w.sensorModel);
    EXPECT_EQ(scan.sensorSerialNumber, w.sensorSerialNumber);
    ASSERT_TRUE(scan.hasPose);
    for (int c = 0; c < 4; ++c) EXPECT_DOUBLE_EQ(scan.rotation[c], (*w.rotation)[c]);
    for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(scan.translation[c], (*w.translation)[c]);
    EXPECT_TRUE(scan.intensityLimits.present);
    EXPECT_EQ(scan.intensityLimits.maximum, 4095.0);
    EXPECT_EQ(scan.colorGreenLimits.maximum, 65535.0);
    EXPECT_EQ(scan.gridRows, 5);
    EXPECT_EQ(scan.gridColumns, 3);
    ASSERT_TRUE(scan.hasCartesianBounds);
    EXPECT_EQ(scan.boundsMin, glm::dvec3(-1, 0, 0));
    EXPECT_EQ(scan.boundsMax, glm::dvec3(1, 2, 3));
    const auto values = decodeAll(file, static_cast<std::size_t>(s));
    expectValuesWritten(w, values);
  }
}

TEST(E57Written, SphericalScanAndItsBounds) {
  E57Scan scan;
  scan.name = "spherical";
  const std::vector<double> range = {1.5, 2.25, 40.0, 3.0};
  const std::vector<double> azimuth = {-3.0, 0.0, 1.25, 3.1};
  const std::vector<double> elevation = {-1.5, 0.5, 0.0, 1.0};
  scan.fields = {e57Scaled("sphericalRange", range, 0.001, 0.0, 0, 100000),
                 e57Scaled("sphericalAzimuth", azimuth, 0.0001, 0.0, -31416, 31416),
                 e57Single("sphericalElevation", elevation),
                 e57Integer("sphericalInvalidState", {0, 0, 1, 0}, 0, 2)};
  E57Spec spec;
  spec.scans.push_back(scan);
  const std::string path = writtenPath("spherical.e57");
  writeE57(path, spec);
  const File file(path);
  const Scan& read = file.scans()[0];
  EXPECT_FALSE(read.hasCartesianBounds);
  ASSERT_TRUE(read.hasSphericalBounds);
  // The writer's bounds come from the valid points (state 0): 40 m is not one.
  EXPECT_DOUBLE_EQ(read.rangeLimits.minimum, 1.5);
  EXPECT_DOUBLE_EQ(read.rangeLimits.maximum, 3.0);
  EXPECT_DOUBLE_EQ(read.azimuthLimits.minimum, -3.0);
  EXPECT_DOUBLE_EQ(read.elevationLimits.maximum, 1.0);
  expectValuesWritten(spec.scans[0], decodeAll(file, 0));
}

TEST(E57Written, EveryDamageOfTheWriterIsRefusedNamingTheProblem) {
  // What each damage of tools/e57_writer/e57_damage.h must be called.
  const std::pair<E57Damage, std::vector<std::string>> expected[] = {
      {E57Damage::BadPageCrc, {"page ", "fails its CRC-32C check"}},
      {E57Damage::XmlUnparseable, {"the XML section does not parse", "at byte"}},
      {E57Damage::UnknownFieldType, {"scan 0", "type 'Complex'"}},
      {E57Damage::RecordCountHuge, {"scan 0", "claims 1000000000000 records"}},
      {E57Damage::SectionIdWrong, {"scan 0", "section id 7, not 1"}},
      {E57Damage::SectionLengthPastEnd, {"scan 0", "logical bytes; the file holds"}},
      {E57Damage::DataOffsetPastSection,
       {"scan 0", "its first data packet", "outside the section"}},
      // The section ends halfway through its last packet: too short for the
      // records before a packet is read.
      {E57Damage::PacketPastSectionEnd, {"scan 0", "claims 500 records", "section hold"}},
      {E57Damage::UnknownPacketType, {"scan 0", "packet 0 ", "has type 9"}},
      {E57Damage::StreamsPastPacket, {"scan 0", "data packet 0's header and byte streams"}},
  };
  ASSERT_EQ(std::size(expected), std::size(kAllE57Damages));
  const std::string good = e57Bytes(e57EveryKindSpec(500));
  for (const auto& [damage, words] : expected) {
    SCOPED_TRACE(e57DamageName(damage));
    const std::string path = writtenPath(std::string("damage_") + e57DamageName(damage) + ".e57");
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      const std::string bytes = e57Damaged(good, damage);
      out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    }
    std::string message;
    try {
      const File file(path);
      for (std::size_t s = 0; s < file.scans().size(); ++s) decodeAll(file, s);
    } catch (const Error& e) {
      message = e.what();
    }
    ASSERT_FALSE(message.empty()) << "read without an error";
    EXPECT_NE(message.find(path), std::string::npos) << message;
    for (const std::string& w : words) EXPECT_NE(message.find(w), std::string::npos) << message;
  }
}
