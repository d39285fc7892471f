// pbpr-microbench's E57 rows: the file layer (libpbpr/src/io/formats/e57/)
// decoding files written by tools/e57_writer into a temporary folder
// (removed at exit), in records per second on one core: double-precision
// cartesian coordinates (the common case, 24 bytes a point), and bit-packed
// ScaledInteger coordinates with colour and intensity (9 bytes a point);
// and the CRC-32C of a page's 1020 bytes, by the instruction and by the
// table, in bytes per second. The file is in the page cache after the
// first iteration, so the rows time decoding, not the disk.
//
//   build/bench/pbpr-microbench --benchmark_filter=E57

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "e57_writer.h"
#include "io/formats/e57/e57_file.h"
#include "io/formats/e57/e57_pages.h"

namespace {

namespace e57 = pbpr::io::e57;
namespace fs = std::filesystem;

// A temporary folder of this process's own, removed at exit.
class BenchFolder {
 public:
  BenchFolder()
      : path_(fs::temp_directory_path() / ("pbpr-e57-bench-" + std::to_string(::getpid()))) {
    fs::create_directories(path_);
  }
  ~BenchFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

const BenchFolder& folder() {
  static const BenchFolder f;
  return f;
}

glm::dvec3 surfacePoint(std::uint64_t i) {
  const double u = static_cast<double>(i % 1500) * 0.05 - 37.5;
  const double v = static_cast<double>(i / 1500) * 0.05 - 37.5;
  return {u, v, 2.0 * std::sin(u / 7.0) * std::cos(v / 11.0)};
}

constexpr std::uint64_t kDoublePoints = 2000000;
constexpr std::size_t kScaledPoints = 1000000;

const std::string& doubleFile() {
  static const std::string path = [] {
    const std::string p = folder().file("cartesian_double.e57");
    pbpr::test::writeE57Cartesian(p, kDoublePoints, surfacePoint);
    return p;
  }();
  return path;
}

const std::string& scaledFile() {
  static const std::string path = [] {
    using namespace pbpr::test;
    std::vector<double> x(kScaledPoints), y(kScaledPoints), z(kScaledPoints);
    std::vector<std::int64_t> red(kScaledPoints), intensity(kScaledPoints);
    for (std::size_t i = 0; i < kScaledPoints; ++i) {
      const glm::dvec3 p = surfacePoint(i);
      x[i] = p.x;
      y[i] = p.y;
      z[i] = p.z;
      red[i] = static_cast<std::int64_t>(i % 256);
      intensity[i] = static_cast<std::int64_t>(i % 4096);
    }
    E57Scan scan;
    scan.fields = {e57Scaled("cartesianX", x, 0.0001, 0.0, -400000, 400000),
                   e57Scaled("cartesianY", y, 0.0001, 0.0, -400000, 400000),
                   e57Scaled("cartesianZ", z, 0.0001, 0.0, -400000, 400000),
                   e57Integer("colorRed", red, 0, 255),
                   e57Integer("colorGreen", red, 0, 255),
                   e57Integer("colorBlue", red, 0, 255),
                   e57Integer("intensity", intensity, 0, 4095)};
    E57Spec spec;
    spec.scans.push_back(scan);
    const std::string p = folder().file("scaled_colour.e57");
    writeE57(p, spec);
    return p;
  }();
  return path;
}

void decodeEveryRecord(benchmark::State& state, const std::string& path) {
  std::uint64_t records = 0;
  for (auto _ : state) {
    const e57::File file(path);
    double sum = 0.0;
    file.readRecords(0, [&](const e57::RecordBlock& block) {
      sum += block.values[0][block.count - 1];
      records += block.count;
    });
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(records));
}

void BM_E57DecodeCartesianDouble(benchmark::State& state) {
  decodeEveryRecord(state, doubleFile());
}
BENCHMARK(BM_E57DecodeCartesianDouble)->Unit(benchmark::kMillisecond);

void BM_E57DecodeScaledIntegerColour(benchmark::State& state) {
  decodeEveryRecord(state, scaledFile());
}
BENCHMARK(BM_E57DecodeScaledIntegerColour)->Unit(benchmark::kMillisecond);

template <std::uint32_t (*Crc)(const void*, std::size_t)>
void crcOfPages(benchmark::State& state) {
  std::vector<std::uint8_t> page(e57::kPagePayload);
  for (std::size_t i = 0; i < page.size(); ++i) page[i] = static_cast<std::uint8_t>(i * 37 + 11);
  for (auto _ : state) benchmark::DoNotOptimize(Crc(page.data(), page.size()));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * page.size()));
}

void BM_E57Crc32cPage(benchmark::State& state) {
  crcOfPages<e57::crc32c>(state);
}
BENCHMARK(BM_E57Crc32cPage);
void BM_E57Crc32cPageByTable(benchmark::State& state) {
  crcOfPages<e57::crc32cByTable>(state);
}
BENCHMARK(BM_E57Crc32cPageByTable);

}  // namespace
