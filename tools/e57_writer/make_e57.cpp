// pbpr_make_e57: writes an E57 file with pbpr_e57_writer from the command
// line; not a test.
//
//   build/tools/e57_writer/pbpr_make_e57 POINTS FILE.e57
//
// One scan of POINTS double-precision cartesian points (the case the load
// benchmark times): a wavy surface 100 m x 100 m around the scanner.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "e57_writer.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s POINTS FILE.e57\n", argv[0]);
    return 2;
  }
  char* end = nullptr;
  const std::uint64_t count = std::strtoull(argv[1], &end, 10);
  if (end == argv[1] || *end != '\0') {
    std::fprintf(stderr, "%s: POINTS must be a whole number, not '%s'\n", argv[0], argv[1]);
    return 2;
  }
  const auto side = static_cast<std::uint64_t>(std::ceil(std::sqrt(static_cast<double>(count))));
  const double step = 100.0 / static_cast<double>(std::max<std::uint64_t>(side, 1));
  try {
    const std::uint64_t bytes = pbpr::test::writeE57Cartesian(argv[2], count, [&](std::uint64_t i) {
      const double u = static_cast<double>(i % side) * step - 50.0;
      const double v = static_cast<double>(i / side) * step - 50.0;
      return glm::dvec3(u, v, 2.0 * std::sin(u / 7.0) * std::cos(v / 11.0) - 1.5);
    });
    std::printf("%s: %llu points, double cartesian, %.0f MB\n", argv[2],
                static_cast<unsigned long long>(count), static_cast<double>(bytes) / 1e6);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pbpr_make_e57: %s\n", e.what());
    return 1;
  }
  return 0;
}
