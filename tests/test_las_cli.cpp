// LAS through `pbpr-batch info` (the header's facts, the attributes, bounds
// in the file's coordinates, LAS bytes flagged as LAZ, the waveform warning once),
// and the LiDAR arrays of PointCloud through keep(), append() and validate().
#include <gtest/gtest.h>
#include <pbpr/error.h>
#include <pbpr/point_cloud.h>

#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "image_compare.h"
#include "las_writer.h"
#include "run_process.h"

using namespace pbpr;
namespace fs = std::filesystem;

namespace {

std::string write(const std::string& name, const std::string& bytes) {
  return test::writeScratchFile("las_cli", name, bytes);
}

std::vector<test::LasPoint> grid(std::size_t n, const glm::dvec3& base) {
  std::vector<test::LasPoint> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    out[i].xyz =
        base + glm::dvec3(0.5 * static_cast<double>(i % 40), 0.5 * static_cast<double>(i / 40),
                          0.001 * static_cast<double>(i));
    out[i].intensity = static_cast<std::uint16_t>(100 + i);
    out[i].classification = 2;
  }
  return out;
}

test::ProcessResult info(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {PBPR_BATCH_EXE, "info"};
  argv.insert(argv.end(), args.begin(), args.end());
  return test::runProcess(argv, {}, 60.0);
}

}  // namespace

TEST(LasCli, InfoJsonShowsTheHeaderAndBoundsInFileCoordinates) {
  test::LasSpec spec;
  spec.versionMinor = 4;
  spec.pointFormat = 7;
  spec.offset = glm::dvec3(630000.0, 4830000.0, 0.0);
  spec.vlrs = 1;
  spec.evlrs = 2;
  spec.extraBytes = 3;
  const glm::dvec3 base(634512.345, 4834567.891, 55.5);
  const std::string path = write("utm.las", test::lasBytes(spec, grid(800, base)));
  const test::ProcessResult r = info({"--json", path});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["points"], 800);
  EXPECT_EQ(j["has_color"], true);
  EXPECT_EQ(j["has_intensity"], true);
  EXPECT_EQ(j["has_classification"], true);
  EXPECT_EQ(j["has_return_number"], true);
  EXPECT_EQ(j["has_gps_time"], true);
  const nlohmann::json& las = j["inputs"][0]["las"];
  EXPECT_EQ(las["version"], "1.4");
  EXPECT_EQ(las["point_format"], 7);
  EXPECT_EQ(las["record_length"], 39);
  EXPECT_EQ(las["extra_bytes"], 3);
  EXPECT_EQ(las["header_points"], 800);
  EXPECT_EQ(las["vlrs"], 1);
  EXPECT_EQ(las["evlrs"], 2);
  EXPECT_EQ(j["inputs"][0]["reader"], "LAS 1.4");
  // Bounds as the file's coordinates, to the millimetre: the origin added back.
  const glm::dvec3 hi = base + glm::dvec3(19.5, 9.5, 0.799);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(j["bounds"]["min"][k].get<double>(), base[k], 1e-3) << k;
    EXPECT_NEAR(j["bounds"]["max"][k].get<double>(), hi[k], 1e-3) << k;
  }
  EXPECT_GT(j["origin"][1].get<double>(), 4e6);
}

TEST(LasCli, InfoTextNamesTheFormatAndAttributes) {
  test::LasSpec spec;
  spec.pointFormat = 1;
  const std::string path = write("plain.las", test::lasBytes(spec, grid(100, glm::dvec3(1.0))));
  const test::ProcessResult r = info({path});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("LAS 1.2 " + path + ": point format 1, 28-byte records"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("classification: yes, return number: yes, GPS time: yes"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("colour: no, intensity: yes"), std::string::npos) << r.out;
}

TEST(LasCli, WaveformPacketsAreReadWithOneWarning) {
  test::LasSpec spec;
  spec.versionMinor = 3;
  spec.pointFormat = 5;
  const std::string path = write("waves.las", test::lasBytes(spec, grid(300, glm::dvec3(0.0))));
  const test::ProcessResult r = info({path});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("points: 300"), std::string::npos) << r.out;
  std::size_t warnings = 0;
  for (std::size_t at = r.err.find("waveform packets"); at != std::string::npos;
       at = r.err.find("waveform packets", at + 1))
    ++warnings;
  EXPECT_EQ(warnings, 1u) << r.err;
  EXPECT_NE(r.err.find("warning: " + path), std::string::npos) << r.err;
}

TEST(LasCli, CompressionBitsWithoutALaszipVlrAreExitOne) {
  test::LasSpec spec;
  spec.formatByteFlags = 0x80;
  const std::string path = write("squeezed.laz", test::lasBytes(spec, grid(10, glm::dvec3(0.0))));
  const test::ProcessResult r = info({path});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("squeezed.laz"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("laszip VLR"), std::string::npos) << r.err;
}

TEST(PointCloudLidar, KeepAppendAndValidateCarryTheNewArrays) {
  PointCloud a;
  a.name = "a";
  a.positions = {glm::vec3(0), glm::vec3(1), glm::vec3(2)};
  a.classifications = {2, 6, 9};
  a.returnNumbers = {1, 2, 1};
  a.gpsTimes = {10.0, 11.0, 12.0};
  a.validate();
  a.keep({0, 2});
  EXPECT_EQ(a.classifications, (std::vector<std::uint8_t>{2, 9}));
  EXPECT_EQ(a.returnNumbers, (std::vector<std::uint8_t>{1, 1}));
  EXPECT_EQ(a.gpsTimes, (std::vector<double>{10.0, 12.0}));

  PointCloud b;  // no LiDAR arrays: zeros where it joins
  b.name = "b";
  b.positions = {glm::vec3(5)};
  a.append(b);
  EXPECT_EQ(a.classifications, (std::vector<std::uint8_t>{2, 9, 0}));
  EXPECT_EQ(a.returnNumbers, (std::vector<std::uint8_t>{1, 1, 0}));
  EXPECT_EQ(a.gpsTimes, (std::vector<double>{10.0, 12.0, 0.0}));
  a.validate();
  b.append(a);  // the other way round: b's point first, with zeros
  EXPECT_EQ(b.gpsTimes, (std::vector<double>{0.0, 10.0, 12.0, 0.0}));
  b.validate();

  a.gpsTimes.pop_back();
  EXPECT_THROW(a.validate(), Error);
}

namespace {

void putDouble(std::string& bytes, std::size_t at, double v) {
  std::memcpy(&bytes[at], &v, sizeof v);
}

void putU32(std::string& bytes, std::size_t at, std::uint32_t v) {
  std::memcpy(&bytes[at], &v, sizeof v);
}

std::uint16_t headerSizeOf(const std::string& bytes) {
  std::uint16_t v = 0;
  std::memcpy(&v, &bytes[test::las_offsets::kHeaderSize], sizeof v);
  return v;
}

// A LAS file that its header contradicts, read with exit 0 and a warning
// naming the file and the field, and refused under --strict.
struct Contradiction {
  const char* name;
  std::string bytes;
  std::string field;  ///< what the warning says
};

std::vector<Contradiction> contradictions() {
  const std::vector<test::LasPoint> points = grid(50, glm::dvec3(10.0, 20.0, 5.0));
  test::LasSpec v12;
  test::LasSpec v14;
  v14.versionMinor = 4;
  v14.pointFormat = 1;  // formats 0-5 keep the legacy count in LAS 1.4
  v14.vlrs = 1;
  v14.evlrs = 1;
  std::vector<Contradiction> out;
  std::string bounds = test::lasBytes(v12, points);
  putDouble(bounds, 179, 123.0);  // max x; the records reach 29.5
  out.push_back(
      {"bounds.las", bounds,
       "the header's bounds disagree with the point records: max x 123 (the records: 29.5)"});
  std::string evlr = test::lasBytes(v14, points);
  const std::uint64_t beyond = evlr.size() + 1000;
  std::memcpy(&evlr[235], &beyond, sizeof beyond);
  out.push_back(
      {"evlr_outside.las", evlr,
       "EVLR 1 of 1 starts at byte " + std::to_string(beyond) + ", past the end of the file"});
  std::string vlr = test::lasBytes(v14, points);
  const std::uint16_t longVlr = 5000;  // its 16 bytes said to be 5000
  std::memcpy(&vlr[headerSizeOf(vlr) + 20], &longVlr, sizeof longVlr);
  out.push_back(
      {"vlr_past_points.las", vlr, "VLR 1 of 1 (from byte 375) runs past the point data's start"});
  std::string legacy = test::lasBytes(v14, points);
  putU32(legacy, test::las_offsets::kLegacyCount, 40);
  out.push_back({"legacy_count.las", legacy,
                 "the legacy point count (40) disagrees with the 64-bit point count (50)"});
  test::LasSpec newFormat;
  newFormat.pointFormat = 6;  // a LAS 1.4 format in a 1.2 file
  out.push_back({"format6_v12.las", test::lasBytes(newFormat, points),
                 "point data record format 6 is defined from LAS 1.4 on, the header says LAS 1.2"});
  return out;
}

}  // namespace

TEST(LasCli, HeaderFieldsTheFileContradictsAreWarningsAndErrorsUnderStrict) {
  for (const Contradiction& c : contradictions()) {
    SCOPED_TRACE(c.name);
    const std::string path = write(c.name, c.bytes);
    const test::ProcessResult r = info({"--json", path});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["points"], 50);  // what can be read is read
    ASSERT_EQ(j["warnings"].size(), 1u) << j["warnings"];
    EXPECT_EQ(j["warnings"][0].get<std::string>().find(path + ": " + c.field), 0u)
        << j["warnings"][0];
    const test::ProcessResult text = info({path});
    EXPECT_NE(text.err.find("warning: " + path + ": " + c.field), std::string::npos) << text.err;
    const test::ProcessResult strict = info({"--strict", path});
    EXPECT_EQ(strict.exitCode, 1) << strict.err;
    EXPECT_TRUE(strict.out.empty()) << strict.out;
    EXPECT_NE(strict.err.find(path + ": " + c.field), std::string::npos) << strict.err;
    EXPECT_NE(strict.err.find("strict"), std::string::npos) << strict.err;
  }
}

TEST(LasCli, InfoCountsOnlyTheEvlrsInTheFile) {
  test::LasSpec spec;
  spec.versionMinor = 4;
  spec.pointFormat = 6;
  spec.evlrs = 2;
  std::string bytes = test::lasBytes(spec, grid(20, glm::dvec3(0.0)));
  // The second EVLR (the last 76 bytes: a 60-byte header and 16 bytes) cut off.
  bytes.resize(bytes.size() - 30);
  const std::string path = write("evlr_cut.las", bytes);
  const test::ProcessResult r = info({path});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find(" VLRs, 1 EVLRs,"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("EVLR 2 of 2 starts at byte"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1 EVLRs are in the file"), std::string::npos) << r.err;
}

TEST(LasCli, AScaleThatOverflowsFloatsSaysSo) {
  // X * 1e30 is a finite double beyond a float's 3.4e38: not "not finite".
  test::LasSpec spec;
  spec.scale = glm::dvec3(1.0);
  std::vector<test::LasPoint> points = grid(10, glm::dvec3(0.0));
  for (std::size_t i = 0; i < points.size(); ++i)
    points[i].xyz = glm::dvec3((i % 2 ? 1.0 : -1.0) * 1e9, static_cast<double>(i), 0.0);
  std::string bytes = test::lasBytes(spec, points);
  putDouble(bytes, test::las_offsets::kScale, 1e30);
  const std::string path = write("scale_1e30.las", bytes);
  const test::ProcessResult r = info({path});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find(path + ": point 0 lies at (-1e+39, 0, 0)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("overflows 32-bit positions"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("not finite"), std::string::npos) << r.err;
}
