// pbpr_write_las: writes a large LAS file with pbpr_las_writer, to time
// loading it (`pbpr-batch info`) from the command line; not a test.
//
//   build/tools/las_writer/pbpr_write_las POINTS FILE.las [FORMAT]
//
// The points: a wavy surface over 2 km x 2 km of UTM (x 500 km, y 5,400 km,
// millimetre scale), with intensity, returns, classes, GPS time and 16-bit
// colour as the format has them.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "las_writer.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s POINTS FILE.las [FORMAT (default 3)]\n", argv[0]);
    return 2;
  }
  const std::uint64_t count = std::strtoull(argv[1], nullptr, 10);
  pbpr::test::LasSpec spec;
  spec.pointFormat = argc > 3 ? std::atoi(argv[3]) : 3;
  spec.versionMinor = spec.pointFormat >= 6 ? 4 : 2;
  spec.offset = glm::dvec3(500000.0, 5400000.0, 0.0);
  const auto side = static_cast<std::uint64_t>(std::ceil(std::sqrt(static_cast<double>(count))));
  const double step = 2000.0 / static_cast<double>(side);
  try {
    const std::uint64_t bytes = pbpr::test::writeLas(argv[2], spec, count, [&](std::uint64_t i) {
      pbpr::test::LasPoint p;
      const double u = static_cast<double>(i % side) * step;
      const double v = static_cast<double>(i / side) * step;
      p.xyz = spec.offset + glm::dvec3(u, v, 100.0 + 5.0 * std::sin(u / 50.0) * std::cos(v / 70.0));
      p.intensity = static_cast<std::uint16_t>(i * 2654435761u >> 16);
      p.returnNumber = static_cast<std::uint8_t>(1 + i % 3);
      p.numberOfReturns = 3;
      p.classification = static_cast<std::uint8_t>(i % 7 == 0 ? 6 : 2);
      p.gpsTime = 300000.0 + 1e-5 * static_cast<double>(i);
      p.rgb = glm::u16vec3(static_cast<std::uint16_t>(u * 30), static_cast<std::uint16_t>(v * 30),
                           40000);
      return p;
    });
    std::printf("%s: %llu points, format %d, %.0f MB\n", argv[2],
                static_cast<unsigned long long>(count), spec.pointFormat,
                static_cast<double>(bytes) / 1e6);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pbpr_write_las: %s\n", e.what());
    return 1;
  }
  return 0;
}
