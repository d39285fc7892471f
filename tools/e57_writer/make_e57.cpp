// pbpr_make_e57: writes an E57 file with pbpr_e57_writer from the command
// line; not a test.
//
//   build/tools/e57_writer/pbpr_make_e57 POINTS FILE.e57
//   build/tools/e57_writer/pbpr_make_e57 --every-kind FILE.e57 [RECORDS [POINTS.txt]]
//   build/tools/e57_writer/pbpr_make_e57 --damaged N FILE.e57
//
// POINTS: one scan of POINTS double-precision cartesian points (the case
// the load benchmark times), a wavy surface 100 m x 100 m around the
// scanner. --every-kind: the scans of e57EveryKindSpec (RECORDS a scan,
// 5000 unless given), and in POINTS.txt its valid points as a reader should
// make them (e57ExpectedPoints): "x y z r g b" a line, pose applied, colour
// (or intensity as grey) in 0..255; scripts/e57-web-check.mjs compares an
// independent reader's output with it. --damaged: that file with damage N of
// kAllE57Damages (0 to 9, listed by --damaged without N).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "e57_damage.h"
#include "e57_writer.h"

namespace {

int usage(const char* program) {
  std::fprintf(stderr,
               "usage: %s POINTS FILE.e57\n"
               "       %s --every-kind FILE.e57 [RECORDS [POINTS.txt]]\n"
               "       %s --damaged N FILE.e57\n",
               program, program, program);
  return 2;
}

bool parseCount(const char* text, std::uint64_t& count) {
  char* end = nullptr;
  count = std::strtoull(text, &end, 10);
  return end != text && *end == '\0' && text[0] != '-';
}

std::uint64_t writeWavySurface(const std::string& path, std::uint64_t count) {
  const auto side = static_cast<std::uint64_t>(std::ceil(std::sqrt(static_cast<double>(count))));
  const double step = 100.0 / static_cast<double>(std::max<std::uint64_t>(side, 1));
  return pbpr::test::writeE57Cartesian(path, count, [&](std::uint64_t i) {
    const double u = static_cast<double>(i % side) * step - 50.0;
    const double v = static_cast<double>(i / side) * step - 50.0;
    return glm::dvec3(u, v, 2.0 * std::sin(u / 7.0) * std::cos(v / 11.0) - 1.5);
  });
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path);
}

void writeExpectedPoints(const std::string& path, const pbpr::test::E57Spec& spec) {
  std::ofstream out(path, std::ios::trunc);
  char line[160];
  for (const pbpr::test::E57ExpectedPoint& p : pbpr::test::e57ExpectedPoints(spec)) {
    int n = std::snprintf(line, sizeof line, "%.17g %.17g %.17g", p.position.x, p.position.y,
                          p.position.z);
    const std::optional<glm::dvec3> rgb = p.colour      ? p.colour
                                          : p.intensity ? std::optional(glm::dvec3(*p.intensity))
                                                        : std::nullopt;
    if (rgb) {
      const glm::dvec3 c = glm::round(*rgb * 255.0);
      std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), " %.0f %.0f %.0f", c.r,
                    c.g, c.b);
    }
    out << line << '\n';
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

void listDamages() {
  int n = 0;
  for (const pbpr::test::E57Damage d : pbpr::test::kAllE57Damages) {
    std::printf("%d %s\n", n++, pbpr::test::e57DamageName(d));
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  std::uint64_t n = 0;
  try {
    if (mode == "--every-kind" && argc >= 3 && argc <= 5 && (argc == 3 || parseCount(argv[3], n))) {
      const pbpr::test::E57Spec spec = pbpr::test::e57EveryKindSpec(argc >= 4 ? n : 5000);
      const std::string bytes = pbpr::test::e57Bytes(spec);
      writeBytes(argv[2], bytes);
      if (argc == 5) writeExpectedPoints(argv[4], spec);
      std::printf("%s: %zu scans, %zu bytes\n", argv[2], spec.scans.size(), bytes.size());
    } else if (mode == "--damaged" && argc == 2) {
      listDamages();
    } else if (mode == "--damaged" && argc == 4 && parseCount(argv[2], n) &&
               n < std::size(pbpr::test::kAllE57Damages)) {
      const pbpr::test::E57Damage damage = pbpr::test::kAllE57Damages[n];
      writeBytes(argv[3], pbpr::test::e57Damaged(
                              pbpr::test::e57Bytes(pbpr::test::e57EveryKindSpec(500)), damage));
      std::printf("%s: %s\n", argv[3], pbpr::test::e57DamageName(damage));
    } else if (argc == 3 && parseCount(argv[1], n)) {
      const std::uint64_t bytes = writeWavySurface(argv[2], n);
      std::printf("%s: %llu points, double cartesian, %.0f MB\n", argv[2],
                  static_cast<unsigned long long>(n), static_cast<double>(bytes) / 1e6);
    } else {
      return usage(argv[0]);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pbpr_make_e57: %s\n", e.what());
    return 1;
  }
  return 0;
}
