// The point14 family of the LAZ chunk codec (layered chunks, formats 6-10):
// the shared 1_4_w_evlr.laz decoded record for record against its .las
// twin, layers skipped unread, the encoder against LASzip's bytes, round
// trips of synthetic records of every layered format, and damaged chunks.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "image_compare.h"
#include "io/formats/laz/laz_codec.h"
#include "io/formats/laz/point14_items.h"

namespace laz = pbpr::io::laz;
namespace fs = std::filesystem;

namespace {

using Bytes = std::vector<std::uint8_t>;

template <class T>
T at(const Bytes& b, std::size_t offset) {
  T v;
  std::memcpy(&v, b.data() + offset, sizeof v);
  return v;
}

Bytes readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

fs::path sharedFile(const char* name) {
  const std::string dir = pbpr::test::dataDir();
  if (dir.empty()) return {};
  const fs::path p = fs::path(dir) / "las" / name;
  return fs::exists(p) ? p : fs::path();
}

// What the test needs of a LAZ file, found with the least parsing: the
// laszip VLR's items and chunk size, and the chunks (the chunk table's
// offset is the point data's first 8 bytes; its entries give each chunk's
// bytes).
struct LazChunks {
  std::vector<laz::Item> items;
  std::uint32_t chunkSize = 0;
  std::uint64_t points = 0;
  std::vector<Bytes> chunks;
};

LazChunks chunksOf(const Bytes& f) {
  LazChunks c;
  const auto headerSize = at<std::uint16_t>(f, 94);
  const auto pointData = at<std::uint32_t>(f, 96);
  const auto vlrs = at<std::uint32_t>(f, 100);
  c.points = at<std::uint64_t>(f, 247);
  std::size_t p = headerSize;
  for (std::uint32_t i = 0; i < vlrs; ++i) {
    const std::string user(reinterpret_cast<const char*>(f.data() + p + 2));
    const auto record = at<std::uint16_t>(f, p + 18);
    const auto length = at<std::uint16_t>(f, p + 20);
    if (user == "laszip encoded" && record == 22204) {
      const std::size_t v = p + 54;
      EXPECT_EQ(at<std::uint16_t>(f, v), 3) << "compressor: layered chunks";
      c.chunkSize = at<std::uint32_t>(f, v + 12);
      const auto count = at<std::uint16_t>(f, v + 32);
      for (std::uint16_t k = 0; k < count; ++k) {
        c.items.push_back({static_cast<laz::ItemType>(at<std::uint16_t>(f, v + 34 + 6 * k)),
                           at<std::uint16_t>(f, v + 36 + 6 * k),
                           at<std::uint16_t>(f, v + 38 + 6 * k)});
      }
    }
    p += 54 + length;
  }
  const auto table = static_cast<std::size_t>(at<std::int64_t>(f, pointData));
  const auto chunks = at<std::uint32_t>(f, table + 4);
  const bool variable = c.chunkSize == 0xffffffffu;
  std::size_t start = pointData + 8;
  for (const laz::ChunkEntry& e :
       laz::decodeChunkTable(f.data() + table + 8, f.size() - table - 8, chunks, variable)) {
    c.chunks.emplace_back(f.begin() + static_cast<std::ptrdiff_t>(start),
                          f.begin() + static_cast<std::ptrdiff_t>(start + e.bytes));
    start += e.bytes;
  }
  EXPECT_EQ(start, table) << "the chunks end where the table starts";
  return c;
}

// The shared file's single chunk (1,000 points in one chunk of 50,000).
struct LazChunk {
  std::vector<laz::Item> items;
  std::uint32_t points = 0;
  Bytes chunk;
};

LazChunk onlyChunkOf(const Bytes& f) {
  LazChunks all = chunksOf(f);
  EXPECT_EQ(all.chunks.size(), 1u);
  if (all.chunks.empty()) return {};
  return {all.items, static_cast<std::uint32_t>(all.points), all.chunks.front()};
}

// The .las twin's point records.
Bytes lasRecords(const Bytes& f, std::size_t& length, std::uint32_t& count) {
  const auto offset = at<std::uint32_t>(f, 96);
  length = at<std::uint16_t>(f, 105);
  count = static_cast<std::uint32_t>(at<std::uint64_t>(f, 247));
  return Bytes(f.begin() + offset,
               f.begin() + offset + static_cast<std::ptrdiff_t>(length * count));
}

// The fields of a format 6 record, for messages that say which differs.
const char* point14Field(std::size_t byte) {
  static const struct {
    std::size_t end;
    const char* name;
  } kFields[] = {{4, "x"},           {8, "y"},          {12, "z"},       {14, "intensity"},
                 {15, "returns"},    {16, "flags"},     {17, "class"},   {18, "user data"},
                 {20, "scan angle"}, {22, "source id"}, {30, "GPS time"}};
  for (const auto& f : kFields) {
    if (byte < f.end) return f.name;
  }
  return "extra item";
}

// Empty when `a` and `b` hold the same records, else the first difference.
std::string firstDifference(const Bytes& a, const Bytes& b, std::size_t length) {
  if (a.size() != b.size())
    return "sizes " + std::to_string(a.size()) + " and " + std::to_string(b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] != b[i]) {
      return "record " + std::to_string(i / length) + ", byte " + std::to_string(i % length) +
             " (" + point14Field(i % length) + ")";
    }
  }
  return {};
}

#define LAZ14_OR_SKIP(laz, las)                                                             \
  const fs::path laz = sharedFile("1_4_w_evlr.laz");                                        \
  const fs::path las = sharedFile("1_4_w_evlr.las");                                        \
  if (laz.empty() || las.empty()) {                                                         \
    GTEST_SKIP() << "1_4_w_evlr.laz/.las not found (PBPR_DATA_DIR=" PBPR_TEST_DATA_DIR ")"; \
  }

}  // namespace

TEST(Laz14Codec, DecodesTheSharedFileAsItsLasTwin) {
  LAZ14_OR_SKIP(lazPath, lasPath);
  const LazChunk c = onlyChunkOf(readFile(lazPath));
  ASSERT_EQ(c.items.size(), 1u);
  EXPECT_EQ(c.items[0].type, laz::ItemType::Point14);
  EXPECT_EQ(c.items[0].version, 3);
  std::size_t length = 0;
  std::uint32_t count = 0;
  const Bytes expected = lasRecords(readFile(lasPath), length, count);
  ASSERT_EQ(length, 30u);
  ASSERT_EQ(count, c.points);
  ASSERT_EQ(count, 1000u);
  EXPECT_EQ(laz::recordLength(c.items), 30u);
  Bytes decoded(expected.size(), 0xcd);
  laz::decodeChunk(c.items, c.chunk.data(), c.chunk.size(), count, decoded.data());
  EXPECT_EQ(firstDifference(decoded, expected, length), "");
}

TEST(Laz14Codec, EncoderWritesLaszipsChunkBytes) {
  LAZ14_OR_SKIP(lazPath, lasPath);
  const LazChunk c = onlyChunkOf(readFile(lazPath));
  std::size_t length = 0;
  std::uint32_t count = 0;
  const Bytes records = lasRecords(readFile(lasPath), length, count);
  Bytes encoded;
  laz::encodeChunk(c.items, records.data(), count, encoded);
  ASSERT_EQ(encoded.size(), c.chunk.size());
  std::size_t firstDiff = encoded.size();
  for (std::size_t i = 0; i < encoded.size(); ++i) {
    if (encoded[i] != c.chunk[i]) {
      firstDiff = i;
      break;
    }
  }
  EXPECT_EQ(firstDiff, encoded.size()) << "first differing byte of the chunk";
}

TEST(Laz14Codec, SkippedGpsTimeIsZeroAndTheRestAsTheTwin) {
  LAZ14_OR_SKIP(lazPath, lasPath);
  const LazChunk c = onlyChunkOf(readFile(lazPath));
  std::size_t length = 0;
  std::uint32_t count = 0;
  Bytes expected = lasRecords(readFile(lasPath), length, count);
  for (std::size_t i = 0; i < count; ++i) std::memset(&expected[i * length + 22], 0, 8);
  laz::LayerSkip skip;
  skip.gpsTime = true;
  Bytes decoded(expected.size(), 0xcd);
  laz::decodeLayeredChunk(c.items, c.chunk.data(), c.chunk.size(), count, decoded.data(), skip);
  EXPECT_EQ(firstDifference(decoded, expected, length), "");
}

// The GPS time layer is the last of the chunk (point14 alone): overwriting
// its bytes changes what a full decode gives, and nothing a decode that
// skips it gives, so the skipping decode never read them.
TEST(Laz14Codec, SkippedLayerBytesAreNeverRead) {
  LAZ14_OR_SKIP(lazPath, lasPath);
  LazChunk c = onlyChunkOf(readFile(lazPath));
  const std::uint32_t gpsBytes = at<std::uint32_t>(c.chunk, 30 + 4 + 8 * 4);
  ASSERT_GT(gpsBytes, 8u);
  const std::size_t gpsStart = c.chunk.size() - gpsBytes;
  Bytes clean(30 * c.points), garbled(30 * c.points);
  laz::LayerSkip skip;
  skip.gpsTime = true;
  laz::decodeLayeredChunk(c.items, c.chunk.data(), c.chunk.size(), c.points, clean.data(), skip);
  Bytes damaged = c.chunk;
  for (std::size_t i = gpsStart; i < damaged.size(); ++i) damaged[i] ^= 0x5a;
  laz::decodeLayeredChunk(c.items, damaged.data(), damaged.size(), c.points, garbled.data(), skip);
  EXPECT_EQ(firstDifference(garbled, clean, 30), "");
  Bytes full(30 * c.points);
  try {
    laz::decodeLayeredChunk(c.items, damaged.data(), damaged.size(), c.points, full.data(), {});
    EXPECT_NE(firstDifference(full, clean, 30), "") << "a full decode reads the GPS layer";
  } catch (const laz::CodecError&) {
    SUCCEED() << "a full decode reads the GPS layer (and finds it damaged)";
  }
}

namespace {

std::vector<laz::Item> itemsOf(int format, std::uint16_t extra) {
  return laz::layeredItems(format, extra);
}

template <class T>
void put(Bytes& b, std::size_t offset, T v) {
  std::memcpy(b.data() + offset, &v, sizeof v);
}

// A scan as the coder meets it: pulses of several returns sharing a GPS
// time, four scanner channels taking turns, times that jump to a new
// sequence and come back to an old one (NaN, 0.0 and -0.0 among them),
// coordinates that wrap, classes and flags that change now and then, grey
// and coloured points, wave packets stored back to back or not.
class SyntheticScan {
 public:
  SyntheticScan(const std::vector<laz::Item>& items, std::uint32_t seed) : rng_(seed) {
    for (const laz::Item& item : items) {
      if (item.type == laz::ItemType::Rgb14 || item.type == laz::ItemType::RgbNir14) {
        color_ = static_cast<int>(length_);
        nir_ = item.type == laz::ItemType::RgbNir14;
      }
      if (item.type == laz::ItemType::Wavepacket14) wave_ = static_cast<int>(length_);
      if (item.type == laz::ItemType::Byte14) {
        bytes_ = static_cast<int>(length_);
        byteCount_ = item.size;
      }
      length_ += item.size;
    }
    for (int c = 0; c < 4; ++c) time_[c] = 3.0e5 + 10.0 * c;
  }

  std::size_t length() const { return length_; }

  Bytes records(std::uint32_t count) {
    Bytes r(count * length_);
    for (std::uint32_t i = 0; i < count; ++i) record(r, i * length_);
    return r;
  }

 private:
  std::uint32_t below(std::uint32_t n) { return static_cast<std::uint32_t>(rng_() % n); }
  bool chance(std::uint32_t percent) { return below(100) < percent; }

  void nextPulse() {
    if (chance(8)) channel_ = below(4);
    returns_ = chance(5) ? 6 + below(10) : 1 + below(5);
    returnNumber_ = 0;
    double& t = time_[channel_];
    if (chance(2)) {
      old_ = t;
      t += 1.0e5 + below(1000);  // a new sequence
    } else if (chance(2)) {
      std::swap(t, old_);  // back to the old one
    } else if (chance(1)) {
      t = chance(50) ? std::numeric_limits<double>::quiet_NaN() : (chance(50) ? 0.0 : -0.0);
    } else {
      t += 1.0e-5 * (chance(80) ? 1 : below(700)) * (chance(3) ? -1 : 1);
    }
    if (std::isnan(t) && chance(50)) t = 3.0e5;
  }

  void point(Bytes& r, std::size_t o) {
    if (returnNumber_ >= returns_) nextPulse();
    ++returnNumber_;
    auto walk = [&](std::int32_t& v, std::uint32_t step) {
      v = static_cast<std::int32_t>(static_cast<std::uint32_t>(v) + below(2 * step + 1) - step);
      if (chance(1)) v = static_cast<std::int32_t>(rng_());
    };
    walk(x_[channel_], 1000);
    walk(y_[channel_], 1000);
    walk(z_[channel_], 50);
    put(r, o, x_[channel_]);
    put(r, o + 4, y_[channel_]);
    put(r, o + 8, z_[channel_]);
    put(r, o + 12, static_cast<std::uint16_t>(chance(10) ? rng_() : 400 + below(20)));
    std::uint32_t rn = returnNumber_, n = returns_;
    if (chance(1)) rn = below(16);  // numbered from 0, or past the count
    r[o + 14] = static_cast<std::uint8_t>(rn | (n << 4));
    if (chance(3)) flags_ = below(16) | (below(4) << 6);
    r[o + 15] = static_cast<std::uint8_t>(flags_ | (channel_ << 4));
    const std::uint8_t kClasses[] = {2, 2, 2, 1, 6, 200};
    r[o + 16] = chance(20) ? kClasses[below(6)] : 2;
    r[o + 17] = chance(2) ? static_cast<std::uint8_t>(rng_()) : 7;
    if (chance(30)) angle_ = static_cast<std::int16_t>(angle_ + below(61) - 30);
    put(r, o + 18, angle_);
    if (chance(1)) source_ = static_cast<std::uint16_t>(rng_());
    put(r, o + 20, source_);
    put(r, o + 22, time_[channel_]);
  }

  void color(Bytes& r, std::size_t o) {
    if (chance(40)) {
      for (auto& c : rgb_) c = static_cast<std::uint16_t>(c + below(513) - 256);
    }
    if (chance(30)) rgb_[1] = rgb_[2] = rgb_[0];  // grey
    for (int i = 0; i < 3; ++i) put(r, o + 2 * i, rgb_[i]);
    if (nir_) put(r, o + 6, static_cast<std::uint16_t>(chance(50) ? rng_() : 900));
  }

  void wavepacket(Bytes& r, std::size_t o) {
    if (chance(5)) waveIndex_ = static_cast<std::uint8_t>(1 + below(3));
    r[o] = waveIndex_;
    const std::uint32_t size = chance(90) ? 256 : below(5000);
    if (chance(70)) {
      waveOffset_ += lastWaveSize_;
    } else if (chance(30)) {
      waveOffset_ = chance(50) ? (std::uint64_t{1} << 40) + rng_() : rng_() % 100000;
    } else if (chance(50)) {
      waveOffset_ += below(100000);
    }
    lastWaveSize_ = size;
    put(r, o + 1, waveOffset_);
    put(r, o + 9, size);
    put(r, o + 13, chance(50) ? 12.5f : static_cast<float>(below(1000)));
    for (int i = 0; i < 3; ++i) put(r, o + 17 + 4 * i, static_cast<float>(rng_() % 100) * 1e-3f);
  }

  void extraBytes(Bytes& r, std::size_t o) {
    for (std::size_t i = 0; i < byteCount_; ++i) {
      // byte 0 never changes (its layer is left out), byte 1 counts, the rest vary
      r[o + i] = i == 0 ? 42
                        : (i == 1 ? static_cast<std::uint8_t>(counter_++)
                                  : static_cast<std::uint8_t>(rng_()));
    }
  }

  void record(Bytes& r, std::size_t o) {
    point(r, o);
    if (color_ >= 0) color(r, o + color_);
    if (wave_ >= 0) wavepacket(r, o + wave_);
    if (bytes_ >= 0) extraBytes(r, o + bytes_);
  }

  std::mt19937_64 rng_;
  std::size_t length_ = 0;
  int color_ = -1, wave_ = -1, bytes_ = -1;
  bool nir_ = false;
  std::size_t byteCount_ = 0;
  std::uint32_t channel_ = 0, returns_ = 0, returnNumber_ = 0, flags_ = 0, counter_ = 0;
  double time_[4] = {};
  double old_ = 1.0e4;
  std::int32_t x_[4] = {}, y_[4] = {}, z_[4] = {};
  std::int16_t angle_ = 0;
  std::uint16_t source_ = 11;
  std::uint16_t rgb_[3] = {30000, 20000, 10000};
  std::uint8_t waveIndex_ = 1;
  std::uint64_t waveOffset_ = 0;
  std::uint32_t lastWaveSize_ = 0;
};

// Which bytes of a record a skip leaves zero.
std::vector<bool> skippedBytes(const std::vector<laz::Item>& items, const laz::LayerSkip& s) {
  std::vector<bool> zero;
  for (const laz::Item& item : items) {
    for (std::uint16_t b = 0; b < item.size; ++b) {
      bool z = false;
      switch (item.type) {
        case laz::ItemType::Point14: z = s.gpsTime && b >= 22; break;
        case laz::ItemType::Rgb14: z = s.rgb; break;
        case laz::ItemType::RgbNir14: z = b < 6 ? s.rgb : s.nir; break;
        case laz::ItemType::Wavepacket14: z = s.wavepacket; break;
        default: z = s.extraBytes; break;
      }
      zero.push_back(z);
    }
  }
  return zero;
}

Bytes withSkipped(Bytes records, const std::vector<bool>& zero) {
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (zero[i % zero.size()]) records[i] = 0;
  }
  return records;
}

Bytes decode(const std::vector<laz::Item>& items, const Bytes& chunk, std::uint32_t count,
             std::size_t length, const laz::LayerSkip& skip = {}) {
  Bytes out(count * length, 0xcd);
  laz::decodeLayeredChunk(items, chunk.data(), chunk.size(), count, out.data(), skip);
  return out;
}

}  // namespace

TEST(Laz14Codec, RoundTripsEveryLayeredFormat) {
  for (const int format : {6, 7, 8, 9, 10}) {
    for (const std::uint16_t extra : {0, 3}) {
      SCOPED_TRACE("format " + std::to_string(format) + ", " + std::to_string(extra) +
                   " extra bytes");
      const std::vector<laz::Item> items = itemsOf(format, extra);
      SyntheticScan scan(items, static_cast<std::uint32_t>(format * 10 + extra));
      const std::uint32_t count = 4000;
      const Bytes records = scan.records(count);
      Bytes chunk;
      laz::encodeLayeredChunk(items, records.data(), count, chunk);
      EXPECT_LT(chunk.size(), records.size());
      EXPECT_EQ(firstDifference(decode(items, chunk, count, scan.length()), records, scan.length()),
                "");
    }
  }
}

TEST(Laz14Codec, SkipsEachLayerAlone) {
  const std::vector<laz::Item> items = itemsOf(10, 4);
  SyntheticScan scan(items, 77);
  const std::uint32_t count = 2000;
  const Bytes records = scan.records(count);
  Bytes chunk;
  laz::encodeLayeredChunk(items, records.data(), count, chunk);
  for (int which = 0; which < 6; ++which) {
    laz::LayerSkip skip;
    skip.gpsTime = which == 0 || which == 5;
    skip.rgb = which == 1 || which == 5;
    skip.nir = which == 2 || which == 5;
    skip.wavepacket = which == 3 || which == 5;
    skip.extraBytes = which == 4 || which == 5;
    SCOPED_TRACE("skip " + std::to_string(which));
    const Bytes expected = withSkipped(records, skippedBytes(items, skip));
    EXPECT_EQ(
        firstDifference(decode(items, chunk, count, scan.length(), skip), expected, scan.length()),
        "");
  }
}

namespace {

// A layer byte count of the chunk's header (after the raw first record and
// the point count), by its index in item order.
std::uint32_t layerSize(const Bytes& chunk, std::size_t recordLength, std::size_t layer) {
  return at<std::uint32_t>(chunk, recordLength + 4 + 4 * layer);
}

}  // namespace

TEST(Laz14Codec, LeavesOutTheLayersOfFieldsThatNeverChange) {
  const std::vector<laz::Item> items = itemsOf(7, 2);
  SyntheticScan scan(items, 5);
  const std::uint32_t count = 500;
  Bytes records = scan.records(count);
  for (std::uint32_t i = 0; i < count; ++i) {
    std::uint8_t* r = &records[i * scan.length()];
    r[15] &= 0x30;                 // flags 0 (the channel kept)
    r[16] = 2;                     // classification
    std::memset(r + 30, 0x11, 6);  // grey, constant colour
  }
  Bytes chunk;
  laz::encodeChunk(items, records.data(), count, chunk);
  const std::size_t length = scan.length();
  EXPECT_GT(layerSize(chunk, length, 0), 0u) << "XY";
  EXPECT_GT(layerSize(chunk, length, 1), 0u) << "Z";
  EXPECT_EQ(layerSize(chunk, length, 2), 0u) << "classification";
  EXPECT_EQ(layerSize(chunk, length, 3), 0u) << "flags";
  EXPECT_GT(layerSize(chunk, length, 8), 0u) << "GPS time";
  EXPECT_EQ(layerSize(chunk, length, 9), 0u) << "RGB";
  EXPECT_EQ(layerSize(chunk, length, 10), 0u) << "extra byte 0 (constant)";
  EXPECT_GT(layerSize(chunk, length, 11), 0u) << "extra byte 1 (a counter)";
  EXPECT_EQ(firstDifference(decode(items, chunk, count, length), records, length), "");
}

TEST(Laz14Codec, ChunksOfOneAndNoPoints) {
  const std::vector<laz::Item> items = itemsOf(8, 1);
  SyntheticScan scan(items, 9);
  const Bytes one = scan.records(1);
  Bytes chunk;
  laz::encodeChunk(items, one.data(), 1, chunk);
  EXPECT_EQ(firstDifference(decode(items, chunk, 1, scan.length()), one, scan.length()), "");
  Bytes none;
  laz::encodeChunk(items, one.data(), 0, none);
  EXPECT_TRUE(none.empty());
  EXPECT_NO_THROW(laz::decodeChunk(items, none.data(), 0, 0, nullptr));
}

TEST(Laz14Codec, ItemsOfEachLayeredFormat) {
  using T = laz::ItemType;
  auto types = [](int format, std::uint16_t extra) {
    std::vector<T> t;
    for (const laz::Item& item : laz::layeredItems(format, extra)) {
      EXPECT_EQ(item.version, 3);
      t.push_back(item.type);
    }
    return t;
  };
  EXPECT_EQ(types(6, 0), (std::vector<T>{T::Point14}));
  EXPECT_EQ(types(7, 0), (std::vector<T>{T::Point14, T::Rgb14}));
  EXPECT_EQ(types(8, 2), (std::vector<T>{T::Point14, T::RgbNir14, T::Byte14}));
  EXPECT_EQ(types(9, 0), (std::vector<T>{T::Point14, T::Wavepacket14}));
  EXPECT_EQ(types(10, 1), (std::vector<T>{T::Point14, T::RgbNir14, T::Wavepacket14, T::Byte14}));
  EXPECT_EQ(laz::recordLength(laz::layeredItems(10, 5)), 67u + 5u);
  EXPECT_EQ(laz::recordLength(laz::layeredItems(8, 0)), 38u);
  EXPECT_THROW(laz::layeredItems(3, 0), laz::CodecError);
}

TEST(Laz14Codec, RefusesItemListsLaszipDoesNotWrite) {
  using T = laz::ItemType;
  const std::vector<std::vector<laz::Item>> bad = {
      {{T::Point14, 30, 2}},                                         // version
      {{T::Point14, 31, 3}},                                         // size
      {{T::Point14, 30, 3}, {T::Rgb14, 8, 3}},                       // rgb14 of 8 bytes
      {{T::Point14, 30, 3}, {T::Rgb14, 6, 3}, {T::RgbNir14, 8, 3}},  // two colours
      {{T::Point14, 30, 3}, {T::Byte14, 2, 3}, {T::Byte14, 2, 3}},   // two byte14
      {{T::Rgb14, 6, 3}, {T::Point14, 30, 3}},                       // point14 not first
      {{T::Point14, 30, 3}, {T::Point14, 30, 3}},                    // two point14
      {{T::Point14, 30, 3}, {T::Rgb12, 6, 2}},                       // a point10-family item
  };
  Bytes records(100, 0), out;
  for (std::size_t i = 0; i < bad.size(); ++i) {
    SCOPED_TRACE("item list " + std::to_string(i));
    EXPECT_THROW(laz::layeredRecordLength(bad[i]), laz::CodecError);
    EXPECT_THROW(laz::decodeChunk(bad[i], records.data(), records.size(), 1, records.data()),
                 laz::CodecError);
    EXPECT_THROW(laz::encodeChunk(bad[i], records.data(), 1, out), laz::CodecError);
  }
}

TEST(Laz14Codec, TruncatedAndOverlongChunksThrow) {
  const std::vector<laz::Item> items = itemsOf(8, 2);
  SyntheticScan scan(items, 21);
  const std::uint32_t count = 200;
  const Bytes records = scan.records(count);
  Bytes chunk;
  laz::encodeChunk(items, records.data(), count, chunk);
  Bytes out(records.size());
  for (std::size_t cut = 0; cut < chunk.size(); ++cut) {
    EXPECT_THROW(laz::decodeChunk(items, chunk.data(), cut, count, out.data()), laz::CodecError)
        << "cut at " << cut << " of " << chunk.size();
  }
  // and a chunk that the table makes longer than its layers
  Bytes longer = chunk;
  longer.push_back(0);
  EXPECT_THROW(laz::decodeChunk(items, longer.data(), longer.size(), count, out.data()),
               laz::CodecError);
  EXPECT_NO_THROW(laz::decodeChunk(items, chunk.data(), chunk.size(), count, out.data()));
}

TEST(Laz14Codec, APointCountThatDisagreesThrows) {
  const std::vector<laz::Item> items = itemsOf(6, 0);
  SyntheticScan scan(items, 3);
  const Bytes records = scan.records(300);
  Bytes chunk;
  laz::encodeChunk(items, records.data(), 300, chunk);
  Bytes out(records.size() + scan.length());
  EXPECT_THROW(laz::decodeChunk(items, chunk.data(), chunk.size(), 299, out.data()),
               laz::CodecError);
  EXPECT_THROW(laz::decodeChunk(items, chunk.data(), chunk.size(), 301, out.data()),
               laz::CodecError);
}

// Damaged layers (flipped bytes, byte counts that shift the layers or
// point past the end) decode to some records or throw CodecError; the
// decoder never reads or writes outside its buffers (the sanitizer builds
// check that part).
TEST(Laz14Codec, DamagedLayersDecodeOrThrowCodecError) {
  const std::vector<laz::Item> items = itemsOf(10, 3);
  SyntheticScan scan(items, 99);
  const std::uint32_t count = 300;
  const Bytes records = scan.records(count);
  Bytes chunk;
  laz::encodeChunk(items, records.data(), count, chunk);
  const std::size_t length = scan.length();
  const std::size_t layers = 9 + 2 + 1 + 3;
  std::mt19937 rng(7);
  int threw = 0;
  for (int trial = 0; trial < 120; ++trial) {
    Bytes damaged = chunk;
    if (trial % 3 == 0) {
      const std::size_t layer = rng() % layers;
      const std::size_t at = length + 4 + 4 * layer;
      const std::uint32_t size = layerSize(damaged, length, layer);
      const std::uint32_t lies[] = {0, size + 1, size > 0 ? size - 1 : 7, 0xffffffffu,
                                    static_cast<std::uint32_t>(rng() % 64)};
      std::memcpy(&damaged[at], &lies[rng() % 5], 4);
    } else {
      const std::size_t first = length + 4 + 4 * layers;
      for (int k = 0; k < 1 + trial % 8; ++k) {
        damaged[first + rng() % (damaged.size() - first)] ^=
            static_cast<std::uint8_t>(1 + rng() % 255);
      }
    }
    Bytes out(records.size());
    try {
      laz::decodeChunk(items, damaged.data(), damaged.size(), count, out.data());
    } catch (const laz::CodecError&) {
      ++threw;
    }
  }
  EXPECT_GT(threw, 0) << "some damage is found";
}

// GPS times come back as the bits they were: 0.0 and -0.0 in turn, NaNs of
// different payloads, the largest and smallest doubles, times far apart
// in all four sequences and back.
TEST(Laz14Codec, GpsTimesKeepTheirBits) {
  const std::vector<laz::Item> items = itemsOf(6, 0);
  const std::uint64_t kBits[] = {
      0x0000000000000000ull, 0x8000000000000000ull, 0x8000000000000000ull, 0x0000000000000000ull,
      0x7ff8000000000000ull, 0x7ff8000000000000ull, 0x7ff8000000000123ull, 0xfff0000000000000ull,
      0x7fefffffffffffffull, 0x0000000000000001ull, 0x41124f8000000000ull, 0x41124f8000001000ull,
      0x4212345600000000ull, 0x41124f8000002000ull, 0xc1124f8000000000ull, 0x4212345600001000ull};
  const std::size_t n = std::size(kBits);
  Bytes records(n * 30 * 3, 0);
  for (std::size_t i = 0; i < n * 3; ++i) {
    // in turn on channel 0, then interleaved on channels 0-2
    const bool inTurn = i < n;
    records[i * 30 + 14] = 0x11;  // return 1 of 1
    records[i * 30 + 15] = static_cast<std::uint8_t>((inTurn ? 0 : i % 3) << 4);
    put(records, i * 30 + 22, kBits[inTurn ? i : (i * 7) % n]);
  }
  const auto count = static_cast<std::uint32_t>(n * 3);
  Bytes chunk;
  laz::encodeChunk(items, records.data(), count, chunk);
  EXPECT_EQ(firstDifference(decode(items, chunk, count, 30), records, 30), "");
}

// A format 8 chunk with 3 extra bytes whose points change scanner channel
// (10 switches, 214 points off channel 0, a return to a channel that had
// begun), and its records: written by this encoder from
// SyntheticScan(itemsOf(8, 3), 2024).records(600), and decoded to the very
// records by an independent decoder (laz-perf's ChunkDecoder, its
// WebAssembly build from npm). It holds the rule by which rgbnir14 and
// byte14 follow the channel (the item context: the channel at a switch,
// else 0), which a round trip alone cannot tell from another.
TEST(Laz14Codec, DecodesAChunkCheckedByLazPerf) {
  const fs::path dir = PBPR_LAZ14_FIXTURES;
  const Bytes chunk = readFile(dir / "format8_channels.chunk");
  const Bytes records = readFile(dir / "format8_channels.records");
  ASSERT_EQ(records.size(), 600u * 41u);
  const std::vector<laz::Item> items = itemsOf(8, 3);
  EXPECT_EQ(firstDifference(decode(items, chunk, 600, 41), records, 41), "");
  Bytes encoded;
  laz::encodeChunk(items, records.data(), 600, encoded);
  EXPECT_TRUE(encoded == chunk) << "the encoder writes other bytes: check them with an "
                                   "independent decoder before taking them";
}

// Version 4 items differ from version 3 only in the last item a point is
// coded against after a switch to a context that has begun: the same
// records make other bytes (these switch channel), and each version
// decodes its own.
TEST(Laz14Codec, Version4ItemsRoundTripAndDifferFromVersion3) {
  std::vector<laz::Item> v3 = itemsOf(10, 3);
  std::vector<laz::Item> v4 = v3;
  for (laz::Item& item : v4) item.version = 4;
  SyntheticScan scan(v3, 2024);
  const std::uint32_t count = 1500;
  const Bytes records = scan.records(count);
  Bytes chunk3, chunk4;
  laz::encodeChunk(v3, records.data(), count, chunk3);
  laz::encodeChunk(v4, records.data(), count, chunk4);
  EXPECT_NE(chunk3, chunk4);
  EXPECT_EQ(firstDifference(decode(v4, chunk4, count, scan.length()), records, scan.length()), "");
  EXPECT_EQ(firstDifference(decode(v3, chunk3, count, scan.length()), records, scan.length()), "");
}
