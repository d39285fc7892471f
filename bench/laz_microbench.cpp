// pbpr-microbench's LAZ rows: one chunk of 50,000 format-3 records (the
// chunk size LASzip writes) decoded and encoded by the chunk codec, in
// points per second: synthetic airborne-like records, and the first points
// of builtin:dense as the pbpr-bench load row writes them.
//
//   build/bench/pbpr-microbench --benchmark_filter=Laz

#include <pbpr/builtin.h>
#include <pbpr/point_cloud.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "io/formats/laz/laz_codec.h"

namespace {

namespace laz = pbpr::io::laz;

constexpr std::uint32_t kChunkPoints = 50000;

std::vector<laz::Item> format3Items() {
  return {{laz::ItemType::Point10, 20, 2},
          {laz::ItemType::GpsTime11, 8, 2},
          {laz::ItemType::Rgb12, 6, 2}};
}

// An airborne-like strip: scan lines across x at 1 cm steps, a rolling
// surface in z, mostly single returns, pulses 10 microseconds apart, colour
// that drifts; a seeded generator adds noise that brings the chunk near
// the 8-12 bytes per point of real format-3 LAZ.
std::vector<std::uint8_t> format3Records(std::uint32_t count) {
  std::mt19937 rng(42);
  std::vector<std::uint8_t> records(34 * static_cast<std::size_t>(count));
  for (std::uint32_t i = 0; i < count; ++i) {
    std::uint8_t* r = records.data() + 34 * static_cast<std::size_t>(i);
    const std::int32_t x =
        static_cast<std::int32_t>(i % 500) * 37 + static_cast<std::int32_t>(rng() % 60);
    const std::int32_t y =
        static_cast<std::int32_t>(i / 500) * 41 + static_cast<std::int32_t>(rng() % 60);
    const auto z =
        static_cast<std::int32_t>(30000 + 800 * std::sin(x * 1e-3) + 500 * std::cos(y * 2e-3) +
                                  static_cast<double>(rng() % 300));
    const std::uint8_t returns = rng() % 5 == 0 ? 2 : 1;
    const std::uint8_t number = returns == 2 ? static_cast<std::uint8_t>(1 + rng() % 2) : 1;
    const auto intensity = static_cast<std::uint16_t>(300 + rng() % 1000);
    const std::uint16_t source = 7;
    const double time = 3.5e5 + 1e-5 * i + 1e-9 * static_cast<double>(rng() % 100);
    const auto grey = static_cast<std::uint16_t>(256 * (100 + (x / 400) % 100) + rng() % 2000);
    std::memcpy(r, &x, 4);
    std::memcpy(r + 4, &y, 4);
    std::memcpy(r + 8, &z, 4);
    std::memcpy(r + 12, &intensity, 2);
    r[14] = static_cast<std::uint8_t>(number | (returns << 3) | ((i / 500 % 2) << 6));
    r[15] = static_cast<std::uint8_t>(rng() % 8 == 0 ? 5 : 2);
    r[16] = static_cast<std::uint8_t>(static_cast<int>(i % 500) / 25 - 10);
    r[17] = 0;
    std::memcpy(r + 18, &source, 2);
    std::memcpy(r + 20, &time, 8);
    const std::uint16_t rgb[3] = {grey, static_cast<std::uint16_t>(grey + 512),
                                  static_cast<std::uint16_t>(grey - 256)};
    std::memcpy(r + 28, rgb, 6);
  }
  return records;
}

// The first chunk of builtin:dense:2M as format-3 records at pbpr-batch
// convert's scale for it (1e-6: the cloud spans a few units), as the
// pbpr-bench load row writes it: one return, no GPS time, its colours.
std::vector<std::uint8_t> denseRecords(std::uint32_t count) {
  pbpr::DenseSurfaceOptions options;
  options.points = 2000000;
  const pbpr::PointCloud cloud = pbpr::makeDenseSurface(options);
  std::vector<std::uint8_t> records(34 * static_cast<std::size_t>(count));
  for (std::uint32_t i = 0; i < count; ++i) {
    std::uint8_t* r = records.data() + 34 * static_cast<std::size_t>(i);
    for (int c = 0; c < 3; ++c) {
      const auto v = static_cast<std::int32_t>(std::lround(cloud.positions[i][c] / 1e-6));
      std::memcpy(r + 4 * c, &v, 4);
    }
    r[14] = 1 | (1 << 3);
    for (int c = 0; c < 3 && !cloud.colors.empty(); ++c) {
      const auto v = static_cast<std::uint16_t>(cloud.colors[i][c] * 257);
      std::memcpy(r + 28 + 2 * c, &v, 2);
    }
  }
  return records;
}

void decodeChunkBenchmark(benchmark::State& state, const std::vector<std::uint8_t>& records) {
  const auto items = format3Items();
  std::vector<std::uint8_t> chunk;
  laz::encodeChunk(items, records.data(), kChunkPoints, chunk);
  std::vector<std::uint8_t> out(records.size());
  for (auto _ : state) {
    laz::decodeChunk(items, chunk.data(), chunk.size(), kChunkPoints, out.data());
    benchmark::DoNotOptimize(out.data());
  }
  if (out != records) state.SkipWithError("the decoded records differ from the encoded ones");
  state.counters["bytes_per_point"] = static_cast<double>(chunk.size()) / kChunkPoints;
  state.SetItemsProcessed(state.iterations() * kChunkPoints);
}

void BM_LazDecodeChunkFormat3(benchmark::State& state) {
  decodeChunkBenchmark(state, format3Records(kChunkPoints));
}
BENCHMARK(BM_LazDecodeChunkFormat3)->Unit(benchmark::kMillisecond);

void BM_LazDecodeChunkDense(benchmark::State& state) {
  decodeChunkBenchmark(state, denseRecords(kChunkPoints));
}
BENCHMARK(BM_LazDecodeChunkDense)->Unit(benchmark::kMillisecond);

void BM_LazEncodeChunkFormat3(benchmark::State& state) {
  const auto items = format3Items();
  const auto records = format3Records(kChunkPoints);
  std::vector<std::uint8_t> chunk;
  for (auto _ : state) {
    chunk.clear();
    laz::encodeChunk(items, records.data(), kChunkPoints, chunk);
    benchmark::DoNotOptimize(chunk.data());
  }
  state.SetItemsProcessed(state.iterations() * kChunkPoints);
}
BENCHMARK(BM_LazEncodeChunkFormat3)->Unit(benchmark::kMillisecond);

}  // namespace
