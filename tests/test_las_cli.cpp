// LAS through `pbpr-batch info` (the header's facts, the attributes, bounds
// in the file's coordinates, the LAZ refusal, the waveform warning once),
// and the LiDAR arrays of PointCloud through keep(), append() and validate().
#include <gtest/gtest.h>
#include <pbpr/error.h>
#include <pbpr/point_cloud.h>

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

TEST(LasCli, LazIsExitOneWithTheDecompressHint) {
  test::LasSpec spec;
  spec.formatByteFlags = 0x80;
  const std::string path = write("squeezed.laz", test::lasBytes(spec, grid(10, glm::dvec3(0.0))));
  const test::ProcessResult r = info({path});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("squeezed.laz"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("laszip -i in.laz -o out.las"), std::string::npos) << r.err;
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
