// The LAS reader: every file of the real data (laspy's test files: counts and
// bounds against their headers, colour and intensity where the format has
// them), every point format 0 to 10 written here from
// known points, geo-referenced coordinates to the millimetre, colour depth,
// waveform formats, the per-point LiDAR arrays through keep() and append().
#include <gtest/gtest.h>
#include <pbpr/error.h>
#include <pbpr/io.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include "image_compare.h"
#include "las_writer.h"

using namespace pbpr;
namespace fs = std::filesystem;

namespace {

std::string write(const std::string& name, const std::string& bytes) {
  return test::writeScratchFile("las", name, bytes);
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

PointCloud loadLas(const std::string& path, LoadReport* report = nullptr,
                   std::vector<std::string>* stages = nullptr) {
  LoadOptions options;
  options.computeSamplingInterval = false;
  if (stages != nullptr)
    options.progress = [stages](const LoadProgress& p) { stages->push_back(p.stage); };
  return loadInputs({path}, options, report);
}

bool hasStage(const std::vector<std::string>& stages, const std::string& stage) {
  return std::find(stages.begin(), stages.end(), stage) != stages.end();
}

std::string errorOf(const std::string& path) {
  try {
    loadLas(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// Points on a tilted plane with every attribute varying, reproducibly.
test::LasPoint knownPoint(std::uint64_t i, const glm::dvec3& base = glm::dvec3(0.0)) {
  test::LasPoint p;
  const double u = static_cast<double>(i % 101), v = static_cast<double>(i / 101);
  p.xyz = base + glm::dvec3(0.25 * u, 0.125 * v, 0.01 * u + 0.02 * v);
  p.intensity = static_cast<std::uint16_t>(i * 37 % 65536);
  p.returnNumber = static_cast<std::uint8_t>(1 + i % 5);
  p.numberOfReturns = 5;
  p.classification = static_cast<std::uint8_t>(i % 19);
  p.gpsTime = 1000.0 + 0.001 * static_cast<double>(i);
  p.rgb = glm::u16vec3(static_cast<std::uint16_t>(i * 257 % 65536), 65535, 0);
  return p;
}

std::vector<test::LasPoint> knownPoints(std::size_t n, const glm::dvec3& base = glm::dvec3(0.0)) {
  std::vector<test::LasPoint> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(knownPoint(i, base));
  return out;
}

// The largest coordinate difference between the cloud's points (world
// coordinates, in double) and the points written.
double worstError(const PointCloud& c, const std::vector<test::LasPoint>& points) {
  double worst = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const glm::dvec3 d = glm::abs(c.world(i) - points[i].xyz);
    worst = std::max({worst, d.x, d.y, d.z});
  }
  return worst;
}

struct RealFile {
  const char* name;
  int versionMinor;
  int pointFormat;
  std::size_t points;
  bool color;
};

// From the public headers (data/las/README.md).
const RealFile kRealFiles[] = {
    {"simple.las", 2, 3, 1065, true},     {"autzen.las", 2, 1, 106, false},
    {"extrabytes.las", 4, 3, 1065, true}, {"simple1_4.las", 4, 7, 22600, true},
    {"test1_4.las", 4, 6, 1000, false},   {"1_4_w_evlr.las", 4, 6, 1000, false},
};

std::string realFile(const char* name) {
  const std::string dir = test::dataDir();
  if (dir.empty()) return {};
  const fs::path p = fs::path(dir) / "las" / name;
  return fs::exists(p) ? p.string() : std::string();
}

#define REAL_LAS_OR_SKIP(var, name)       \
  const std::string var = realFile(name); \
  if (var.empty()) GTEST_SKIP() << "real LAS data not found (PBPR_DATA_DIR=" PBPR_TEST_DATA_DIR ")";

// The header's min and max (doubles at 179: max x, min x, max y, ...).
void headerBounds(const std::string& bytes, glm::dvec3& lo, glm::dvec3& hi) {
  double v[6];
  std::memcpy(v, bytes.data() + 179, sizeof v);
  hi = {v[0], v[2], v[4]};
  lo = {v[1], v[3], v[5]};
}

}  // namespace

TEST(Las, EveryRealFileMatchesItsHeader) {
  REAL_LAS_OR_SKIP(first, kRealFiles[0].name);
  for (const RealFile& f : kRealFiles) {
    SCOPED_TRACE(f.name);
    const std::string path = realFile(f.name);
    ASSERT_FALSE(path.empty());
    LoadReport report;
    const PointCloud cloud = loadLas(path, &report);
    EXPECT_EQ(cloud.size(), f.points);
    ASSERT_EQ(report.inputs.size(), 1u);
    EXPECT_EQ(report.inputs[0].reader, "LAS 1." + std::to_string(f.versionMinor));
    const std::map<std::string, std::string>& las = report.inputs[0].metadata;
    ASSERT_EQ(las.count("las.version"), 1u);
    EXPECT_EQ(las.at("las.point_format"), std::to_string(f.pointFormat));
    EXPECT_EQ(las.at("las.version"), "1." + std::to_string(f.versionMinor));
    EXPECT_EQ(las.at("las.header_points"), std::to_string(f.points));
    EXPECT_EQ(cloud.hasColor(), f.color);
    EXPECT_TRUE(cloud.hasIntensity());  // every format has it
    EXPECT_TRUE(cloud.hasClassification());
    EXPECT_TRUE(cloud.hasReturnNumber());
    EXPECT_TRUE(cloud.hasGpsTime());  // formats 1, 3, 6, 7 all carry it
    EXPECT_EQ(cloud.gpsTimes.size(), cloud.size());
    // Bounds in the file's coordinates: the header's, to half a scale step
    // (plus what the float offsets from the origin round to).
    glm::dvec3 lo, hi;
    headerBounds(readAll(path), lo, hi);
    const Bounds b = cloud.bounds();
    glm::dvec3 scale(0.0);
    std::istringstream(las.at("las.scale")) >> scale.x >> scale.y >> scale.z;
    EXPECT_GT(scale.x, 0.0);
    const glm::dvec3 tolerance = 0.5 * scale + 1e-4;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(cloud.origin[k] + b.min[k], lo[k], tolerance[k]) << "axis " << k;
      EXPECT_NEAR(cloud.origin[k] + b.max[k], hi[k], tolerance[k]) << "axis " << k;
    }
  }
}

TEST(Las, RealFilesAttributes) {
  REAL_LAS_OR_SKIP(simple, "simple.las");
  const PointCloud s = loadLas(simple);
  // simple.las stores 8-bit colour (39..249) in its 16-bit channels: kept as is.
  std::uint8_t lo = 255, hi = 0;
  for (const glm::u8vec3& c : s.colors) {
    lo = std::min({lo, c.r, c.g, c.b});
    hi = std::max({hi, c.r, c.g, c.b});
  }
  EXPECT_EQ(lo, 39);
  EXPECT_EQ(hi, 249);
  float imax = 0.0f;
  for (float v : s.intensities) imax = std::max(imax, v);
  EXPECT_EQ(imax, 254.0f);  // LAS's uint16 intensity, its value kept
  int returns[8] = {};
  for (std::uint8_t r : s.returnNumbers) ++returns[std::min<int>(r, 7)];
  EXPECT_EQ(returns[1], 925);  // the header's points by return: 925 114 21 5
  EXPECT_EQ(returns[2], 114);
  EXPECT_EQ(returns[3], 21);
  EXPECT_EQ(returns[4], 5);
  for (std::uint8_t c : s.classifications) EXPECT_TRUE(c == 1 || c == 2);

  // The same points with 27 extra bytes a record, and LAS 1.4's header.
  const PointCloud extra = loadLas(realFile("extrabytes.las"));
  EXPECT_EQ(extra.positions, s.positions);
  EXPECT_EQ(extra.colors, s.colors);
  EXPECT_EQ(extra.intensities, s.intensities);
  EXPECT_EQ(extra.gpsTimes, s.gpsTimes);

  // 16-bit colour (6656..65024) scaled to 8 bits.
  const PointCloud wide = loadLas(realFile("simple1_4.las"));
  hi = 0;
  for (const glm::u8vec3& c : wide.colors) hi = std::max({hi, c.r, c.g, c.b});
  EXPECT_EQ(hi, 253);  // 65024 * 255 / 65535

  // EVLRs after the points change nothing (the header's bounds differ in
  // their last digits, and with them the origin: compare world coordinates).
  const PointCloud plain = loadLas(realFile("test1_4.las"));
  const PointCloud evlr = loadLas(realFile("1_4_w_evlr.las"));
  ASSERT_EQ(plain.size(), evlr.size());
  for (std::size_t i = 0; i < plain.size(); ++i) {
    const glm::dvec3 d = glm::abs(plain.world(i) - evlr.world(i));
    ASSERT_LT(std::max({d.x, d.y, d.z}), 1e-4) << i;
  }
  EXPECT_EQ(plain.gpsTimes, evlr.gpsTimes);
}

TEST(Las, GeoReferencedRealFileKeepsItsMicrometres) {
  REAL_LAS_OR_SKIP(path, "test1_4.las");
  // x about 1.69 million with steps of 1.16 micrometres: recompute each
  // point from its record and compare in double.
  const std::string bytes = readAll(path);
  std::uint32_t offset;
  std::uint16_t stride;
  std::memcpy(&offset, bytes.data() + 96, 4);
  std::memcpy(&stride, bytes.data() + 105, 2);
  glm::dvec3 scale, shift;
  std::memcpy(&scale, bytes.data() + 131, 24);
  std::memcpy(&shift, bytes.data() + 155, 24);
  const PointCloud cloud = loadLas(path);
  ASSERT_EQ(cloud.size(), 1000u);
  EXPECT_GT(cloud.origin.x, 1e6);  // the cloud is stored relative to an origin near it
  double worst = 0.0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    std::int32_t X[3];
    std::memcpy(X, bytes.data() + offset + i * stride, 12);
    const glm::dvec3 expected = glm::dvec3(X[0], X[1], X[2]) * scale + shift;
    const glm::dvec3 d = glm::abs(cloud.world(i) - expected);
    worst = std::max({worst, d.x, d.y, d.z});
  }
  EXPECT_LT(worst, 2e-5) << "float offsets of a few hundred metres: tens of micrometres";
}

TEST(Las, EveryPointFormatAndVersionReadsItsKnownPoints) {
  for (int format = 0; format <= 10; ++format) {
    for (int minor : {0, 2, 3, 4}) {
      if (format >= 6 && minor < 4) continue;  // formats 6 to 10 are LAS 1.4's
      SCOPED_TRACE("format " + std::to_string(format) + ", LAS 1." + std::to_string(minor));
      test::LasSpec spec;
      spec.versionMinor = minor;
      spec.pointFormat = format;
      spec.scale = glm::dvec3(0.001, 0.001, 0.0001);
      spec.extraBytes = format % 3 == 0 ? 5 : 0;
      spec.vlrs = 2;
      spec.evlrs = minor == 4 ? 1 : 0;
      const std::vector<test::LasPoint> points = knownPoints(500);
      const std::string path =
          write("f" + std::to_string(format) + "_v" + std::to_string(minor) + ".las",
                test::lasBytes(spec, points));
      LoadReport report;
      const PointCloud c = loadLas(path, &report);
      ASSERT_EQ(c.size(), points.size());
      const bool rgb =
          format == 2 || format == 3 || format == 5 || format == 7 || format == 8 || format == 10;
      const bool gps = format != 0 && format != 2;
      const bool waveform = format == 4 || format == 5 || format == 9 || format == 10;
      EXPECT_EQ(c.hasColor(), rgb);
      EXPECT_EQ(c.hasGpsTime(), gps);
      EXPECT_EQ(report.warnings.size(), waveform ? 1u : 0u);
      EXPECT_EQ(report.inputs[0].metadata.at("las.extra_bytes"), std::to_string(spec.extraBytes));
      EXPECT_EQ(report.inputs[0].metadata.at("las.vlrs"), "2");
      EXPECT_LT(worstError(c, points), 1e-3);
      for (std::size_t i = 0; i < points.size(); ++i) {
        const test::LasPoint& p = points[i];
        ASSERT_EQ(c.intensities[i], static_cast<float>(p.intensity));
        ASSERT_EQ(c.returnNumbers[i], p.returnNumber);
        // Formats 0 to 5 have 5 bits of class.
        ASSERT_EQ(c.classifications[i], format < 6 ? p.classification & 0x1f : p.classification);
        if (gps) {
          ASSERT_EQ(c.gpsTimes[i], p.gpsTime);
        }
        if (rgb) {
          // 16-bit colour (the green channel is 65535) scaled to 8 bits.
          ASSERT_EQ(c.colors[i].g, 255);
          ASSERT_EQ(c.colors[i].b, 0);
          ASSERT_EQ(c.colors[i].r, (p.rgb.r * 255u + 32767u) / 65535u);
        }
      }
    }
  }
}

namespace {

// Points around `base` in UTM-sized coordinates, written as LAS and read back,
// with the stages the load went through.
struct GeoRead {
  std::vector<test::LasPoint> points;
  PointCloud cloud;
  std::vector<std::string> stages;
};

GeoRead readGeo(const std::string& name, const glm::dvec3& offset, const glm::dvec3& base,
                std::size_t n, bool zeroHeaderBounds) {
  test::LasSpec spec;
  spec.pointFormat = 1;
  spec.offset = offset;
  GeoRead r;
  r.points = knownPoints(n, base);
  std::string bytes = test::lasBytes(spec, r.points);
  if (zeroHeaderBounds) std::memset(&bytes[179], 0, 48);
  r.cloud = loadLas(write(name, bytes), nullptr, &r.stages);
  return r;
}

}  // namespace

TEST(Las, UtmCoordinatesKeepTheirMillimetres) {
  // A mobile-mapping strip in UTM: x 500 km, y 5,400 km, millimetre scale.
  const GeoRead r = readGeo("utm.las", glm::dvec3(500000.0, 5400000.0, 0.0),
                            glm::dvec3(512345.678, 5412345.678, 321.5), 5000, false);
  ASSERT_EQ(r.cloud.size(), r.points.size());
  EXPECT_GT(glm::length(r.cloud.origin), 5e6);
  EXPECT_LT(worstError(r.cloud, r.points), 1e-4) << "the millimetre is lost";
  // The first pass was read relative to the header's centre: no second one.
  EXPECT_FALSE(hasStage(r.stages, "re-reading"));
  EXPECT_TRUE(hasStage(r.stages, "reading"));
  EXPECT_LT(glm::length(glm::dvec3(r.cloud.bounds().centre())), 1.0);
}

TEST(Las, HeaderBoundsThatLieDoNotCostPrecision) {
  // A writer that left the header's bounds at 0: the origin comes from the
  // points themselves (a second pass), not from the header.
  const GeoRead r = readGeo("zero_bounds.las", glm::dvec3(4000000.0, 250000.0, 0.0),
                            glm::dvec3(4000000.0, 250000.0, 10.0), 300, true);
  EXPECT_TRUE(hasStage(r.stages, "re-reading"));
  EXPECT_LT(worstError(r.cloud, r.points), 1e-4);
}

TEST(Las, EightBitColourInSixteenBitChannelsIsKept) {
  test::LasSpec spec;
  spec.pointFormat = 2;
  std::vector<test::LasPoint> points = knownPoints(200);
  for (std::size_t i = 0; i < points.size(); ++i)
    points[i].rgb = glm::u16vec3(i % 256, 255 - i % 256, 128);
  const PointCloud narrow = loadLas(write("rgb8.las", test::lasBytes(spec, points)));
  for (std::size_t i = 0; i < points.size(); ++i) {
    ASSERT_EQ(narrow.colors[i], glm::u8vec3(i % 256, 255 - i % 256, 128)) << i;
  }
  // One value above 255, late in the file, makes the whole file 16-bit:
  // the colours read before it are rescaled too.
  points.back().rgb = glm::u16vec3(65535, 0, 0);
  const PointCloud wide = loadLas(write("rgb16_late.las", test::lasBytes(spec, points)));
  EXPECT_EQ(wide.colors.back(), glm::u8vec3(255, 0, 0));
  EXPECT_EQ(wide.colors[100], glm::u8vec3(0, 1, 0));  // 100, 155, 128 of 65535
}

TEST(Las, NonFinitePointsAreDroppedAndCounted) {
  // An x scale so large that X = 2 overflows a double: those points are
  // not finite; X = 0 stays at 0.
  test::LasSpec spec;
  spec.pointFormat = 0;
  spec.scale = glm::dvec3(1.0);
  std::vector<test::LasPoint> points = knownPoints(10);
  for (std::size_t i = 0; i < points.size(); ++i)
    points[i].xyz = glm::dvec3(i % 2 ? 2.0 : 0.0, static_cast<double>(i), 0.0);
  std::string bytes = test::lasBytes(spec, points);
  const double huge = 1e308;
  std::memcpy(&bytes[131], &huge, 8);
  LoadReport report;
  const PointCloud c = loadLas(write("overflow.las", bytes), &report);
  EXPECT_EQ(c.size(), 5u);
  EXPECT_EQ(report.inputs[0].droppedNonFinite, 5u);
}

TEST(Las, CompressionBitsGoToTheLazReaderAndPlainRecordsToTheLasOne) {
  test::LasSpec spec;
  spec.formatByteFlags = 0x80;
  const std::string bytes = test::lasBytes(spec, knownPoints(10));
  // Compression bits without the laszip VLR that says how: LAZ's error.
  for (const char* name : {"flagged.las", "flagged.LAZ"}) {
    const std::string e = errorOf(write(name, bytes));
    EXPECT_NE(e.find(name), std::string::npos) << e;
    EXPECT_NE(e.find("laszip VLR"), std::string::npos) << e;
  }
  // Plain LAS named .laz is read as LAS, with a warning.
  spec.formatByteFlags = 0;
  LoadReport report;
  const PointCloud c = loadLas(write("plain.laz", test::lasBytes(spec, knownPoints(10))), &report);
  EXPECT_EQ(c.size(), 10u);
  ASSERT_FALSE(report.warnings.empty());
  EXPECT_NE(report.warnings[0].find("read as las"), std::string::npos) << report.warnings[0];
}

TEST(Las, AConfPlacesALasScanWithItsAttributes) {
  test::LasSpec spec;
  spec.pointFormat = 3;
  write("placed.las", test::lasBytes(spec, knownPoints(50)));
  // Moved by (10, 0, 0), no rotation.
  const std::string conf = write("placed.conf", "bmesh placed.las 10 0 0 0 0 0 1\n");
  const PointCloud c = loadLas(conf);
  ASSERT_EQ(c.size(), 50u);
  EXPECT_NEAR(c.world(0).x, 10.0, 1e-6);
  EXPECT_TRUE(c.hasGpsTime());
  EXPECT_TRUE(c.hasClassification());
  EXPECT_EQ(c.classifications[7], 7);
  EXPECT_EQ(c.gpsTimes[7], knownPoint(7).gpsTime);
}
