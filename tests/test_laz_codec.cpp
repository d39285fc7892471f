// The LAZ chunk codec (libpbpr/src/io/formats/laz): the arithmetic coder and
// its models, the integer compressor, and the point10 items against the
// shared simple.laz and its simple.las twin.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "io/formats/laz/arithmetic_decoder.h"
#include "io/formats/laz/arithmetic_encoder.h"
#include "io/formats/laz/integer_compressor.h"
#include "io/formats/laz/laz_codec.h"
#include "io/formats/laz/models.h"

namespace laz = pbpr::io::laz;

namespace {

// One step of a scripted stream: a symbol of model `model`, a bit of a bit
// model, or raw bits.
struct Step {
  enum Kind { Symbol, Bit, RawBits, Int64 } kind;
  std::size_t model;
  std::uint32_t bits;
  std::uint64_t value;
};

const std::vector<std::uint32_t> kModelSizes = {2, 3, 5, 16, 17, 64, 256, 511, 2048};

// A seeded mix of every kind of step, skewed so that the models adapt
// (small symbols far more often than large ones).
std::vector<Step> makeScript(std::uint32_t seed, std::size_t count) {
  std::mt19937_64 rng(seed);
  std::vector<Step> steps;
  for (std::size_t i = 0; i < count; ++i) {
    const auto kind = static_cast<Step::Kind>(rng() % 4);
    Step step{kind, 0, 0, 0};
    if (kind == Step::Symbol) {
      step.model = rng() % kModelSizes.size();
      const std::uint32_t size = kModelSizes[step.model];
      step.value = (rng() % 4 == 0) ? rng() % size : rng() % (size < 4 ? size : 4);
    } else if (kind == Step::Bit) {
      step.model = rng() % 3;
      step.value = (rng() % 5 == 0) ? 1 : 0;
    } else if (kind == Step::RawBits) {
      step.bits = 1 + static_cast<std::uint32_t>(rng() % 32);
      step.value = rng() & ((std::uint64_t{1} << step.bits) - 1);
    } else {
      step.value = rng();
    }
    steps.push_back(step);
  }
  return steps;
}

std::vector<laz::SymbolModel> makeModels() {
  std::vector<laz::SymbolModel> models;
  for (std::uint32_t size : kModelSizes) models.emplace_back(size);
  return models;
}

std::vector<std::uint8_t> encodeScript(const std::vector<Step>& steps) {
  std::vector<std::uint8_t> out;
  laz::ArithmeticEncoder enc(out);
  auto models = makeModels();
  std::vector<laz::BitModel> bitModels(3);
  for (const Step& s : steps) {
    switch (s.kind) {
      case Step::Symbol:
        enc.encodeSymbol(models[s.model], static_cast<std::uint32_t>(s.value));
        break;
      case Step::Bit: enc.encodeBit(bitModels[s.model], static_cast<std::uint32_t>(s.value)); break;
      case Step::RawBits: enc.writeBits(s.bits, static_cast<std::uint32_t>(s.value)); break;
      case Step::Int64: enc.writeInt64(s.value); break;
    }
  }
  enc.done();
  return out;
}

// Decodes the script's steps from `data` and counts those that come back.
std::size_t decodeScript(const std::vector<Step>& steps, const std::vector<std::uint8_t>& data) {
  laz::ArithmeticDecoder dec(data.data(), data.size());
  auto models = makeModels();
  std::vector<laz::BitModel> bitModels(3);
  std::size_t matching = 0;
  for (const Step& s : steps) {
    std::uint64_t got = 0;
    switch (s.kind) {
      case Step::Symbol: got = dec.decodeSymbol(models[s.model]); break;
      case Step::Bit: got = dec.decodeBit(bitModels[s.model]); break;
      case Step::RawBits: got = dec.readBits(s.bits); break;
      case Step::Int64: got = dec.readInt64(); break;
    }
    if (got == s.value) ++matching;
  }
  return matching;
}

}  // namespace

TEST(LazCoder, EmptyStreamIsTheFourBytesThatSettleTheInterval) {
  // Full interval: base + 2^24 gives one byte (1), then three zeros.
  std::vector<std::uint8_t> out;
  laz::ArithmeticEncoder enc(out);
  enc.done();
  EXPECT_EQ(out, (std::vector<std::uint8_t>{1, 0, 0, 0}));
}

TEST(LazCoder, SymbolsBitsAndRawValuesRoundTrip) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const auto steps = makeScript(seed, 20000);
    const auto data = encodeScript(steps);
    EXPECT_EQ(decodeScript(steps, data), steps.size()) << "seed " << seed;
  }
}

TEST(LazCoder, DecoderReadsTheWholeStreamAndNoMore) {
  const auto steps = makeScript(7, 5000);
  const auto data = encodeScript(steps);
  laz::ArithmeticDecoder dec(data.data(), data.size());
  auto models = makeModels();
  std::vector<laz::BitModel> bitModels(3);
  for (const Step& s : steps) {
    if (s.kind == Step::Symbol) dec.decodeSymbol(models[s.model]);
    if (s.kind == Step::Bit) dec.decodeBit(bitModels[s.model]);
    if (s.kind == Step::RawBits) dec.readBits(s.bits);
    if (s.kind == Step::Int64) dec.readInt64();
  }
  EXPECT_EQ(dec.bytesLeft(), 0u);
  EXPECT_EQ(dec.overrun(), 0u);
}

TEST(LazCoder, MissingZeroPaddingDecodesTheSame) {
  const auto steps = makeScript(11, 3000);
  auto data = encodeScript(steps);
  ASSERT_GE(data.size(), 2u);
  ASSERT_EQ(data[data.size() - 1], 0);
  ASSERT_EQ(data[data.size() - 2], 0);
  data.resize(data.size() - 2);
  EXPECT_EQ(decodeScript(steps, data), steps.size());
}

TEST(LazCoder, TruncatedStreamThrowsCodecError) {
  const auto steps = makeScript(5, 20000);
  const auto data = encodeScript(steps);
  for (std::size_t keep : {std::size_t{0}, std::size_t{3}, data.size() / 2, data.size() - 9}) {
    const std::vector<std::uint8_t> cut(data.begin(), data.begin() + static_cast<long>(keep));
    EXPECT_THROW(decodeScript(steps, cut), laz::CodecError) << "kept " << keep << " bytes";
  }
}

TEST(LazCoder, GarbageDecodesToSymbolsInRangeOrThrows) {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<std::uint8_t> data(64 + rng() % 512);
    for (auto& b : data) b = static_cast<std::uint8_t>(trial % 3 == 0 ? 0xFF : rng());
    auto models = makeModels();
    laz::BitModel bit;
    try {
      laz::ArithmeticDecoder dec(data.data(), data.size());
      for (int i = 0; i < 100000; ++i) {
        const std::size_t m = static_cast<std::size_t>(i) % models.size();
        ASSERT_LT(dec.decodeSymbol(models[m]), kModelSizes[m]);
        ASSERT_LE(dec.decodeBit(bit), 1u);
        ASSERT_LT(dec.readBits(5), 32u);
      }
      ADD_FAILURE() << "100000 steps from " << data.size() << " bytes without running out";
    } catch (const laz::CodecError&) {
    }
  }
}

TEST(LazCoder, SymbolModelRejectsSizesOutsideTwoTo2048) {
  EXPECT_THROW(laz::SymbolModel(1), laz::CodecError);
  EXPECT_THROW(laz::SymbolModel(2049), laz::CodecError);
  EXPECT_NO_THROW(laz::SymbolModel(2048));
}

namespace {

struct IntegerCase {
  std::uint32_t bits;
  std::uint32_t contexts;
  std::uint32_t bitsHigh;
};

// Predictions near the value (what the items mostly code), far from it,
// and the extremes of the range.
std::vector<std::pair<std::int32_t, std::int32_t>> makeIntegers(std::uint32_t bits,
                                                                std::uint32_t seed) {
  std::mt19937_64 rng(seed);
  const std::int64_t lo = bits == 32 ? std::numeric_limits<std::int32_t>::min() : 0;
  const std::int64_t hi =
      bits == 32 ? std::numeric_limits<std::int32_t>::max() : (std::int64_t{1} << bits) - 1;
  auto clampToRange = [&](std::int64_t v) {
    return static_cast<std::int32_t>(v < lo ? lo : v > hi ? hi : v);
  };
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
  for (int i = 0; i < 4000; ++i) {
    const std::int64_t pred =
        lo + static_cast<std::int64_t>(rng() % static_cast<std::uint64_t>(hi - lo + 1));
    std::int64_t real = pred;
    switch (i % 5) {
      case 0: real = pred + static_cast<std::int64_t>(rng() % 7) - 3; break;
      case 1: real = pred + static_cast<std::int64_t>(rng() % 2001) - 1000; break;
      case 2:
        real = lo + static_cast<std::int64_t>(rng() % static_cast<std::uint64_t>(hi - lo + 1));
        break;
      case 3: real = (i & 8) ? lo : hi; break;
      default: real = pred; break;
    }
    pairs.emplace_back(static_cast<std::int32_t>(pred), clampToRange(real));
  }
  pairs.emplace_back(static_cast<std::int32_t>(hi), static_cast<std::int32_t>(lo));
  pairs.emplace_back(static_cast<std::int32_t>(lo), static_cast<std::int32_t>(hi));
  return pairs;
}

}  // namespace

TEST(LazIntegerCompressor, IntegersRoundTripInEveryContext) {
  const std::vector<IntegerCase> cases = {{8, 1, 8},   {16, 4, 8},  {16, 1, 4}, {32, 2, 8},
                                          {32, 22, 8}, {32, 9, 11}, {24, 3, 8}, {1, 1, 8}};
  for (const IntegerCase& c : cases) {
    const auto pairs = makeIntegers(c.bits, c.bits * 31 + c.contexts);
    std::vector<std::uint8_t> data;
    std::vector<std::uint32_t> ks;
    {
      laz::ArithmeticEncoder enc(data);
      laz::IntegerCompressor ic(c.bits, c.contexts, c.bitsHigh);
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        ic.compress(enc, pairs[i].first, pairs[i].second,
                    static_cast<std::uint32_t>(i % c.contexts));
        ks.push_back(ic.k());
      }
      enc.done();
    }
    laz::ArithmeticDecoder dec(data.data(), data.size());
    laz::IntegerCompressor ic(c.bits, c.contexts, c.bitsHigh);
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const std::int32_t got =
          ic.decompress(dec, pairs[i].first, static_cast<std::uint32_t>(i % c.contexts));
      ASSERT_EQ(got, pairs[i].second)
          << c.bits << " bits, " << c.contexts << " contexts, item " << i;
      ASSERT_EQ(ic.k(), ks[i]);
    }
    EXPECT_EQ(dec.bytesLeft(), 0u);
  }
}

TEST(LazIntegerCompressor, SmallCorrectorsCostFewBytes) {
  // 10,000 correctors in {-1, 0, 1, 2}: a handful of bits each, far below
  // the 4 bytes of a raw int32.
  std::vector<std::uint8_t> data;
  laz::ArithmeticEncoder enc(data);
  laz::IntegerCompressor ic(32, 1);
  std::mt19937 rng(3);
  for (int i = 0; i < 10000; ++i)
    ic.compress(enc, 1000 * i, 1000 * i + static_cast<int>(rng() % 4) - 1);
  enc.done();
  EXPECT_LT(data.size(), 10000u);
}

namespace {

std::vector<std::uint8_t> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

template <class T>
T readLe(const std::vector<std::uint8_t>& d, std::size_t at) {
  T v{};
  if (at + sizeof(T) > d.size()) throw std::runtime_error("read past the end of the file");
  std::memcpy(&v, d.data() + at, sizeof(T));
  return v;
}

// Just enough of a LAZ file to reach its chunks: the laszip VLR's items and
// chunk size, the chunk table, where the chunks lie.
struct LazLayout {
  std::vector<laz::Item> items;
  std::uint32_t chunkSize = 0;
  std::uint64_t points = 0;
  std::size_t firstChunk = 0;
  std::size_t tableOffset = 0;
  std::uint32_t chunks = 0;
};

LazLayout parseLaz(const std::vector<std::uint8_t>& d) {
  LazLayout l;
  const auto headerSize = readLe<std::uint16_t>(d, 94);
  const auto pointData = readLe<std::uint32_t>(d, 96);
  const auto vlrs = readLe<std::uint32_t>(d, 100);
  l.points = readLe<std::uint32_t>(d, 107);
  std::size_t at = headerSize;
  for (std::uint32_t v = 0; v < vlrs; ++v) {
    const std::string user(reinterpret_cast<const char*>(d.data() + at + 2), 14);
    const auto recordId = readLe<std::uint16_t>(d, at + 18);
    const auto length = readLe<std::uint16_t>(d, at + 20);
    if (user == "laszip encoded" && recordId == 22204) {
      const std::size_t p = at + 54;
      l.chunkSize = readLe<std::uint32_t>(d, p + 12);
      const auto count = readLe<std::uint16_t>(d, p + 32);
      for (std::uint16_t i = 0; i < count; ++i) {
        laz::Item item;
        item.type = static_cast<laz::ItemType>(readLe<std::uint16_t>(d, p + 34 + 6 * i));
        item.size = readLe<std::uint16_t>(d, p + 36 + 6 * i);
        item.version = readLe<std::uint16_t>(d, p + 38 + 6 * i);
        l.items.push_back(item);
      }
    }
    at += 54 + length;
  }
  l.tableOffset = static_cast<std::size_t>(readLe<std::int64_t>(d, pointData));
  l.firstChunk = pointData + 8;
  l.chunks = readLe<std::uint32_t>(d, l.tableOffset + 4);
  return l;
}

struct LasRecords {
  std::vector<std::uint8_t> bytes;
  std::size_t recordLength = 0;
  std::uint64_t points = 0;
};

LasRecords readLasRecords(const std::vector<std::uint8_t>& d) {
  LasRecords r;
  const auto pointData = readLe<std::uint32_t>(d, 96);
  r.recordLength = readLe<std::uint16_t>(d, 105);
  r.points = readLe<std::uint32_t>(d, 107);
  const auto begin = d.begin() + static_cast<long>(pointData);
  r.bytes.assign(begin, begin + static_cast<long>(r.points * r.recordLength));
  return r;
}

const std::string kDataDir = PBPR_TEST_DATA_DIR;

// simple.laz and simple.las, or a skip.
bool loadSimple(std::vector<std::uint8_t>& laz, std::vector<std::uint8_t>& las) {
  laz = readFile(kDataDir + "/las/simple.laz");
  las = readFile(kDataDir + "/las/simple.las");
  return !laz.empty() && !las.empty();
}

}  // namespace

TEST(LazPoint10, SimpleLazChunksDecodeToSimpleLasRecords) {
  std::vector<std::uint8_t> lazFile, lasFile;
  if (!loadSimple(lazFile, lasFile)) GTEST_SKIP() << "simple.laz/.las not under " << kDataDir;
  const LazLayout l = parseLaz(lazFile);
  const LasRecords las = readLasRecords(lasFile);
  ASSERT_EQ(laz::recordLength(l.items), las.recordLength);
  ASSERT_EQ(l.points, las.points);
  const auto table = laz::decodeChunkTable(lazFile.data() + l.tableOffset + 8,
                                           lazFile.size() - l.tableOffset - 8, l.chunks, false);
  ASSERT_EQ(table.size(), l.chunks);
  std::vector<std::uint8_t> decoded(las.bytes.size());
  std::size_t at = l.firstChunk;
  std::uint64_t done = 0;
  for (const laz::ChunkEntry& chunk : table) {
    const auto count =
        static_cast<std::uint32_t>(std::min<std::uint64_t>(l.chunkSize, l.points - done));
    laz::decodeChunk(l.items, lazFile.data() + at, chunk.bytes, count,
                     decoded.data() + done * las.recordLength);
    at += chunk.bytes;
    done += count;
  }
  EXPECT_EQ(at, l.tableOffset) << "the chunks end where the chunk table starts";
  ASSERT_EQ(done, las.points);
  for (std::uint64_t i = 0; i < las.points; ++i) {
    const std::size_t o = i * las.recordLength;
    ASSERT_EQ(0, std::memcmp(decoded.data() + o, las.bytes.data() + o, las.recordLength))
        << "record " << i;
  }
}

TEST(LazPoint10, EncodingSimpleLasGivesSimpleLazChunkBytes) {
  std::vector<std::uint8_t> lazFile, lasFile;
  if (!loadSimple(lazFile, lasFile)) GTEST_SKIP() << "simple.laz/.las not under " << kDataDir;
  const LazLayout l = parseLaz(lazFile);
  const LasRecords las = readLasRecords(lasFile);
  ASSERT_LE(las.points, l.chunkSize) << "one chunk expected";
  std::vector<std::uint8_t> encoded;
  laz::encodeChunk(l.items, las.bytes.data(), static_cast<std::uint32_t>(las.points), encoded);
  const std::vector<std::uint8_t> original(lazFile.begin() + static_cast<long>(l.firstChunk),
                                           lazFile.begin() + static_cast<long>(l.tableOffset));
  EXPECT_EQ(encoded.size(), original.size());
  EXPECT_TRUE(encoded == original) << "LASzip's encoder is deterministic: same bytes expected";
  std::vector<std::uint8_t> decoded(las.bytes.size());
  laz::decodeChunk(l.items, encoded.data(), encoded.size(), static_cast<std::uint32_t>(las.points),
                   decoded.data());
  EXPECT_TRUE(decoded == las.bytes);
}

TEST(LazChunkTable, SimpleLazTableReencodesToItsBytes) {
  std::vector<std::uint8_t> lazFile, lasFile;
  if (!loadSimple(lazFile, lasFile)) GTEST_SKIP() << "simple.laz/.las not under " << kDataDir;
  const LazLayout l = parseLaz(lazFile);
  const std::size_t begin = l.tableOffset + 8;
  const auto table =
      laz::decodeChunkTable(lazFile.data() + begin, lazFile.size() - begin, l.chunks, false);
  std::vector<std::uint8_t> encoded;
  laz::encodeChunkTable(table, false, encoded);
  EXPECT_EQ(encoded,
            std::vector<std::uint8_t>(lazFile.begin() + static_cast<long>(begin), lazFile.end()));
}

TEST(LazChunkTable, EntriesRoundTripFixedAndVariable) {
  std::mt19937_64 rng(5);
  std::vector<laz::ChunkEntry> entries;
  for (int i = 0; i < 300; ++i) {
    laz::ChunkEntry e;
    e.points = (i % 7 == 0) ? 0xFFFFFFFFu : rng() % 100000;
    e.bytes = (i % 11 == 0) ? 0xFFFFFFFEu : 1000 + rng() % 2000000;
    entries.push_back(e);
  }
  for (bool variable : {false, true}) {
    std::vector<std::uint8_t> data;
    laz::encodeChunkTable(entries, variable, data);
    const auto back = laz::decodeChunkTable(data.data(), data.size(),
                                            static_cast<std::uint32_t>(entries.size()), variable);
    ASSERT_EQ(back.size(), entries.size());
    for (std::size_t i = 0; i < entries.size(); ++i) {
      EXPECT_EQ(back[i].bytes, entries[i].bytes);
      EXPECT_EQ(back[i].points, variable ? entries[i].points : 0u);
    }
  }
  // A count larger than the table holds runs out of bytes.
  std::vector<std::uint8_t> data;
  laz::encodeChunkTable(entries, true, data);
  EXPECT_THROW(laz::decodeChunkTable(data.data(), data.size(), 100000000u, true), laz::CodecError);
}

namespace {

laz::Item item(laz::ItemType type, std::uint16_t size, std::uint16_t version = 2) {
  laz::Item i;
  i.type = type;
  i.size = size;
  i.version = version;
  return i;
}

// Records of `items` (point10 first) that look like a scan: coordinates
// that walk, returns of pulses, times that step regularly with jumps,
// repeats and returns to earlier flight lines, colours mostly grey with
// some colour; `noise` makes every field uniformly random instead.
std::vector<std::uint8_t> syntheticRecords(const std::vector<laz::Item>& items, std::uint32_t count,
                                           bool noise, std::uint32_t seed) {
  std::mt19937_64 rng(seed);
  const std::size_t length = laz::recordLength(items);
  std::vector<std::uint8_t> records(length * count);
  std::int32_t x = 100000, y = -5000, z = 300;
  double times[2] = {1.0e5, 3.0e8};
  std::uint64_t waveOffset = 60000;
  for (std::uint32_t i = 0; i < count; ++i) {
    std::uint8_t* r = records.data() + static_cast<std::size_t>(i) * length;
    if (noise) {
      for (std::size_t b = 0; b < length; ++b) r[b] = static_cast<std::uint8_t>(rng());
      continue;
    }
    x += static_cast<std::int32_t>(rng() % 200) - 50;
    y += (i % 100 == 0) ? 1000000 : static_cast<std::int32_t>(rng() % 7) - 3;
    z = (i % 500 == 0) ? static_cast<std::int32_t>(rng())
                       : z + static_cast<std::int32_t>(rng() % 21) - 10;
    const std::uint8_t returns = 1 + static_cast<std::uint8_t>(rng() % 3);
    const std::uint8_t returnNumber = 1 + static_cast<std::uint8_t>(rng() % returns);
    const std::uint16_t intensity =
        static_cast<std::uint16_t>(rng() % 4 ? 200 + rng() % 50 : rng());
    std::memcpy(r, &x, 4);
    std::memcpy(r + 4, &y, 4);
    std::memcpy(r + 8, &z, 4);
    std::memcpy(r + 12, &intensity, 2);
    r[14] = static_cast<std::uint8_t>(returnNumber | (returns << 3) | ((i / 300 % 2) << 6) |
                                      ((i % 997 == 0) << 7));
    r[15] = static_cast<std::uint8_t>(rng() % 10 ? 2 : rng() % 32);
    r[16] = static_cast<std::uint8_t>(static_cast<std::int8_t>(static_cast<int>(i % 60) - 30));
    r[17] = static_cast<std::uint8_t>(i / 1000);
    const std::uint16_t source = static_cast<std::uint16_t>(i / 700 + 1);
    std::memcpy(r + 18, &source, 2);
    std::size_t at = 20;
    for (std::size_t k = 1; k < items.size(); ++k) {
      std::uint8_t* f = r + at;
      if (items[k].type == laz::ItemType::GpsTime11) {
        const int line = (i / 250) % 2;
        if (rng() % 3 != 0)
          times[line] += (rng() % 50 == 0) ? 1.0e-5 * static_cast<double>(rng() % 5000) : 1.0e-5;
        if (i % 1500 == 1499) times[line] = -times[line] * 7.0;
        std::memcpy(f, &times[line], 8);
      } else if (items[k].type == laz::ItemType::Wavepacket13) {
        // Packets one after another, now and then a jump or a repeat.
        f[0] = static_cast<std::uint8_t>(1 + i % 3);
        const std::uint32_t packet =
            (i % 40 == 0) ? static_cast<std::uint32_t>(rng() % 100000) : 256;
        waveOffset += (i % 90 == 0) ? (std::uint64_t{1} << 40) : (i % 7 == 0 ? 0 : packet);
        const float params[4] = {static_cast<float>(i % 17), 1e-3f * static_cast<float>(i % 5),
                                 -2e-3f, 0.5f};
        std::memcpy(f + 1, &waveOffset, 8);
        std::memcpy(f + 9, &packet, 4);
        std::memcpy(f + 13, params, 16);
      } else if (items[k].type == laz::ItemType::Rgb12) {
        const std::uint16_t grey = static_cast<std::uint16_t>(256 * (i % 256) + rng() % 3);
        for (int c = 0; c < 3; ++c) {
          const std::uint16_t v = (i % 5 == 0) ? static_cast<std::uint16_t>(rng()) : grey;
          std::memcpy(f + 2 * c, &v, 2);
        }
      } else {
        for (std::size_t b = 0; b < items[k].size; ++b)
          f[b] = static_cast<std::uint8_t>(b == 0 ? i : rng() % 4);
      }
      at += items[k].size;
    }
  }
  return records;
}

// The item lists of point formats 0-5 (and two with extra bytes), at
// `version`; wavepacket13 is version 1 in files of either version.
std::vector<std::vector<laz::Item>> point10ItemLists(std::uint16_t version = 2) {
  using T = laz::ItemType;
  const laz::Item point = item(T::Point10, 20, version);
  const laz::Item gps = item(T::GpsTime11, 8, version);
  const laz::Item rgb = item(T::Rgb12, 6, version);
  const laz::Item wave = item(T::Wavepacket13, 29, 1);
  return {
      {point},                                        // format 0
      {point, gps},                                   // format 1
      {point, rgb},                                   // format 2
      {point, gps, rgb},                              // format 3
      {point, gps, wave},                             // format 4
      {point, gps, rgb, wave},                        // format 5
      {point, item(T::Byte, 1, version)},             // format 0 + 1 extra byte
      {point, gps, rgb, item(T::Byte, 27, version)},  // format 3 + 27 extra bytes
  };
}

}  // namespace

TEST(LazPoint10, EveryItemCombinationOfBothVersionsRoundTrips) {
  auto point10Lists = point10ItemLists(2);
  for (const auto& items : point10ItemLists(1)) point10Lists.push_back(items);
  for (const auto& items : point10Lists) {
    for (bool noise : {false, true}) {
      for (std::uint32_t count : {1u, 2u, 3u, 6000u}) {
        const auto records = syntheticRecords(items, count, noise, count + items.size());
        std::vector<std::uint8_t> chunk;
        laz::encodeChunk(items, records.data(), count, chunk);
        std::vector<std::uint8_t> back(records.size());
        laz::decodeChunk(items, chunk.data(), chunk.size(), count, back.data());
        ASSERT_TRUE(back == records)
            << items.size() << " items, " << count << " points, noise " << noise;
        if (!noise && count == 6000) {
          EXPECT_LT(chunk.size(), records.size() / 2);
        }
      }
    }
  }
}

TEST(LazPoint10, ChunksAppendToWhatTheOutputHolds) {
  const auto items = point10ItemLists()[3];
  const auto records = syntheticRecords(items, 100, false, 1);
  std::vector<std::uint8_t> alone;
  laz::encodeChunk(items, records.data(), 100, alone);
  std::vector<std::uint8_t> after = {0xFF, 0xFF, 0xFF};
  laz::encodeChunk(items, records.data(), 100, after);
  EXPECT_TRUE(std::equal(alone.begin(), alone.end(), after.begin() + 3));
}

TEST(LazPoint10, DamagedChunksThrowCodecError) {
  const auto items = point10ItemLists()[3];
  const std::uint32_t count = 2000;
  const auto records = syntheticRecords(items, count, false, 9);
  std::vector<std::uint8_t> chunk;
  laz::encodeChunk(items, records.data(), count, chunk);
  std::vector<std::uint8_t> out(records.size() + 34 * 10);
  // Truncated anywhere past the first record.
  for (std::size_t keep :
       {std::size_t{0}, std::size_t{20}, std::size_t{40}, chunk.size() / 2, chunk.size() - 6}) {
    EXPECT_THROW(laz::decodeChunk(items, chunk.data(), keep, count, out.data()), laz::CodecError)
        << keep;
  }
  // A point count that disagrees with the chunk, either way.
  EXPECT_THROW(laz::decodeChunk(items, chunk.data(), chunk.size(), count + 10, out.data()),
               laz::CodecError);
  EXPECT_THROW(laz::decodeChunk(items, chunk.data(), chunk.size(), count - 10, out.data()),
               laz::CodecError);
  // Flipped bytes: an error or records, never a crash (ASan builds check the reads).
  std::mt19937 rng(4);
  for (int trial = 0; trial < 30; ++trial) {
    auto bad = chunk;
    bad[40 + rng() % (bad.size() - 40)] ^= static_cast<std::uint8_t>(1 + rng() % 255);
    try {
      laz::decodeChunk(items, bad.data(), bad.size(), count, out.data());
    } catch (const laz::CodecError&) {
    }
  }
}

TEST(LazItems, RecordLengthChecksTheItemList) {
  using T = laz::ItemType;
  EXPECT_EQ(laz::recordLength(point10ItemLists()[3]), 34u);
  EXPECT_EQ(laz::recordLength(point10ItemLists()[5]), 63u);
  EXPECT_EQ(laz::recordLength(point10ItemLists()[7]), 61u);
  EXPECT_THROW(laz::recordLength({}), laz::CodecError);
  EXPECT_THROW(laz::recordLength({item(T::Point10, 20, 3)}), laz::CodecError);
  EXPECT_THROW(laz::recordLength({item(T::Point10, 20), item(T::Wavepacket13, 29, 2)}),
               laz::CodecError);
  EXPECT_THROW(laz::recordLength({item(T::Point10, 21)}), laz::CodecError);
  EXPECT_THROW(laz::recordLength({item(T::Point10, 20), item(T::Byte, 0)}), laz::CodecError);
  EXPECT_THROW(laz::recordLength({item(static_cast<T>(99), 4)}), laz::CodecError);
  EXPECT_THROW(laz::recordLength({item(T::Point10, 20), item(T::Rgb14, 6, 3)}), laz::CodecError);
  std::uint8_t record[34] = {};
  std::vector<std::uint8_t> out;
  // Out of the family's order, and versions mixed.
  EXPECT_THROW(laz::encodeChunk({item(T::Point10, 20), item(T::Rgb12, 6), item(T::GpsTime11, 8)},
                                record, 1, out),
               laz::CodecError);
  EXPECT_THROW(
      laz::encodeChunk({item(T::Point10, 20, 1), item(T::GpsTime11, 8, 2)}, record, 1, out),
      laz::CodecError);
}

TEST(LazPoint10, ChunksDecodeOnManyThreadsAtOnce) {
  // The models' shared fresh copies are made by whichever thread asks first.
  const auto items = point10ItemLists(1)[5];
  const std::uint32_t count = 3000;
  const auto records = syntheticRecords(items, count, false, 21);
  std::vector<std::uint8_t> chunk;
  laz::encodeChunk(items, records.data(), count, chunk);
  std::vector<std::vector<std::uint8_t>> outs(4, std::vector<std::uint8_t>(records.size()));
  std::vector<std::thread> threads;
  for (auto& out : outs) {
    threads.emplace_back(
        [&] { laz::decodeChunk(items, chunk.data(), chunk.size(), count, out.data()); });
  }
  for (auto& t : threads) t.join();
  for (const auto& out : outs) EXPECT_TRUE(out == records);
}
