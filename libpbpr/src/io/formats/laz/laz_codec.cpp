// The chunk codec's entry points: the item list's record length, the
// dispatch of a chunk to its item family, and the chunk table.

#include "io/formats/laz/laz_codec.h"

#include <limits>
#include <string>

#include "io/formats/laz/arithmetic_decoder.h"
#include "io/formats/laz/arithmetic_encoder.h"
#include "io/formats/laz/integer_compressor.h"
#include "io/formats/laz/point10_items.h"
#include "io/formats/laz/point14_items.h"

namespace pbpr::io::laz {
namespace {

enum class Family { Point10, Point14 };

// What the laszip VLR may say of one item type: its family, its size in
// bytes (0: any number of bytes, the extra bytes) and its versions.
struct ItemRule {
  ItemType type;
  Family family;
  std::uint16_t size;
  std::uint16_t minVersion;
  std::uint16_t maxVersion;
};

constexpr ItemRule kItemRules[] = {
    {ItemType::Byte, Family::Point10, 0, 1, 2},
    {ItemType::Point10, Family::Point10, 20, 1, 2},
    {ItemType::GpsTime11, Family::Point10, 8, 1, 2},
    {ItemType::Rgb12, Family::Point10, 6, 1, 2},
    {ItemType::Wavepacket13, Family::Point10, 29, 1, 1},
    {ItemType::Point14, Family::Point14, 30, 3, 4},
    {ItemType::Rgb14, Family::Point14, 6, 3, 4},
    {ItemType::RgbNir14, Family::Point14, 8, 3, 4},
    {ItemType::Wavepacket14, Family::Point14, 29, 3, 4},
    {ItemType::Byte14, Family::Point14, 0, 3, 4},
};

const ItemRule& ruleFor(const Item& item) {
  for (const ItemRule& rule : kItemRules) {
    if (rule.type == item.type) return rule;
  }
  throw CodecError("unknown item type " + std::to_string(static_cast<int>(item.type)));
}

std::string describe(const Item& item) {
  return "item type " + std::to_string(static_cast<int>(item.type)) + " (size " +
         std::to_string(item.size) + ", version " + std::to_string(item.version) + ")";
}

}  // namespace

std::size_t recordLength(const std::vector<Item>& items) {
  if (items.empty()) throw CodecError("the item list is empty");
  const Family family = ruleFor(items.front()).family;
  std::size_t length = 0;
  for (const Item& item : items) {
    const ItemRule& rule = ruleFor(item);
    if (rule.family != family) {
      throw CodecError(describe(item) + " mixes the point10 and point14 item families");
    }
    if ((rule.size != 0 && item.size != rule.size) || item.size == 0) {
      throw CodecError(describe(item) + ": that type has " +
                       (rule.size ? std::to_string(rule.size) + " bytes" : "1 byte or more"));
    }
    if (item.version < rule.minVersion || item.version > rule.maxVersion) {
      throw CodecError(describe(item) + ": unknown version");
    }
    length += item.size;
  }
  return length;
}

void decodeChunk(const std::vector<Item>& items, const std::uint8_t* data, std::size_t size,
                 std::uint32_t count, std::uint8_t* records, const LayerSkip& skip) {
  recordLength(items);
  if (isPoint10Family(items)) return decodePoint10Chunk(items, data, size, count, records);
  decodeLayeredChunk(items, data, size, count, records, skip);
}

void encodeChunk(const std::vector<Item>& items, const std::uint8_t* records, std::uint32_t count,
                 std::vector<std::uint8_t>& out) {
  recordLength(items);
  if (isPoint10Family(items)) return encodePoint10Chunk(items, records, count, out);
  encodeLayeredChunk(items, records, count, out);
}

// The entries are coded by one integer compressor of 32 bits, each
// predicted by the entry before it: context 0 the point counts (variable
// chunks only), context 1 the byte sizes.
std::vector<ChunkEntry> decodeChunkTable(const std::uint8_t* data, std::size_t size,
                                         std::uint32_t chunks, bool variable) {
  std::vector<ChunkEntry> entries;
  if (chunks == 0) return entries;
  ArithmeticDecoder dec(data, size);
  IntegerCompressor ic(32, 2);
  std::int32_t points = 0;
  std::int32_t bytes = 0;
  // Grown as decoded: `chunks` comes from the file, so a lying count runs
  // out of data before it runs out of memory.
  for (std::uint32_t i = 0; i < chunks; ++i) {
    ChunkEntry entry;
    if (variable) {
      points = ic.decompress(dec, points, 0);
      entry.points = static_cast<std::uint32_t>(points);
    }
    bytes = ic.decompress(dec, bytes, 1);
    entry.bytes = static_cast<std::uint32_t>(bytes);
    entries.push_back(entry);
  }
  return entries;
}

void encodeChunkTable(const std::vector<ChunkEntry>& entries, bool variable,
                      std::vector<std::uint8_t>& out) {
  if (entries.empty()) return;
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint32_t>::max();
  ArithmeticEncoder enc(out);
  IntegerCompressor ic(32, 2);
  std::int32_t points = 0;
  std::int32_t bytes = 0;
  for (const ChunkEntry& entry : entries) {
    if ((variable && entry.points > kMax) || entry.bytes > kMax) {
      throw CodecError("a chunk table entry of " + std::to_string(entry.points) + " points and " +
                       std::to_string(entry.bytes) + " bytes (at most 2^32 - 1 each)");
    }
    if (variable) {
      const auto p = static_cast<std::int32_t>(static_cast<std::uint32_t>(entry.points));
      ic.compress(enc, points, p, 0);
      points = p;
    }
    const auto b = static_cast<std::int32_t>(static_cast<std::uint32_t>(entry.bytes));
    ic.compress(enc, bytes, b, 1);
    bytes = b;
  }
  enc.done();
}

}  // namespace pbpr::io::laz
