// The E57 reader above the file layer: the shared files of PBPR_DATA_DIR/e57
// (their XML's counts and bounds, the coloured cubes' colours, the damaged
// ones refused naming what is wrong), and files written here by
// tools/e57_writer from known points: scans placed by their poses,
// spherical coordinates converted, invalid records left out, intensity and
// colour through their limits, return indices, grids, `pbpr-batch info`,
// `convert` to PLY and LAZ, a .conf placing an E57 scan, `render` and
// `turntable` drawing one.
#include <gtest/gtest.h>
#include <pbpr/error.h>
#include <pbpr/io.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "e57_writer.h"
#include "image_compare.h"
#include "run_process.h"

using namespace pbpr;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string sharedE57(const std::string& name) {
  const std::string dir = test::dataDir();
  if (dir.empty()) return {};
  const std::string path = dir + "/e57/" + name;
  return fs::exists(path) ? path : std::string();
}

#define SHARED_E57_OR_SKIP(var, name)                                     \
  const std::string var = sharedE57(name);                                \
  if (var.empty()) GTEST_SKIP() << "shared data not found: e57/" << name; \
  static_assert(true, "")

PointCloud load(const std::string& path, LoadReport* report = nullptr) {
  LoadOptions options;
  options.computeSamplingInterval = false;
  return loadInputs({path}, options, report);
}

std::string loadError(const std::string& path) {
  try {
    load(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "(loaded)";
}

std::string scratch(const std::string& name) {
  return test::scratchDir("e57_points") + "/" + name;
}

std::string written(const std::string& name, const test::E57Spec& spec) {
  const std::string path = scratch(name);
  test::writeE57(path, spec);
  return path;
}

std::vector<double> numbers(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> v;
  for (double x = 0.0; in >> x;) v.push_back(x);
  return v;
}

test::ProcessResult batch(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {PBPR_BATCH_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  return test::runProcess(argv, {}, 60.0);
}

// A small patch of a surface in a scanner's frame: n x n points, 1 to 2
// units in front of it.
std::vector<glm::dvec3> patch(int n, double z) {
  std::vector<glm::dvec3> p;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) p.emplace_back(1.0 + 0.1 * i, -0.5 + 0.1 * j, z + 0.01 * i * j);
  }
  return p;
}

test::E57Scan cartesianScan(const std::vector<glm::dvec3>& points) {
  test::E57Scan s;
  s.fields = test::e57CartesianFields(points);
  return s;
}

}  // namespace

// --- the shared files ---------------------------------------------------------

TEST(E57Points, TheBunnyLoadsWithItsXmlCountAndBounds) {
  SHARED_E57_OR_SKIP(path, "bunnyDouble.e57");
  LoadReport report;
  const PointCloud cloud = load(path, &report);
  const auto& meta = report.inputs.at(0).metadata;
  EXPECT_EQ(report.inputs[0].reader, "E57 1.0");
  EXPECT_EQ(meta.at("e57.scans"), "1");
  EXPECT_EQ(meta.at("e57.scan.0.name"), "bunny");
  EXPECT_EQ(meta.at("e57.scan.0.records"), "30571");
  EXPECT_EQ(meta.at("e57.scan.0.coordinates"), "cartesian");
  EXPECT_EQ(cloud.size(), 30571u);  // the README's count: none is marked invalid
  ASSERT_EQ(cloud.scans.size(), 1u);
  EXPECT_EQ(cloud.scans[0].source, path);
  EXPECT_FALSE(cloud.hasColor());
  EXPECT_FALSE(cloud.hasIntensity());
  EXPECT_FALSE(cloud.hasGrid());
  // The points' bounds are the XML's cartesianBounds (within the floats).
  const std::vector<double> lo = numbers(meta.at("e57.scan.0.bounds_min"));
  const std::vector<double> hi = numbers(meta.at("e57.scan.0.bounds_max"));
  ASSERT_EQ(lo.size(), 3u);
  EXPECT_NEAR(lo[0], -0.094689, 1e-12);  // as the README states them
  EXPECT_NEAR(hi[1], 0.187321, 1e-12);
  const Bounds b = cloud.bounds();
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(cloud.origin[k] + b.min[k], lo[k], 1e-7) << k;
    EXPECT_NEAR(cloud.origin[k] + b.max[k], hi[k], 1e-7) << k;
  }
}

// Each face of the cube is one colour (x faces blue, y green, z red, as
// the file's records hold them), and colorLimits 0..255 map them onto 0..255
// unchanged: exactly 0 and 255, nothing between.
TEST(E57Points, TheColouredCubesColoursMatchTheirColourLimits) {
  SHARED_E57_OR_SKIP(doublePath, "ColouredCubeDouble.e57");
  SHARED_E57_OR_SKIP(floatPath, "ColouredCubeFloat.e57");
  for (const std::string& path : {doublePath, floatPath}) {
    SCOPED_TRACE(path);
    const PointCloud cloud = load(path);
    ASSERT_EQ(cloud.size(), 7680u);
    ASSERT_TRUE(cloud.hasColor());
    std::map<std::string, int> faceColours;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const glm::dvec3 p = cloud.world(i);
      const glm::u8vec3 c = cloud.colors[i];
      for (int k = 0; k < 3; ++k) EXPECT_TRUE(c[k] == 0 || c[k] == 255) << i;
      for (int k = 0; k < 3; ++k) {
        EXPECT_LE(std::abs(p[k]), 0.5 + 1e-7) << i;
        if (std::abs(std::abs(p[k]) - 0.5) < 1e-7) {
          const glm::u8vec3 want = k == 0   ? glm::u8vec3(0, 0, 255)
                                   : k == 1 ? glm::u8vec3(0, 255, 0)
                                            : glm::u8vec3(255, 0, 0);
          if (c != want) ++faceColours["wrong on axis " + std::to_string(k)];
          ++faceColours["on a face"];
        }
      }
    }
    EXPECT_EQ(faceColours["wrong on axis 0"] + faceColours["wrong on axis 1"] +
                  faceColours["wrong on axis 2"],
              0);
    EXPECT_EQ(faceColours["on a face"], 7680);
  }
  // Single and double precision hold the same cube.
  const PointCloud a = load(doublePath), b = load(floatPath);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_LT(glm::length(a.world(i) - b.world(i)), 1e-7) << i;
    ASSERT_EQ(a.colors[i], b.colors[i]) << i;
  }
}

TEST(E57Points, TheSharedFilesWithoutPointsAreRefusedSayingSo) {
  SHARED_E57_OR_SKIP(zero, "ZeroPoints.e57");
  SHARED_E57_OR_SKIP(empty, "empty.e57");
  const std::string z = loadError(zero);
  EXPECT_NE(z.find(zero), std::string::npos) << z;
  EXPECT_NE(z.find("1 scan holds no points"), std::string::npos) << z;
  const std::string e = loadError(empty);
  EXPECT_NE(e.find(empty), std::string::npos) << e;
  EXPECT_NE(e.find("without scans"), std::string::npos) << e;
}

TEST(E57Points, TheDamagedSharedFilesAreRefusedNamingThePageOrSection) {
  SHARED_E57_OR_SKIP(crc, "bad-crc.e57");
  SHARED_E57_OR_SKIP(header, "InvalidCVHeader.e57");
  const std::string c = loadError(crc);
  EXPECT_NE(c.find(crc), std::string::npos) << c;
  EXPECT_NE(c.find("page 0"), std::string::npos) << c;
  EXPECT_NE(c.find("CRC"), std::string::npos) << c;
  const std::string h = loadError(header);
  EXPECT_NE(h.find(header), std::string::npos) << h;
  EXPECT_NE(h.find("compressed-vector"), std::string::npos) << h;
  // Through the CLI: exit 1, the message on stderr, nothing on stdout.
  const test::ProcessResult r = batch({"info", crc});
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find(crc), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(E57Points, InfoPrintsTheFileAndItsScans) {
  SHARED_E57_OR_SKIP(path, "bunnyDouble.e57");
  const test::ProcessResult text = batch({"info", path});
  ASSERT_EQ(text.exitCode, 0) << text.err;
  EXPECT_NE(text.out.find("points: 30571"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("E57 1.0 " + path + ": 1 scan, written by InteliSum"), std::string::npos)
      << text.out;
  EXPECT_NE(
      text.out.find("scan 0 'bunny': 30571 records, 30571 points (0 invalid), cartesian, no pose"),
      std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("fields: cartesianX(double)"), std::string::npos) << text.out;
  const test::ProcessResult json = batch({"info", "--json", path});
  ASSERT_EQ(json.exitCode, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  EXPECT_EQ(j["points"], 30571);
  const nlohmann::json& e57 = j["inputs"][0]["e57"];
  EXPECT_EQ(e57["version"], "1.0");
  ASSERT_EQ(e57["scans"].size(), 1u);
  EXPECT_EQ(e57["scans"][0]["name"], "bunny");
  EXPECT_EQ(e57["scans"][0]["records"], 30571);
  EXPECT_EQ(e57["scans"][0]["points"], 30571);
  EXPECT_FALSE(e57["scans"][0].contains("rotation"));  // the bunny has no pose
  EXPECT_NEAR(e57["scans"][0]["bounds"]["max"][1].get<double>(), 0.187321, 1e-12);
}

TEST(E57Points, ConvertWritesPlyAndLaz) {
  SHARED_E57_OR_SKIP(path, "bunnyDouble.e57");
  const PointCloud original = load(path);
  for (const char* name : {"bunny.ply", "bunny.laz"}) {
    SCOPED_TRACE(name);
    const std::string out = scratch(name);
    const test::ProcessResult r = batch({"convert", path, "-o", out});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const PointCloud back = load(out);
    ASSERT_EQ(back.size(), original.size());
    const Bounds a = original.bounds(), b = back.bounds();
    for (int k = 0; k < 3; ++k) {
      // LAZ keeps the coordinates to its scale (0.1 mm for a cloud this small, or finer).
      EXPECT_NEAR(back.origin[k] + b.min[k], original.origin[k] + a.min[k], 1e-4) << k;
      EXPECT_NEAR(back.origin[k] + b.max[k], original.origin[k] + a.max[k], 1e-4) << k;
    }
  }
}

// --- files written here ------------------------------------------------------

// Two scans, the second turned 90 degrees about z and moved: each point lands
// at R p + t, each scan a scan of the cloud with its pose in the metadata.
TEST(E57Points, ScansArePlacedByTheirPoses) {
  const std::vector<glm::dvec3> a = patch(6, 2.0), b = patch(5, 3.0);
  test::E57Spec spec;
  spec.scans.push_back(cartesianScan(a));
  spec.scans[0].name = "north";
  spec.scans[0].sensorVendor = "Acme";
  spec.scans[0].sensorModel = "S1";
  spec.scans[0].sensorSerialNumber = "42";
  spec.scans.push_back(cartesianScan(b));
  spec.scans[1].name = "east";
  const double h = std::sqrt(0.5);
  spec.scans[1].rotation = glm::dquat(h, 0.0, 0.0, h);  // 90 degrees about z
  spec.scans[1].translation = glm::dvec3(10.0, 20.0, 30.0);
  const std::string path = written("two_poses.e57", spec);
  LoadReport report;
  const PointCloud cloud = load(path, &report);
  ASSERT_EQ(cloud.size(), a.size() + b.size());
  ASSERT_EQ(cloud.scans.size(), 2u);
  EXPECT_EQ(cloud.scans[0].source, path + "#0");
  EXPECT_EQ(cloud.scans[1].source, path + "#1");
  EXPECT_EQ(cloud.scans[0].points, a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_LT(glm::length(cloud.world(i) - a[i]), 1e-6) << i;
    EXPECT_EQ(cloud.scanIds[i], 0) << i;
  }
  for (std::size_t i = 0; i < b.size(); ++i) {
    // (x, y, z) turned 90 degrees about z is (-y, x, z).
    const glm::dvec3 want = glm::dvec3(-b[i].y, b[i].x, b[i].z) + glm::dvec3(10.0, 20.0, 30.0);
    EXPECT_LT(glm::length(cloud.world(a.size() + i) - want), 1e-5) << i;
    EXPECT_EQ(cloud.scanIds[a.size() + i], 1) << i;
  }
  const auto& meta = report.inputs.at(0).metadata;
  EXPECT_EQ(meta.at("e57.scans"), "2");
  EXPECT_EQ(meta.at("e57.scan.0.name"), "north");
  EXPECT_EQ(meta.at("e57.scan.0.sensor_vendor"), "Acme");
  EXPECT_EQ(meta.at("e57.scan.0.sensor_serial"), "42");
  EXPECT_EQ(meta.at("e57.scan.1.name"), "east");
  EXPECT_EQ(meta.at("e57.scan.1.translation"), "10 20 30");
  const std::vector<double> q = numbers(meta.at("e57.scan.1.rotation"));
  ASSERT_EQ(q.size(), 4u);
  EXPECT_NEAR(q[0], h, 1e-15);
  EXPECT_NEAR(q[3], h, 1e-15);
  EXPECT_EQ(meta.at("e57.scan.1.points"), std::to_string(b.size()));
}

// Range, azimuth and elevation (radians) of points whose cartesian place
// is known, under a pose that moves them far off (geo-referenced: the
// cloud's origin keeps their millimetres).
TEST(E57Points, SphericalCoordinatesAreConverted) {
  struct Known {
    double range, azimuth, elevation;
    glm::dvec3 cartesian;
  };
  const double r2 = std::sqrt(2.0);
  const std::vector<Known> known = {
      {2.0, 0.0, 0.0, {2.0, 0.0, 0.0}},
      {2.0, kPi / 2, 0.0, {0.0, 2.0, 0.0}},
      {1.0, 0.3, kPi / 2, {0.0, 0.0, 1.0}},
      {r2, kPi / 4, 0.0, {1.0, 1.0, 0.0}},
      {2.0, kPi, -kPi / 6, {-std::sqrt(3.0), 0.0, -1.0}},
      {r2 * 2.0, -kPi / 4, kPi / 4, {std::sqrt(2.0), -std::sqrt(2.0), 2.0}},
  };
  test::E57Scan s;
  std::vector<double> range, azimuth, elevation;
  for (const Known& k : known) {
    range.push_back(k.range);
    azimuth.push_back(k.azimuth);
    elevation.push_back(k.elevation);
  }
  s.fields = {test::e57Double("sphericalRange", range),
              test::e57Double("sphericalAzimuth", azimuth),
              test::e57Double("sphericalElevation", elevation)};
  const glm::dvec3 t(500000.0, 4200000.0, 120.0);
  s.translation = t;
  s.rotation = glm::dquat(1.0, 0.0, 0.0, 0.0);
  test::E57Spec spec;
  spec.scans.push_back(s);
  LoadReport report;
  const PointCloud cloud = load(written("spherical.e57", spec), &report);
  ASSERT_EQ(cloud.size(), known.size());
  EXPECT_EQ(report.inputs.at(0).metadata.at("e57.scan.0.coordinates"), "spherical");
  for (std::size_t i = 0; i < known.size(); ++i)
    EXPECT_LT(glm::length(cloud.world(i) - (known[i].cartesian + t)), 1e-3) << i;
}

// cartesianInvalidState 1 (a direction only) and 2 (nothing) are no points;
// the metadata counts them.
TEST(E57Points, InvalidRecordsAreLeftOut) {
  const std::vector<glm::dvec3> p = patch(4, 1.0);
  std::vector<std::int64_t> state(p.size(), 0);
  std::vector<glm::dvec3> kept;
  for (std::size_t i = 0; i < p.size(); ++i) {
    state[i] = static_cast<std::int64_t>(i % 5 == 1 ? 1 : i % 5 == 3 ? 2 : 0);
    if (state[i] == 0) kept.push_back(p[i]);
  }
  test::E57Scan s = cartesianScan(p);
  s.fields.push_back(test::e57Integer("cartesianInvalidState", state, 0, 2));
  test::E57Spec spec;
  spec.scans.push_back(s);
  LoadReport report;
  const PointCloud cloud = load(written("invalid.e57", spec), &report);
  ASSERT_EQ(cloud.size(), kept.size());
  for (std::size_t i = 0; i < kept.size(); ++i)
    EXPECT_LT(glm::length(cloud.world(i) - kept[i]), 1e-6) << i;
  EXPECT_EQ(report.inputs.at(0).metadata.at("e57.scan.0.invalid"),
            std::to_string(p.size() - kept.size()));
  EXPECT_EQ(report.inputs.at(0).droppedNonFinite, 0u);
  // Every record invalid: refused, saying so.
  std::fill(state.begin(), state.end(), 2);
  s.fields.back() = test::e57Integer("cartesianInvalidState", state, 0, 2);
  spec.scans[0] = s;
  const std::string path = written("all_invalid.e57", spec);
  const std::string e = loadError(path);
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("marked invalid"), std::string::npos) << e;
}

// Intensity onto 0..1 by intensityLimits, colour onto 0..255 by colorLimits
// (16-bit colour here, so the mapping is no identity); isIntensityInvalid
// is no intensity (NaN).
TEST(E57Points, IntensityAndColourGoThroughTheirLimits) {
  const std::vector<glm::dvec3> p = patch(5, 1.0);
  const std::size_t n = p.size();
  std::vector<double> intensity(n);
  std::vector<std::int64_t> red(n), green(n), blue(n), intensityInvalid(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    intensity[i] = 100.0 + 10.0 * static_cast<double>(i);  // within the limits 100..400
    red[i] = static_cast<std::int64_t>(i * 2600);
    green[i] = 65535 - red[i];
    blue[i] = static_cast<std::int64_t>((i * 7919) % 65536);
  }
  intensityInvalid[3] = 1;
  test::E57Scan s = cartesianScan(p);
  s.fields.push_back(test::e57Scaled("intensity", intensity, 0.5, 0.0, 0, 1000));
  s.fields.push_back(test::e57Integer("isIntensityInvalid", intensityInvalid, 0, 1));
  s.fields.push_back(test::e57Integer("colorRed", red, 0, 65535));
  s.fields.push_back(test::e57Integer("colorGreen", green, 0, 65535));
  s.fields.push_back(test::e57Integer("colorBlue", blue, 0, 65535));
  s.intensityLimits = test::E57Limits{100.0, 400.0, false};
  s.colorLimits = test::E57Limits{0.0, 65535.0, true};
  test::E57Spec spec;
  spec.scans.push_back(s);
  LoadReport report;
  const PointCloud cloud = load(written("limits.e57", spec), &report);
  ASSERT_EQ(cloud.size(), n);
  ASSERT_TRUE(cloud.hasIntensity());
  ASSERT_TRUE(cloud.hasColor());
  for (std::size_t i = 0; i < n; ++i) {
    if (i == 3) {
      EXPECT_TRUE(std::isnan(cloud.intensities[i]));
    } else {
      EXPECT_NEAR(cloud.intensities[i], (intensity[i] - 100.0) / 300.0, 1e-6) << i;
    }
    const glm::u8vec3 want(static_cast<std::uint8_t>(std::lround(red[i] / 257.0)),
                           static_cast<std::uint8_t>(std::lround(green[i] / 257.0)),
                           static_cast<std::uint8_t>(std::lround(blue[i] / 257.0)));
    EXPECT_EQ(glm::ivec3(cloud.colors[i]), glm::ivec3(want)) << i;
  }
  ASSERT_EQ(report.warnings.size(), 1u);  // the loader's word on the NaN intensity
  EXPECT_NE(report.warnings[0].find("NaN intensity"), std::string::npos) << report.warnings[0];
}

// returnIndex 0 is the first return (return number 1); rowIndex and
// columnIndex with their indexBounds are the scan's grid.
TEST(E57Points, ReturnIndexAndTheGridAreKept) {
  const int columns = 7, rows = 4;
  std::vector<glm::dvec3> p;
  std::vector<std::int64_t> row, column, returns;
  for (int c = 0; c < columns; ++c) {
    for (int r = 0; r < rows; ++r) {
      if ((c + r) % 5 == 2) continue;  // a missing return: no record
      p.emplace_back(0.1 * c, 0.1 * r, 2.0 + 0.01 * c);
      row.push_back(r);
      column.push_back(c);
      returns.push_back((c * rows + r) % 3);
    }
  }
  test::E57Scan s = cartesianScan(p);
  s.fields.push_back(test::e57Integer("rowIndex", row, 0, rows - 1));
  s.fields.push_back(test::e57Integer("columnIndex", column, 0, columns - 1));
  s.fields.push_back(test::e57Integer("returnIndex", returns, 0, 2));
  test::E57Spec spec;
  spec.scans.push_back(s);
  LoadReport report;
  const PointCloud cloud = load(written("grid.e57", spec), &report);
  ASSERT_EQ(cloud.size(), p.size());
  ASSERT_TRUE(cloud.hasGrid());
  ASSERT_TRUE(cloud.hasReturnNumber());
  EXPECT_FALSE(cloud.hasClassification());
  ASSERT_EQ(cloud.scans.size(), 1u);
  EXPECT_EQ(cloud.scans[0].gridWidth, columns);
  EXPECT_EQ(cloud.scans[0].gridHeight, rows);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(cloud.gridRows[i], row[i]) << i;
    EXPECT_EQ(cloud.gridCols[i], column[i]) << i;
    EXPECT_EQ(cloud.returnNumbers[i], returns[i] + 1) << i;
  }
  EXPECT_EQ(report.inputs.at(0).metadata.at("e57.scan.0.grid"),
            std::to_string(columns) + " " + std::to_string(rows));
}

// Fields of every kind hold the coordinates alike: ScaledInteger (bit-packed,
// with its scale and offset) and single floats.
TEST(E57Points, CoordinatesOfEveryFieldKindAreRead) {
  const std::vector<glm::dvec3> p = patch(6, 1.5);
  std::vector<double> x, y, z;
  for (const glm::dvec3& q : p) {
    x.push_back(q.x);
    y.push_back(q.y);
    z.push_back(q.z);
  }
  test::E57Scan s;
  s.fields = {test::e57Scaled("cartesianX", x, 0.001, 0.0, 0, 4000),
              test::e57Scaled("cartesianY", y, 0.0005, -1.0, 0, 6000),
              test::e57Single("cartesianZ", z)};
  test::E57Spec spec;
  spec.scans.push_back(s);
  const PointCloud cloud = load(written("kinds.e57", spec));
  ASSERT_EQ(cloud.size(), p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    EXPECT_LT(glm::length(cloud.world(i) - p[i]), 1e-6) << i;
}

// The normals extension's nor:normalX/Y/Z are the file's normals, turned
// by the pose's rotation as the points are.
TEST(E57Points, NormalsOfTheExtensionAreTurnedByThePose) {
  const std::vector<glm::dvec3> p = patch(3, 1.0);
  std::vector<double> nx(p.size(), 1.0), ny(p.size(), 0.0), nz(p.size(), 0.0);
  ny[4] = 1.0;
  nx[4] = 0.0;
  test::E57Scan s = cartesianScan(p);
  s.fields.push_back(test::e57Double("nor:normalX", nx));
  s.fields.push_back(test::e57Double("nor:normalY", ny));
  s.fields.push_back(test::e57Double("nor:normalZ", nz));
  const double h = std::sqrt(0.5);
  s.rotation = glm::dquat(h, 0.0, 0.0, h);  // 90 degrees about z: x -> y, y -> -x
  test::E57Spec spec;
  spec.scans.push_back(s);
  const PointCloud cloud = load(written("normals.e57", spec));
  ASSERT_TRUE(cloud.hasNormals());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const glm::vec3 want = i == 4 ? glm::vec3(-1.0f, 0.0f, 0.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
    EXPECT_LT(glm::length(cloud.normals[i] - want), 1e-6f) << i;
  }
}

// tools/e57_writer's file of every kind of scan (cartesian and spherical,
// poses, invalid states, every field kind, limits, a grid, a scan without
// points, zero-bit fields) against what the writer computes from its own
// values as the standard defines the points.
TEST(E57Points, EveryKindOfScanIsReadAsTheStandardDefinesIt) {
  const test::E57Spec spec = test::e57EveryKindSpec(2000);
  const std::vector<test::E57ExpectedPoint> expected = test::e57ExpectedPoints(spec);
  const PointCloud cloud = load(written("every_kind.e57", spec));
  ASSERT_EQ(cloud.size(), expected.size());
  ASSERT_EQ(cloud.scans.size(), spec.scans.size());  // the scan without points stays a scan
  std::size_t colours = 0, intensities = 0, returns = 0, cells = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const test::E57ExpectedPoint& e = expected[i];
    ASSERT_EQ(cloud.scanIds.at(i), e.scan) << i;
    const double far = glm::length(e.position) + 1.0;
    ASSERT_LT(glm::length(cloud.world(i) - e.position), 1e-6 * far) << i << " scan " << e.scan;
    if (e.colour) {
      for (int c = 0; c < 3; ++c) {
        const double want = std::clamp(std::round((*e.colour)[c] * 255.0), 0.0, 255.0);
        ASSERT_EQ(cloud.colors.at(i)[c], want) << i << " channel " << c;
      }
      ++colours;
    }
    if (e.intensity) {
      ASSERT_NEAR(cloud.intensities.at(i), *e.intensity, 1e-6) << i;
      ++intensities;
    }
    if (e.returnIndex) {
      ASSERT_EQ(cloud.returnNumbers.at(i), *e.returnIndex + 1) << i;
      ++returns;
    }
    if (e.row && e.column) {
      ASSERT_EQ(cloud.gridRows.at(i), *e.row) << i;
      ASSERT_EQ(cloud.gridCols.at(i), *e.column) << i;
      ++cells;
    }
  }
  // Each attribute was there to compare somewhere.
  EXPECT_GT(colours, 0u);
  EXPECT_GT(intensities, 0u);
  EXPECT_GT(returns, 0u);
  EXPECT_GT(cells, 0u);
}

// A .conf places an E57 file of one scan (its pose, then the line's); one of
// several scans is refused there, as the file registers them itself.
TEST(E57Points, AConfPlacesAOneScanFile) {
  const std::vector<glm::dvec3> a = patch(4, 1.0);
  test::E57Spec one;
  one.scans.push_back(cartesianScan(a));
  one.scans[0].translation = glm::dvec3(1.0, 2.0, 3.0);
  one.scans[0].rotation = glm::dquat(1.0, 0.0, 0.0, 0.0);
  written("conf_one.e57", one);
  const std::string conf = scratch("one.conf");
  std::ofstream(conf) << "bmesh conf_one.e57 0 0 100 0 0 0 1\n";
  const PointCloud placed = load(conf);
  ASSERT_EQ(placed.size(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_LT(glm::length(placed.world(i) - (a[i] + glm::dvec3(1.0, 2.0, 103.0))), 1e-5) << i;
  }
  test::E57Spec two = one;
  two.scans.push_back(cartesianScan(a));
  written("conf_two.e57", two);
  const std::string conf2 = scratch("two.conf");
  std::ofstream(conf2) << "bmesh conf_two.e57 0 0 0 0 0 0 1\n";
  const std::string e = loadError(conf2);
  EXPECT_NE(e.find("holds 2 scans"), std::string::npos) << e;
}

// --- the programs on an E57 file (GL: ctest e57_render) ----------------------

// pass one of the bunny fills a good part of the frame (the normal effect
// draws on white); a two-frame turntable writes both frames.
TEST(E57Render, RenderAndTurntableDrawTheBunny) {
  SHARED_E57_OR_SKIP(path, "bunnyDouble.e57");
  // Its own folder: ctest runs e57_points beside it, whose first scratch()
  // empties e57_points/.
  const std::string out = test::scratchDir("e57_render");
  const std::string png = out + "/bunny-normal.png";
  const test::ProcessResult r =
      batch({"render", path, "--effect", "normal", "-o", png, "--width", "96", "--height", "96"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const cv::Mat image = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << png;
  int drawn = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b c = image.at<cv::Vec3b>(y, x);
      if (c[0] < 240 || c[1] < 240 || c[2] < 240) ++drawn;
    }
  }
  EXPECT_GT(drawn, image.rows * image.cols / 5) << "the bunny covers a fifth of the frame or more";
  const std::string dir = out + "/turntable";
  const test::ProcessResult t =
      batch({"turntable", path, "-o", dir, "--frames", "2", "--width", "64", "--height", "64"});
  ASSERT_EQ(t.exitCode, 0) << t.err;
  std::size_t frames = 0;
  for (const auto& entry : fs::directory_iterator(dir))
    frames += entry.path().extension() == ".png" ? 1 : 0;
  EXPECT_EQ(frames, 2u);
}
