// pbpr-microbench's LAZ rows for the layered chunks (point formats 6-10):
// one chunk of 50,000 format-7 records (point14 and rgb14, version 3)
// decoded in full, decoded leaving the GPS time and RGB layers unread, and
// encoded, in points per second.
//
//   build/bench/pbpr-microbench --benchmark_filter=Laz14

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "io/formats/laz/laz_codec.h"
#include "io/formats/laz/point14_items.h"

namespace {

namespace laz = pbpr::io::laz;

constexpr std::uint32_t kChunkPoints = 50000;
constexpr std::size_t kRecordBytes = 36;

// An airborne-like strip as the format-3 rows have it (scan lines across
// x, a rolling surface, mostly single returns, pulses 10 microseconds
// apart, drifting colour), on one scanner channel, in format 7's layout.
std::vector<std::uint8_t> format7Records(std::uint32_t count) {
  std::mt19937 rng(42);
  std::vector<std::uint8_t> records(kRecordBytes * count);
  for (std::uint32_t i = 0; i < count; ++i) {
    std::uint8_t* r = records.data() + kRecordBytes * i;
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
    const auto angle = static_cast<std::int16_t>((static_cast<int>(i % 500) - 250) * 12);
    const std::uint16_t source = 7;
    const double time = 3.5e5 + 1e-5 * i + 1e-9 * static_cast<double>(rng() % 100);
    const auto grey = static_cast<std::uint16_t>(256 * (100 + (x / 400) % 100) + rng() % 2000);
    const std::uint16_t rgb[3] = {grey, static_cast<std::uint16_t>(grey + 512),
                                  static_cast<std::uint16_t>(grey - 256)};
    std::memcpy(r, &x, 4);
    std::memcpy(r + 4, &y, 4);
    std::memcpy(r + 8, &z, 4);
    std::memcpy(r + 12, &intensity, 2);
    r[14] = static_cast<std::uint8_t>(number | (returns << 4));
    r[15] = static_cast<std::uint8_t>((i / 500 % 2) << 6);
    r[16] = static_cast<std::uint8_t>(rng() % 8 == 0 ? 5 : 2);
    r[17] = 0;
    std::memcpy(r + 18, &angle, 2);
    std::memcpy(r + 20, &source, 2);
    std::memcpy(r + 22, &time, 8);
    std::memcpy(r + 30, rgb, 6);
  }
  return records;
}

void decodeFormat7(benchmark::State& state, const laz::LayerSkip& skip) {
  const auto items = laz::layeredItems(7, 0);
  const auto records = format7Records(kChunkPoints);
  std::vector<std::uint8_t> chunk;
  laz::encodeChunk(items, records.data(), kChunkPoints, chunk);
  std::vector<std::uint8_t> out(records.size());
  for (auto _ : state) {
    laz::decodeChunk(items, chunk.data(), chunk.size(), kChunkPoints, out.data(), skip);
    benchmark::DoNotOptimize(out.data());
  }
  for (std::size_t i = 0; i < records.size(); ++i) {
    const std::size_t b = i % kRecordBytes;
    const bool skipped = (skip.gpsTime && b >= 22 && b < 30) || (skip.rgb && b >= 30);
    if (out[i] != (skipped ? 0 : records[i])) {
      state.SkipWithError("the decoded records differ from the encoded ones");
      break;
    }
  }
  state.counters["bytes_per_point"] = static_cast<double>(chunk.size()) / kChunkPoints;
  state.SetItemsProcessed(state.iterations() * kChunkPoints);
}

void BM_Laz14DecodeChunkFormat7(benchmark::State& state) {
  decodeFormat7(state, {});
}
BENCHMARK(BM_Laz14DecodeChunkFormat7)->Unit(benchmark::kMillisecond);

void BM_Laz14DecodeChunkFormat7SkippingGpsTimeRgb(benchmark::State& state) {
  laz::LayerSkip skip;
  skip.gpsTime = true;
  skip.rgb = true;
  decodeFormat7(state, skip);
}
BENCHMARK(BM_Laz14DecodeChunkFormat7SkippingGpsTimeRgb)->Unit(benchmark::kMillisecond);

void BM_Laz14EncodeChunkFormat7(benchmark::State& state) {
  const auto items = laz::layeredItems(7, 0);
  const auto records = format7Records(kChunkPoints);
  std::vector<std::uint8_t> chunk;
  for (auto _ : state) {
    chunk.clear();
    laz::encodeChunk(items, records.data(), kChunkPoints, chunk);
    benchmark::DoNotOptimize(chunk.data());
  }
  state.SetItemsProcessed(state.iterations() * kChunkPoints);
}
BENCHMARK(BM_Laz14EncodeChunkFormat7)->Unit(benchmark::kMillisecond);

}  // namespace
