// Seeds of the e57 fuzz target (e57_seeds.h): a few dozen points each, so
// that libFuzzer's mutations stay fast.
#include "e57_seeds.h"

#include <cmath>
#include <cstdint>

#include "e57_writer.h"

namespace pbpr::fuzz {
namespace {

using namespace pbpr::test;

std::vector<glm::dvec3> points(std::size_t n, double shift) {
  std::vector<glm::dvec3> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i);
    p[i] = {std::cos(t) + shift, std::sin(t), 0.1 * t};
  }
  return p;
}

std::vector<std::int64_t> ramp(std::size_t n, std::int64_t minimum, std::int64_t maximum) {
  std::vector<std::int64_t> v(n);
  for (std::size_t i = 0; i < n; ++i)
    v[i] = minimum + static_cast<std::int64_t>(i) % (maximum - minimum + 1);
  return v;
}

SeedFile seed(const std::string& name, const E57Spec& spec) {
  return {name, e57Bytes(spec)};
}

E57Scan cartesianDouble(std::size_t n) {
  E57Scan scan;
  scan.name = "double";
  scan.fields = e57CartesianFields(points(n, 0.0));
  return scan;
}

// Single-precision coordinates with colour, intensity and invalid states.
E57Scan singleWithAttributes(std::size_t n) {
  E57Scan scan;
  scan.name = "single";
  scan.sensorVendor = "vendor";
  scan.sensorModel = "model";
  const std::vector<glm::dvec3> p = points(n, 1.0);
  std::vector<double> x(n), y(n), z(n), intensity(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = p[i].x;
    y[i] = p[i].y;
    z[i] = p[i].z;
    intensity[i] = 0.01 * static_cast<double>(i);
  }
  scan.fields = {e57Single("cartesianX", x),
                 e57Single("cartesianY", y),
                 e57Single("cartesianZ", z),
                 e57Integer("cartesianInvalidState", ramp(n, 0, 2), 0, 2),
                 e57Scaled("intensity", intensity, 0.01, 0.0, 0, 1000),
                 e57Integer("colorRed", ramp(n, 0, 255), 0, 255),
                 e57Integer("colorGreen", ramp(n, 10, 200), 0, 255),
                 e57Integer("colorBlue", ramp(n, 0, 7), 0, 255)};
  scan.intensityLimits = E57Limits{0.0, 10.0, false};
  scan.colorLimits = E57Limits{0.0, 255.0, true};
  return scan;
}

// Spherical ScaledInteger coordinates on a grid, with a pose.
E57Scan sphericalGrid(std::size_t rows, std::size_t columns) {
  E57Scan scan;
  scan.name = "spherical";
  scan.rotation = glm::normalize(glm::dquat(0.9, 0.1, 0.3, 0.2));
  scan.translation = glm::dvec3(5.0, -3.0, 1.5);
  std::vector<double> range, azimuth, elevation;
  std::vector<std::int64_t> row, column;
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < columns; ++c) {
      range.push_back(2.0 + 0.001 * static_cast<double>(r * columns + c));
      azimuth.push_back(-3.0 + 0.1 * static_cast<double>(c));
      elevation.push_back(-1.0 + 0.1 * static_cast<double>(r));
      row.push_back(static_cast<std::int64_t>(r));
      column.push_back(static_cast<std::int64_t>(c));
    }
  scan.fields = {e57Scaled("sphericalRange", range, 0.001, 0.0, 0, 100000),
                 e57Scaled("sphericalAzimuth", azimuth, 0.0001, 0.0, -31416, 31416),
                 e57Scaled("sphericalElevation", elevation, 0.0001, 0.0, -15708, 15708),
                 e57Integer("rowIndex", row, 0, static_cast<std::int64_t>(rows) - 1),
                 e57Integer("columnIndex", column, 0, static_cast<std::int64_t>(columns) - 1),
                 e57Integer("returnIndex", std::vector<std::int64_t>(range.size(), 0), 0, 0)};
  return scan;
}

}  // namespace

std::vector<SeedFile> e57Seeds() {
  std::vector<SeedFile> seeds;
  E57Spec one;
  one.scans = {cartesianDouble(40)};
  seeds.push_back(seed("cartesian_double.e57", one));
  E57Spec attributes;
  attributes.scans = {singleWithAttributes(60)};
  seeds.push_back(seed("single_colour_intensity.e57", attributes));
  E57Spec grid;
  grid.scans = {sphericalGrid(6, 8)};
  seeds.push_back(seed("spherical_grid.e57", grid));
  E57Spec packets;
  packets.scans = {singleWithAttributes(50)};
  packets.scans[0].maxPacketBytes = 128;
  seeds.push_back(seed("small_packets.e57", packets));
  E57Spec several;
  several.scans = {cartesianDouble(20), sphericalGrid(3, 4), singleWithAttributes(10)};
  several.scans[0].rotation = glm::dquat(0.0, 0.0, 0.0, 1.0);
  seeds.push_back(seed("three_scans.e57", several));
  E57Spec zero;
  zero.scans = {cartesianDouble(0)};
  seeds.push_back(seed("zero_points.e57", zero));
  seeds.push_back(seed("no_scans.e57", E57Spec{}));
  return seeds;
}

std::vector<std::string> e57Tokens() {
  return {"ASTM-E57",
          "e57Root",
          "data3D",
          "vectorChild",
          "points",
          "prototype",
          "codecs",
          "pose",
          "rotation",
          "translation",
          "cartesianBounds",
          "indexBounds",
          "intensityLimits",
          "colorLimits",
          "type=\"Structure\"",
          "type=\"Vector\"",
          "type=\"CompressedVector\"",
          "type=\"Float\"",
          "type=\"Integer\"",
          "type=\"ScaledInteger\"",
          "type=\"String\"",
          "precision=\"single\"",
          "fileOffset=\"",
          "recordCount=\"",
          "minimum=\"",
          "maximum=\"",
          "scale=\"",
          "offset=\"",
          "cartesianX",
          "cartesianInvalidState",
          "sphericalRange",
          "sphericalAzimuth",
          "sphericalElevation",
          "sphericalInvalidState",
          "intensity",
          "colorRed",
          "rowIndex",
          "columnIndex",
          "returnIndex",
          "rowMaximum",
          "columnMaximum",
          "<![CDATA[",
          "]]>",
          "9223372036854775807",
          "-9223372036854775808",
          "1e308",
          std::string("\x01\x00", 2),
          std::string("\x00\x00", 2),
          std::string("\x02\x00", 2),
          "\xff\xff"};
}

}  // namespace pbpr::fuzz
