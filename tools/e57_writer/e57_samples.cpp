// e57EveryKindSpec: four scans that between them hold every field kind,
// coordinate system, invalid state, limit and index the reader handles.
#include <cmath>

#include "e57_writer.h"

namespace pbpr::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A fixed sequence of numbers in [0, 1): the same file on every run.
double unit(std::uint64_t i, std::uint64_t salt) {
  std::uint64_t z = i * 0x9E3779B97F4A7C15ull + salt;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return static_cast<double>((z ^ (z >> 31)) >> 11) / 9007199254740992.0;
}

glm::dquat aboutAxis(double degrees, const glm::dvec3& axis) {
  return glm::angleAxis(degrees * kPi / 180.0, glm::normalize(axis));
}

// Points on a sphere of radius 2 (metres), some of them invalid.
E57Scan cartesianDoubleScan(std::size_t n) {
  std::vector<glm::dvec3> points;
  std::vector<std::int64_t> invalid, red, green, blue, returns;
  std::vector<double> intensity;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * unit(i, 1), b = std::acos(2.0 * unit(i, 2) - 1.0);
    points.emplace_back(2.0 * std::sin(b) * std::cos(a), 2.0 * std::sin(b) * std::sin(a),
                        2.0 * std::cos(b));
    invalid.push_back(i % 17 == 5 ? 1 : i % 23 == 7 ? 2 : 0);
    intensity.push_back(std::round(unit(i, 3) * 4095.0) / 4095.0);
    red.push_back(static_cast<std::int64_t>(i % 256));
    green.push_back(static_cast<std::int64_t>((i * 7) % 256));
    blue.push_back(static_cast<std::int64_t>(255 - i % 256));
    returns.push_back(static_cast<std::int64_t>(i % 3));
  }
  E57Scan s;
  s.name = "sphere, cartesian double";
  s.description = "every record kind of a cartesian scan";
  s.sensorVendor = "pbpr";
  s.sensorModel = "e57_writer sphere";
  s.sensorSerialNumber = "SN-0001";
  s.rotation = aboutAxis(30.0, {0.0, 0.0, 1.0});
  s.translation = glm::dvec3(10.0, -5.0, 2.0);
  s.fields = e57CartesianFields(points);
  s.fields.push_back(e57Integer("cartesianInvalidState", invalid, 0, 2));
  s.fields.push_back(e57Scaled("intensity", intensity, 1.0 / 4095.0, 0.0, 0, 4095));
  s.fields.push_back(e57Integer("colorRed", red, 0, 255));
  s.fields.push_back(e57Integer("colorGreen", green, 0, 255));
  s.fields.push_back(e57Integer("colorBlue", blue, 0, 255));
  s.fields.push_back(e57Integer("returnIndex", returns, 0, 2));
  s.intensityLimits = E57Limits{0.0, 1.0, false};
  s.colorLimits = E57Limits{0.0, 255.0, true};
  return s;
}

// A scanner's grid: rows of elevation, columns of azimuth, a range each.
E57Scan sphericalScan(std::size_t n) {
  const std::size_t columns = 50, rows = std::max<std::size_t>(1, n / columns);
  std::vector<double> range, azimuth, elevation;
  std::vector<std::int64_t> invalid, row, column, intensity;
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns; ++c) {
      const std::size_t i = r * columns + c;
      range.push_back(std::round((5.0 + 20.0 * unit(i, 4)) * 1000.0) / 1000.0);
      azimuth.push_back(-kPi + 2.0 * kPi * static_cast<double>(c) / static_cast<double>(columns));
      elevation.push_back(-0.5 + 1.2 * static_cast<double>(r) / static_cast<double>(rows));
      invalid.push_back(i % 19 == 3 ? 2 : i % 29 == 11 ? 1 : 0);
      row.push_back(static_cast<std::int64_t>(r));
      column.push_back(static_cast<std::int64_t>(c));
      intensity.push_back(static_cast<std::int64_t>(unit(i, 5) * 255.0));
    }
  }
  E57Scan s;
  s.name = "room, spherical";
  s.sensorVendor = "pbpr";
  s.sensorModel = "e57_writer grid";
  s.rotation = aboutAxis(90.0, {1.0, 0.0, 0.0});
  s.translation = glm::dvec3(0.0, 3.0, 1.0);
  s.fields.push_back(e57Scaled("sphericalRange", range, 0.001, 0.0, 0, 100000));
  s.fields.push_back(e57Single("sphericalAzimuth", azimuth));
  s.fields.push_back(e57Double("sphericalElevation", elevation));
  s.fields.push_back(e57Integer("sphericalInvalidState", invalid, 0, 2));
  s.fields.push_back(e57Integer("rowIndex", row, 0, static_cast<std::int64_t>(rows) - 1));
  s.fields.push_back(e57Integer("columnIndex", column, 0, static_cast<std::int64_t>(columns) - 1));
  s.fields.push_back(e57Integer("intensity", intensity, 0, 255));
  s.intensityLimits = E57Limits{0.0, 255.0, true};
  s.recordsPerPacket = 333;  // 17-bit ranges: records cut between packets
  return s;
}

// Coordinates in three kinds at once and colour as Float in [0, 1].
E57Scan mixedCartesianScan(std::size_t n) {
  std::vector<double> x, y, red, green, blue;
  std::vector<std::int64_t> z;
  for (std::size_t i = 0; i < n; ++i) {
    x.push_back(100.0 + 0.0005 * std::round((unit(i, 6) * 2.0 - 1.0) * 1000.0));
    y.push_back(-3.0 + 6.0 * unit(i, 7));
    z.push_back(static_cast<std::int64_t>(i % 41) - 20);
    red.push_back(unit(i, 8));
    green.push_back(0.5);
    blue.push_back(1.0 - unit(i, 8));
  }
  E57Scan s;
  s.name = "mixed kinds, cartesian";
  s.fields.push_back(e57Scaled("cartesianX", x, 0.0005, 100.0, -1000, 1000));
  s.fields.push_back(e57Single("cartesianY", y));
  s.fields.push_back(e57Integer("cartesianZ", z, -20, 20));
  for (auto [name, values] :
       {std::pair{"colorRed", &red}, {"colorGreen", &green}, {"colorBlue", &blue}}) {
    E57Field f = e57Single(name, *values);
    f.floatMinimum = 0.0;
    f.floatMaximum = 1.0;
    s.fields.push_back(std::move(f));
  }
  s.colorLimits = E57Limits{0.0, 1.0, false};
  s.indexPacket = false;
  return s;
}

// Fields of one value (minimum == maximum: zero bits a record) beside
// varying ones.
E57Scan constantFieldsScan(std::size_t n) {
  std::vector<glm::dvec3> points;
  std::vector<double> intensity;
  std::vector<std::int64_t> returns;
  for (std::size_t i = 0; i < n; ++i) {
    points.emplace_back(static_cast<double>(i) * 0.01, 1.0, -2.0 + unit(i, 9));
    intensity.push_back(2.5);
    returns.push_back(1);
  }
  E57Scan s;
  s.name = "constant fields";
  s.fields = e57CartesianFields(points);
  s.fields.push_back(e57Scaled("intensity", intensity, 0.5, 1.0, 3, 3));
  s.fields.push_back(e57Integer("returnIndex", returns, 1, 1));
  s.translation = glm::dvec3(-4.0, 0.0, 0.5);
  return s;
}

}  // namespace

E57Spec e57EveryKindSpec(std::size_t records) {
  E57Spec spec;
  spec.guid = "{pbpr-every-kind}";
  spec.scans.push_back(cartesianDoubleScan(records));
  spec.scans.push_back(sphericalScan(records));
  spec.scans.push_back(mixedCartesianScan(records));
  E57Scan empty;
  empty.name = "no points";
  empty.fields = e57CartesianFields({});
  spec.scans.push_back(std::move(empty));
  spec.scans.push_back(constantFieldsScan(std::max<std::size_t>(1, records / 10)));
  return spec;
}

}  // namespace pbpr::test
